//! The monodromy of a periodic chief (B&S Eq. 2-7, 35-37), written once for every chief with a
//! period T and a plant A(t): Keplerian orbits treated numerically and corrected CR3BP
//! periodic orbits ([`PeriodicChief`]).
//!
//! | file | what it holds |
//! |---|---|
//! | `mod.rs` | [`PeriodicChief`], [`NumericalChief`], [`monodromy`]: the chief and its STM over one period, M = Phi(t0 + T, t0) |
//! | [`spectrum`] | the multipliers (real Schur form), eigenvectors (complex inverse iteration), stability indices, and the one classification of the multipliers ([`spectrum::classify`] on the stability indices, one tolerance sigma) |
//! | [`symplectic`] | the symplectic form the CR3BP STM preserves, its defect, and the invariant Omega-complements of the Floquet blocks near a bifurcation |
//! | [`logm`] | ln(M) and the Lyapunov-Floquet transformation Lambda, P(t) (Eq. 5-7) |
//!
//! The Floquet *modes* built from the spectrum are in [`crate::astro::modes::floquet`].

pub mod logm;
pub mod spectrum;
pub mod symplectic;

use crate::astro::dynamics::Dynamics;
use crate::astro::integrate::{propagate_stm, Options, StmTrajectory};
use crate::astro::{Error, Mat6, Result, Vec6};

/// A chief orbit with period T whose STM can be propagated: the one periodic-chief interface.
pub trait PeriodicChief {
    /// The period T (s for Keplerian chiefs, TU in the CR3BP).
    fn period(&self) -> f64;
    /// The epoch t0 (where P(t0) = I).
    fn epoch(&self) -> f64;
    /// The chief's state at the epoch.
    fn state0(&self) -> Vec6;
    /// The state rate f(x0) at the epoch: the eigenvector of M for the unit multiplier.
    fn rate0(&self) -> Vec6;
    /// The chief and Phi(t, t0) over [t0, t0 + T] with dense output.
    fn one_period(&self, opts: &Options) -> Result<StmTrajectory>;
}

/// Any 6-state model with a state on a periodic orbit: a Keplerian chief in the two-body model,
/// or a CR3BP orbit, propagated numerically.
#[derive(Debug, Clone, Copy)]
pub struct NumericalChief<D> {
    /// The equations of motion (and the plant A(t) = df/dx).
    pub model: D,
    /// State at the epoch.
    pub x0: Vec6,
    /// Epoch.
    pub t0: f64,
    /// Period.
    pub period: f64,
}

impl<D: Dynamics> PeriodicChief for NumericalChief<D> {
    fn period(&self) -> f64 {
        self.period
    }
    fn epoch(&self) -> f64 {
        self.t0
    }
    fn state0(&self) -> Vec6 {
        self.x0
    }
    fn rate0(&self) -> Vec6 {
        self.model.derivative(self.t0, &self.x0)
    }
    fn one_period(&self, opts: &Options) -> Result<StmTrajectory> {
        propagate_stm(&self.model, self.t0, self.x0, self.t0 + self.period, opts)
    }
}

/// The chief over one period and its monodromy matrix M = Phi(t0 + T, t0).
#[derive(Debug, Clone)]
pub struct Monodromy {
    /// Chief and STM over [t0, t0 + T].
    pub trajectory: StmTrajectory,
    /// M = Phi(t0 + T, t0).
    pub matrix: Mat6,
    /// Epoch t0.
    pub t0: f64,
    /// Period T.
    pub period: f64,
}

/// Propagate the chief and its STM over one period.
pub fn monodromy<C: PeriodicChief + ?Sized>(chief: &C, opts: &Options) -> Result<Monodromy> {
    let period = chief.period();
    if !(period.is_finite() && period > 0.0) {
        return Err(Error::invalid("period", format!("T = {period} must be positive")));
    }
    let trajectory = chief.one_period(opts)?;
    let matrix = trajectory.final_stm();
    Ok(Monodromy { trajectory, matrix, t0: chief.epoch(), period })
}
