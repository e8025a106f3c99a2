//! The gravity a Keplerian chief and its deputies move in: the one switch between the
//! two-body and the J2 model of a central body.

use crate::astro::constants::Body;
use crate::astro::dynamics::j2::J2Gravity;
use crate::astro::dynamics::twobody::TwoBody;
use crate::astro::dynamics::{Dynamics, GravityModel};
use crate::astro::{Mat3, Mat6, Vec3, Vec6};

/// Two-body or J2 gravity, as one value (it is a [`GravityModel`] and a [`Dynamics`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Gravity {
    /// Point-mass gravity.
    TwoBody(TwoBody),
    /// Two-body plus the J2 zonal harmonic.
    J2(J2Gravity),
}

impl Gravity {
    /// The gravity of `body`: with its J2 (pole along inertial z) when `j2`, else two-body.
    pub fn of_body(body: &Body, j2: bool) -> Self {
        if j2 {
            Gravity::J2(J2Gravity::of_body(body))
        } else {
            Gravity::TwoBody(TwoBody::new(body.mu))
        }
    }

    /// Whether J2 is on.
    pub fn is_j2(&self) -> bool {
        matches!(self, Gravity::J2(_))
    }

    /// "two-body" or "J2".
    pub fn name(&self) -> &'static str {
        match self {
            Gravity::TwoBody(_) => "two-body",
            Gravity::J2(_) => "J2",
        }
    }
}

impl GravityModel for Gravity {
    fn mu(&self) -> f64 {
        match self {
            Gravity::TwoBody(g) => g.mu(),
            Gravity::J2(g) => g.mu(),
        }
    }
    fn acceleration(&self, r: &Vec3) -> Vec3 {
        match self {
            Gravity::TwoBody(g) => g.acceleration(r),
            Gravity::J2(g) => g.acceleration(r),
        }
    }
    fn gradient(&self, r: &Vec3) -> Mat3 {
        match self {
            Gravity::TwoBody(g) => g.gradient(r),
            Gravity::J2(g) => g.gradient(r),
        }
    }
    fn jerk(&self, r: &Vec3, v: &Vec3) -> Vec3 {
        match self {
            Gravity::TwoBody(g) => g.jerk(r, v),
            Gravity::J2(g) => g.jerk(r, v),
        }
    }
    fn acceleration_gradient_jerk(&self, r: &Vec3, v: &Vec3) -> (Vec3, Mat3, Vec3) {
        match self {
            Gravity::TwoBody(g) => g.acceleration_gradient_jerk(r, v),
            Gravity::J2(g) => g.acceleration_gradient_jerk(r, v),
        }
    }
}

impl Dynamics for Gravity {
    fn derivative(&self, t: f64, x: &Vec6) -> Vec6 {
        match self {
            Gravity::TwoBody(g) => g.derivative(t, x),
            Gravity::J2(g) => g.derivative(t, x),
        }
    }
    fn jacobian(&self, t: f64, x: &Vec6) -> Mat6 {
        match self {
            Gravity::TwoBody(g) => g.jacobian(t, x),
            Gravity::J2(g) => g.jacobian(t, x),
        }
    }
    fn jacobian_times(&self, t: f64, x: &Vec6, phi: &Mat6) -> Mat6 {
        match self {
            Gravity::TwoBody(g) => g.jacobian_times(t, x, phi),
            Gravity::J2(g) => g.jacobian_times(t, x, phi),
        }
    }
}
