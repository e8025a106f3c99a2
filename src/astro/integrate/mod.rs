//! Adaptive DOP853 integration with dense output, event location and STM propagation.
//!
//! The method is the explicit Runge-Kutta pair of order 8(5,3) of Dormand and Prince with the
//! 7th-order continuous extension, as published and coded by E. Hairer and G. Wanner in
//! `dop853.f` (Hairer, Nørsett & Wanner, *Solving Ordinary Differential Equations I*, 2nd ed.,
//! Springer 1993, Sec. II.5 and II.10). This is a fresh implementation of that algorithm:
//!
//! * 12 stages per attempted step, FSAL (the derivative at the accepted end point is the first
//!   stage of the next step), 3 extra stages per accepted step for the dense output;
//! * the error estimate combines the 5th- and 3rd-order embedded solutions (Hairer's
//!   `err5^2 / sqrt(err5^2 + 0.01 err3^2)` form), in Hairer's scaled RMS norm with
//!   `sk = atol + rtol * max(|y0_i|, |y1_i|)`;
//! * step-size control with safety factor 0.9, step ratio in `[1/3, 6]`, no step increase
//!   right after a rejection, and Hairer's automatic initial step (`hinit`);
//! * forward and backward integration (`t1 < t0`).
//!
//! Every accepted step keeps its 8 dense-output coefficient vectors (Hairer's `cont` array), so
//! a [`Solution`] answers [`Solution::state_at`] anywhere in its span after the solve.
//!
//! State types implement [`OdeState`] (`SVector<f64, N>` and `DVector<f64>`); the right-hand
//! side writes into a buffer, and the stepping loop itself allocates nothing for `SVector`
//! states (only the dense-output store grows, amortised). On x86-64 with AVX2 the loop runs in
//! an AVX2-compiled copy (no FMA, so results are bit-identical on every CPU).
//!
//! Performance reference: one period of the Earth-Moon L2 NRHO with its STM (42 states,
//! rtol = atol = 1e-12, 168 steps, 2566 evaluations) takes about 0.38 ms in release.
//!
//! | file | what it holds |
//! |---|---|
//! | `dynamics.rs` | [`Dynamics`]: the 6-state model interface (derivative and Jacobian) |
//! | `options.rs` | [`Options`]: tolerances, step limits |
//! | `state.rs` | [`OdeState`] and the two Runge-Kutta kernels |
//! | `solution.rs` | [`Solution`] (dense output, Hairer's `CONTD8`) and [`Stats`] |
//! | `events.rs` | [`Event`], [`Direction`], [`EventHit`]; crossings refined by Brent's method |
//! | `stm.rs` | the one state + 6x6 STM trajectory [`StmTrajectory`] and its packing |
//! | `dop853.rs` | the stepper |
//! | `tableau.rs` | the DOP853 coefficients |

mod dop853;
mod dynamics;
mod events;
mod options;
mod solution;
mod state;
mod stm;
mod tableau;

pub use dynamics::{second_order_jacobian_times, Dynamics};
pub use events::{Direction, Event, EventHit};
pub use options::Options;
pub use solution::{Solution, Stats};
pub use state::OdeState;
pub use stm::{
    pack_stm, propagate_stm, propagate_stm_ends, propagate_stm_with_events, solve_stm,
    unpack_state, unpack_stm, StmState, StmTrajectory,
};

use crate::astro::{Result, Vec6};
use events::{EventWatch, NoEvents};

/// Integrate x' = f(t, x) from t0 to t1 (t1 < t0 integrates backward). `f(t, x, dx)` writes the
/// derivative into `dx` so no right-hand side needs to allocate.
///
/// Errors: `Error::InvalidInput` for non-finite times or states, tolerances that are not
/// positive and finite, or an empty state; `Error::Integration` when the step limit is reached,
/// the step size underflows, or the right-hand side keeps returning non-finite values.
/// `t0 == t1` returns the trivial solution without evaluating `f`.
pub fn solve<S, F>(f: F, t0: f64, x0: S, t1: f64, opts: &Options) -> Result<Solution<S>>
where
    S: OdeState,
    F: FnMut(f64, &S, &mut S),
{
    dop853::integrate(f, t0, x0, t1, opts, &mut NoEvents)
}

/// Like [`solve`], locating the crossings of `event` (see `events.rs` for the rules). With
/// `stop_after: Some(k)` the solve stops at the k-th crossing and the returned solution ends
/// there. All crossings found are returned in time order. `stop_after: Some(0)` is
/// `Error::InvalidInput`.
pub fn solve_with_events<S, F, G>(
    f: F,
    t0: f64,
    x0: S,
    t1: f64,
    event: Event<G>,
    opts: &Options,
) -> Result<(Solution<S>, Vec<EventHit<S>>)>
where
    S: OdeState,
    F: FnMut(f64, &S, &mut S),
    G: FnMut(f64, &S) -> f64,
{
    let mut watch = EventWatch::new(event, &x0)?;
    let sol = dop853::integrate(f, t0, x0, t1, opts, &mut watch)?;
    Ok((sol, watch.hits))
}

/// Propagate a 6-state model without its STM.
pub fn propagate<D: Dynamics>(
    model: &D,
    t0: f64,
    x0: Vec6,
    t1: f64,
    opts: &Options,
) -> Result<Solution<Vec6>> {
    solve(|t, x: &Vec6, dx: &mut Vec6| *dx = model.derivative(t, x), t0, x0, t1, opts)
}

/// Propagate a 6-state model with event location (see [`solve_with_events`]).
pub fn propagate_with_events<D, G>(
    model: &D,
    t0: f64,
    x0: Vec6,
    t1: f64,
    event: Event<G>,
    opts: &Options,
) -> Result<(Solution<Vec6>, Vec<EventHit<Vec6>>)>
where
    D: Dynamics,
    G: FnMut(f64, &Vec6) -> f64,
{
    let f = |t, x: &Vec6, dx: &mut Vec6| *dx = model.derivative(t, x);
    solve_with_events(f, t0, x0, t1, event, opts)
}
