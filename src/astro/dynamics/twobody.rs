//! Two-body (Keplerian) gravity: acceleration, gravity gradient, jerk and the 6-state model.

use crate::astro::dynamics::{Dynamics, GravityModel};
use crate::astro::integrate::second_order_jacobian_times;
use crate::astro::{Mat3, Mat6, Vec3, Vec6};

/// Point-mass gravity r'' = -mu r / r^3.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TwoBody {
    /// Gravitational parameter, km^3/s^2.
    pub mu: f64,
}

impl TwoBody {
    /// Two-body model with gravitational parameter `mu` (km^3/s^2).
    pub fn new(mu: f64) -> Self {
        TwoBody { mu }
    }

    /// Two-body model of the Earth ([`crate::astro::constants::EARTH`]).
    pub fn earth() -> Self {
        TwoBody { mu: crate::astro::constants::EARTH.mu }
    }
}

/// B&S Eq. 64 (first term): two-body acceleration a = -mu r / r^3.
pub fn acceleration(mu: f64, r: &Vec3) -> Vec3 {
    let rn = r.norm();
    r * (-mu / (rn * rn * rn))
}

/// Two-body gravity gradient da/dr = -mu / r^3 (I - 3 r_hat r_hat^T) (symmetric, traceless).
pub fn gravity_gradient(mu: f64, r: &Vec3) -> Mat3 {
    let rn = r.norm();
    let u = r / rn;
    (Mat3::identity() - u * u.transpose() * 3.0) * (-mu / (rn * rn * rn))
}

/// The 6-state derivative (v, a(r)) of any position-only gravity model.
pub(crate) fn gravity_derivative<G: GravityModel + ?Sized>(model: &G, x: &Vec6) -> Vec6 {
    let r = Vec3::new(x[0], x[1], x[2]);
    let a = model.acceleration(&r);
    Vec6::new(x[3], x[4], x[5], a.x, a.y, a.z)
}

/// The 6-state Jacobian [[0, I], [G(r), 0]] of any position-only gravity model.
pub(crate) fn gravity_jacobian<G: GravityModel + ?Sized>(model: &G, x: &Vec6) -> Mat6 {
    let r = Vec3::new(x[0], x[1], x[2]);
    let mut jac = Mat6::zeros();
    jac.fixed_view_mut::<3, 3>(0, 3).fill_with_identity();
    jac.fixed_view_mut::<3, 3>(3, 0).copy_from(&model.gradient(&r));
    jac
}

/// [`gravity_jacobian`] times Phi without the products by its zero blocks (same bits).
pub(crate) fn gravity_jacobian_times<G: GravityModel + ?Sized>(
    model: &G,
    x: &Vec6,
    phi: &Mat6,
) -> Mat6 {
    let g = model.gradient(&Vec3::new(x[0], x[1], x[2]));
    second_order_jacobian_times(&g, None, phi)
}

impl GravityModel for TwoBody {
    fn mu(&self) -> f64 {
        self.mu
    }
    fn acceleration(&self, r: &Vec3) -> Vec3 {
        acceleration(self.mu, r)
    }
    fn gradient(&self, r: &Vec3) -> Mat3 {
        gravity_gradient(self.mu, r)
    }
}

impl Dynamics for TwoBody {
    /// x' = (v, -mu r / r^3).
    fn derivative(&self, _t: f64, x: &Vec6) -> Vec6 {
        gravity_derivative(self, x)
    }
    /// [[0, I], [-mu / r^3 (I - 3 r_hat r_hat^T), 0]].
    fn jacobian(&self, _t: f64, x: &Vec6) -> Mat6 {
        gravity_jacobian(self, x)
    }
    fn jacobian_times(&self, _t: f64, x: &Vec6, phi: &Mat6) -> Mat6 {
        gravity_jacobian_times(self, x, phi)
    }
}
