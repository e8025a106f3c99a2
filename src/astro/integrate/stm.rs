//! The one trajectory type of a 6-state with its 6x6 state transition matrix: the packed
//! 42-component state (x, then Phi column-major), its packing, and the propagation of the
//! variational equations Phi' = A(t, x) Phi, Phi(t0) = I.
//!
//! Every variational system of the core is a [`StmTrajectory`]: a model's own STM
//! ([`propagate_stm`]), the LVLH STM along a Keplerian or J2 chief
//! (`dynamics::relative::propagate_lvlh_stm`) and the E&B relative STM along a CR3BP target
//! (`dynamics::cr3bp_relative`), each through [`solve_stm`] with its own right-hand side.

use super::dop853;
use super::events::{EndsOnly, Event, EventHit, EventWatch, NoEvents};
use super::options::Options;
use super::solution::Solution;
use super::Dynamics;
use crate::astro::{Mat6, Result, Vec6};
use nalgebra::SVector;

/// The 42-component state of a propagation with STM: x (6) then Phi column-major (36).
pub type StmState = SVector<f64, 42>;

/// Pack a state and a 6x6 matrix into the 42-component [`StmState`].
pub fn pack_stm(x: &Vec6, phi: &Mat6) -> StmState {
    let mut y = StmState::zeros();
    y.as_mut_slice()[..6].copy_from_slice(x.as_slice());
    // nalgebra stores matrices column-major, the layout of the packed state.
    y.as_mut_slice()[6..].copy_from_slice(phi.as_slice());
    y
}

/// The state part of a packed [`StmState`].
pub fn unpack_state(y: &StmState) -> Vec6 {
    y.fixed_rows::<6>(0).into_owned()
}

/// The matrix part (column-major components 6..42) of a packed [`StmState`].
pub fn unpack_stm(y: &StmState) -> Mat6 {
    // The slice has exactly 36 entries (42 - 6), so from_column_slice cannot fail.
    Mat6::from_column_slice(&y.as_slice()[6..])
}

/// The variational right-hand side of a model: x' = f(t, x), Phi' = A(t, x) Phi.
fn stm_rhs<D: Dynamics>(model: &D, t: f64, y: &StmState, dy: &mut StmState) {
    let x = unpack_state(y);
    let phi = unpack_stm(y);
    let dx = model.derivative(t, &x);
    let dphi = model.jacobian_times(t, &x, &phi);
    let out = dy.as_mut_slice();
    out[..6].copy_from_slice(dx.as_slice());
    out[6..].copy_from_slice(dphi.as_slice());
}

/// A state with its state transition matrix Phi(t, t0), dense in time.
///
/// The step-size control runs on all 42 components (state and STM), so Phi is as accurate as
/// the state.
#[derive(Debug, Clone)]
pub struct StmTrajectory {
    /// The 42-state solution: x (6) then Phi column-major (36).
    pub solution: Solution<StmState>,
}

impl StmTrajectory {
    /// Initial time t0.
    pub fn t0(&self) -> f64 {
        self.solution.t0()
    }
    /// Final time t1 (the event time if the propagation stopped on an event).
    pub fn t1(&self) -> f64 {
        self.solution.t1()
    }
    /// State at t.
    pub fn state_at(&self, t: f64) -> Result<Vec6> {
        self.solution.state_at(t).map(|y| unpack_state(&y))
    }
    /// Phi(t, t0) at t.
    pub fn stm_at(&self, t: f64) -> Result<Mat6> {
        self.solution.state_at(t).map(|y| unpack_stm(&y))
    }
    /// State and Phi(t, t0) at t from one dense-output evaluation.
    pub fn state_and_stm_at(&self, t: f64) -> Result<(Vec6, Mat6)> {
        self.solution.state_at(t).map(|y| (unpack_state(&y), unpack_stm(&y)))
    }
    /// State at the initial time.
    pub fn initial_state(&self) -> Vec6 {
        unpack_state(self.solution.initial_state())
    }
    /// State at the final time.
    pub fn final_state(&self) -> Vec6 {
        unpack_state(self.solution.final_state())
    }
    /// Phi(t1, t0).
    pub fn final_stm(&self) -> Mat6 {
        unpack_stm(self.solution.final_state())
    }
}

/// Integrate a variational system from x0 and Phi(t0) = I, given its 42-state right-hand
/// side `f(t, y, dy)` on packed states (x, then Phi column-major).
pub fn solve_stm<F>(f: F, t0: f64, x0: &Vec6, t1: f64, opts: &Options) -> Result<StmTrajectory>
where
    F: FnMut(f64, &StmState, &mut StmState),
{
    let solution =
        dop853::integrate(f, t0, pack_stm(x0, &Mat6::identity()), t1, opts, &mut NoEvents)?;
    Ok(StmTrajectory { solution })
}

/// Propagate a 6-state model with its variational equations Phi' = A(t, x) Phi, Phi(t0) = I.
pub fn propagate_stm<D: Dynamics>(
    model: &D,
    t0: f64,
    x0: Vec6,
    t1: f64,
    opts: &Options,
) -> Result<StmTrajectory> {
    solve_stm(|t, y: &StmState, dy: &mut StmState| stm_rhs(model, t, y, dy), t0, &x0, t1, opts)
}

/// [`propagate_stm`] keeping only the end states (no dense output): the same steps, final
/// state and Phi(t1, t0) bit for bit, at 12 instead of 15 right-hand-side evaluations per
/// step. Its trajectory answers `state_at` / `stm_at` at t0 and t1 only.
pub fn propagate_stm_ends<D: Dynamics>(
    model: &D,
    t0: f64,
    x0: Vec6,
    t1: f64,
    opts: &Options,
) -> Result<StmTrajectory> {
    let f = |t, y: &StmState, dy: &mut StmState| stm_rhs(model, t, y, dy);
    let solution =
        dop853::integrate(f, t0, pack_stm(&x0, &Mat6::identity()), t1, opts, &mut EndsOnly)?;
    Ok(StmTrajectory { solution })
}

/// [`propagate_stm`] with event location on the state: the event function sees the 6-state
/// only (see `events.rs` for the crossing rules). With `stop_after: Some(k)` the trajectory
/// ends at the k-th crossing, so `final_state` / `final_stm` are the state and Phi at the event
/// (e.g. the half-period plane crossing of a periodic-orbit corrector).
pub fn propagate_stm_with_events<D, G>(
    model: &D,
    t0: f64,
    x0: Vec6,
    t1: f64,
    event: Event<G>,
    opts: &Options,
) -> Result<(StmTrajectory, Vec<EventHit<Vec6>>)>
where
    D: Dynamics,
    G: FnMut(f64, &Vec6) -> f64,
{
    let y0 = pack_stm(&x0, &Mat6::identity());
    let f = |t, y: &StmState, dy: &mut StmState| stm_rhs(model, t, y, dy);
    let Event { mut g, direction, stop_after } = event;
    let g42 = |t, y: &StmState| g(t, &unpack_state(y));
    let mut watch = EventWatch::new(Event { g: g42, direction, stop_after }, &y0)?;
    let solution = dop853::integrate(f, t0, y0, t1, opts, &mut watch)?;
    let hits = watch
        .hits
        .into_iter()
        .map(|h| EventHit { t: h.t, state: unpack_state(&h.state) })
        .collect();
    Ok((StmTrajectory { solution }, hits))
}
