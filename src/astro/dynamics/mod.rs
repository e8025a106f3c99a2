//! Equations of motion and linearised relative plants.
//!
//! Every 6-state model implements [`Dynamics`]: the derivative and its Jacobian, so the
//! integrator can propagate the state together with its state transition matrix.

pub mod cr3bp;
pub mod cr3bp_relative;
pub mod j2;
pub mod relative;
pub mod twobody;

use crate::astro::{Mat6, Vec6};

/// A first-order 6-state model x' = f(t, x) with its Jacobian df/dx.
pub trait Dynamics {
    /// State derivative f(t, x). Must not allocate (it runs inside the integrator).
    fn derivative(&self, t: f64, x: &Vec6) -> Vec6;
    /// Jacobian df/dx at (t, x): the plant of the variational equations.
    fn jacobian(&self, t: f64, x: &Vec6) -> Mat6;
}
