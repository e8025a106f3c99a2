//! Equations of motion and linearised relative plants.
//!
//! Every 6-state model implements [`Dynamics`]: the derivative and its Jacobian, so the
//! integrator can propagate the state together with its state transition matrix. Inertial
//! gravity fields of a central body (two-body, J2) also implement [`GravityModel`], which the
//! LVLH frame and plant of a chief need; [`gravity::Gravity`] is the one value that says which
//! of them a Keplerian chief moves in.
//!
//! | file | what it holds |
//! |---|---|
//! | `twobody.rs`, `j2.rs` | two-body and J2 gravity (B&S Eq. 64-66) |
//! | `gravity.rs` | [`gravity::Gravity`]: two-body or J2 of a body |
//! | `cr3bp.rs` | the CR3BP and its systems (E&B Eq. 1-3) |
//! | `relative.rs` | the LVLH plant of a chief, its STM, and the one nonlinear LVLH truth |
//! | `cr3bp_relative.rs` | E&B relative motion about a CR3BP target (Eq. 14-20) |

pub mod cr3bp;
pub mod cr3bp_relative;
pub mod gravity;
pub mod j2;
pub mod relative;
pub mod twobody;

// The integrator defines the interface it propagates; the models of this folder implement it.
pub use crate::astro::integrate::Dynamics;

use crate::astro::{Mat3, Vec3};

/// A chief gravity model: acceleration, gravity gradient and jerk at an inertial position
/// (B&S Eq. 64-66). Implemented by [`twobody::TwoBody`], [`j2::J2Gravity`] and
/// [`gravity::Gravity`].
pub trait GravityModel {
    /// Gravitational parameter mu (km^3/s^2), for element conversions.
    fn mu(&self) -> f64;
    /// B&S Eq. 64: inertial acceleration a(r), km/s^2.
    fn acceleration(&self, r: &Vec3) -> Vec3;
    /// B&S Eq. 65: gravity gradient da/dr (3x3, symmetric), 1/s^2.
    fn gradient(&self, r: &Vec3) -> Mat3;
    /// B&S Eq. 66: jerk da/dt along the motion with velocity v, km/s^3. For a position-only
    /// field this is (da/dr) v.
    fn jerk(&self, r: &Vec3, v: &Vec3) -> Vec3 {
        self.gradient(r) * v
    }
    /// Acceleration, gradient and jerk together (the gradient is evaluated once).
    fn acceleration_gradient_jerk(&self, r: &Vec3, v: &Vec3) -> (Vec3, Mat3, Vec3) {
        let g = self.gradient(r);
        (self.acceleration(r), g, g * v)
    }
}

/// A reference to a gravity model is one (so a truth can borrow its model).
impl<G: GravityModel + ?Sized> GravityModel for &G {
    fn mu(&self) -> f64 {
        (**self).mu()
    }
    fn acceleration(&self, r: &Vec3) -> Vec3 {
        (**self).acceleration(r)
    }
    fn gradient(&self, r: &Vec3) -> Mat3 {
        (**self).gradient(r)
    }
    fn jerk(&self, r: &Vec3, v: &Vec3) -> Vec3 {
        (**self).jerk(r, v)
    }
    fn acceleration_gradient_jerk(&self, r: &Vec3, v: &Vec3) -> (Vec3, Mat3, Vec3) {
        (**self).acceleration_gradient_jerk(r, v)
    }
}
