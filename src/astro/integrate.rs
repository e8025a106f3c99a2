//! Adaptive DOP853 integration with dense output, event location and STM propagation.
//!
//! API CONTRACT (stub: bodies are filled in by the integrator work; signatures are relied on).

use crate::astro::dynamics::Dynamics;
use crate::astro::{Mat6, Result, Vec6};
use nalgebra::{DVector, SVector};

/// Integration settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// Relative tolerance (default 1e-12).
    pub rtol: f64,
    /// Absolute tolerance (default 1e-12).
    pub atol: f64,
    /// Step limit before giving up (default 1_000_000).
    pub max_steps: usize,
    /// First step size; chosen automatically when `None`.
    pub h_initial: Option<f64>,
    /// Largest step size magnitude; unbounded when `None`.
    pub h_max: Option<f64>,
}

impl Default for Options {
    fn default() -> Self {
        Options { rtol: 1e-12, atol: 1e-12, max_steps: 1_000_000, h_initial: None, h_max: None }
    }
}

impl Options {
    /// Default options with the given tolerances.
    pub fn with_tol(rtol: f64, atol: f64) -> Self {
        Options { rtol, atol, ..Options::default() }
    }
}

/// A state the integrator can advance: `SVector<f64, N>` and `DVector<f64>`.
pub trait OdeState: Clone + std::fmt::Debug {}
impl<const N: usize> OdeState for SVector<f64, N> {}
impl OdeState for DVector<f64> {}

/// Counters of one solve.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Stats {
    /// Right-hand-side evaluations.
    pub n_eval: usize,
    /// Accepted steps.
    pub n_accepted: usize,
    /// Rejected steps.
    pub n_rejected: usize,
}

/// Direction of a zero crossing of an event function g(t, x).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Direction {
    /// g goes from negative to positive.
    Rising,
    /// g goes from positive to negative.
    Falling,
    /// Either.
    Either,
}

/// A located zero crossing.
#[derive(Debug, Clone, PartialEq)]
pub struct EventHit<S> {
    /// Time of the crossing.
    pub t: f64,
    /// State at the crossing.
    pub state: S,
}

/// A solved trajectory with 7th-order dense output over [t0, t1] (either direction of time).
#[derive(Debug, Clone)]
pub struct Solution<S> {
    _s: std::marker::PhantomData<S>,
}

impl<S: OdeState> Solution<S> {
    /// Initial time.
    pub fn t0(&self) -> f64 {
        todo!()
    }
    /// Final time (the event time if the solve stopped on an event).
    pub fn t1(&self) -> f64 {
        todo!()
    }
    /// State at the final time.
    pub fn final_state(&self) -> &S {
        todo!()
    }
    /// State at any t in the span, from the dense output; `Error::OutOfSpan` outside it.
    pub fn state_at(&self, _t: f64) -> Result<S> {
        todo!()
    }
    /// Times of the accepted steps, t0 first and t1 last.
    pub fn step_times(&self) -> Vec<f64> {
        todo!()
    }
    /// Evaluation counters.
    pub fn stats(&self) -> Stats {
        todo!()
    }
}

/// Integrate x' = f(t, x) from t0 to t1 (t1 < t0 integrates backward). `f(t, x, dx)` writes the
/// derivative into `dx` so no right-hand side needs to allocate.
pub fn solve<S, F>(_f: F, _t0: f64, _x0: S, _t1: f64, _opts: &Options) -> Result<Solution<S>>
where
    S: OdeState,
    F: FnMut(f64, &S, &mut S),
{
    todo!()
}

/// Like [`solve`], locating zero crossings of `g(t, x)` in `direction` (a zero at t0 itself is
/// not a crossing). The solve stops at the `stop_after`-th crossing when it is `Some(k)`; the
/// returned solution then ends at that event. All crossings found are returned in time order.
pub fn solve_with_events<S, F, G>(
    _f: F,
    _t0: f64,
    _x0: S,
    _t1: f64,
    _g: G,
    _direction: Direction,
    _stop_after: Option<usize>,
    _opts: &Options,
) -> Result<(Solution<S>, Vec<EventHit<S>>)>
where
    S: OdeState,
    F: FnMut(f64, &S, &mut S),
    G: FnMut(f64, &S) -> f64,
{
    todo!()
}

/// Propagate a 6-state model without its STM.
pub fn propagate<D: Dynamics>(
    _model: &D,
    _t0: f64,
    _x0: Vec6,
    _t1: f64,
    _opts: &Options,
) -> Result<Solution<Vec6>> {
    todo!()
}

/// A state with its state transition matrix Phi(t, t0), dense in time.
#[derive(Debug, Clone)]
pub struct StmTrajectory {
    /// The 42-state solution: x (6) then Phi column-major (36).
    pub solution: Solution<SVector<f64, 42>>,
}

impl StmTrajectory {
    /// State at t.
    pub fn state_at(&self, _t: f64) -> Result<Vec6> {
        todo!()
    }
    /// Phi(t, t0) at t.
    pub fn stm_at(&self, _t: f64) -> Result<Mat6> {
        todo!()
    }
    /// State at the final time.
    pub fn final_state(&self) -> Vec6 {
        todo!()
    }
    /// Phi(t1, t0).
    pub fn final_stm(&self) -> Mat6 {
        todo!()
    }
}

/// Propagate a 6-state model with its variational equations Phi' = A(t, x) Phi, Phi(t0) = I.
pub fn propagate_stm<D: Dynamics>(
    _model: &D,
    _t0: f64,
    _x0: Vec6,
    _t1: f64,
    _opts: &Options,
) -> Result<StmTrajectory> {
    todo!()
}
