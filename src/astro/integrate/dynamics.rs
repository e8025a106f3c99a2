//! The interface a 6-state model offers the integrator (implemented in [`crate::astro::dynamics`]).

use crate::astro::{Mat6, Vec6};

/// A first-order 6-state model x' = f(t, x) with its Jacobian df/dx.
pub trait Dynamics {
    /// State derivative f(t, x). Must not allocate (it runs inside the integrator).
    fn derivative(&self, t: f64, x: &Vec6) -> Vec6;
    /// Jacobian df/dx at (t, x): the plant of the variational equations.
    fn jacobian(&self, t: f64, x: &Vec6) -> Mat6;
}

/// A reference to a model is one.
impl<D: Dynamics + ?Sized> Dynamics for &D {
    fn derivative(&self, t: f64, x: &Vec6) -> Vec6 {
        (**self).derivative(t, x)
    }
    fn jacobian(&self, t: f64, x: &Vec6) -> Mat6 {
        (**self).jacobian(t, x)
    }
}
