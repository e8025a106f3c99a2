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

use crate::astro::dynamics::Dynamics;
use crate::astro::{Error, Mat6, Result, Vec6};
use nalgebra::{DVector, SVector};

/// Integration settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// Relative tolerance (default 1e-12).
    pub rtol: f64,
    /// Absolute tolerance (default 1e-12).
    pub atol: f64,
    /// Step limit before giving up (default 1_000_000). Counts attempted steps, accepted and
    /// rejected, as Hairer's `NMAX` does.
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
///
/// The integrator works on the components as one contiguous slice, so the same arithmetic
/// (and the same rounding) runs for both storage kinds. The two Runge-Kutta kernels have
/// slice-based default implementations; `SVector` overrides them with fixed-size loops the
/// compiler unrolls and vectorises (same operations in the same order, so the results are
/// identical bit for bit).
pub trait OdeState: Clone + std::fmt::Debug {
    /// Number of components.
    fn dim(&self) -> usize;
    /// A state of the same dimension with all components zero.
    fn zeros_like(&self) -> Self;
    /// The components, contiguous.
    fn components(&self) -> &[f64];
    /// The components, contiguous and writable.
    fn components_mut(&mut self) -> &mut [f64];

    /// One Runge-Kutta stage argument: `self_i = base_i + h * sum_m (c_m * x_m,i)`, the sum
    /// taken in the order of `terms`. All states have the dimension of `self`.
    fn set_stage<const M: usize>(&mut self, base: &Self, h: f64, terms: [(f64, &Self); M]) {
        stage_slices(
            self.components_mut(),
            base.components(),
            h,
            terms.map(|(c, x)| (c, x.components())),
        );
    }

    /// A scaled combination: `self_i = scale * sum_m (c_m * x_m,i)`.
    fn set_combination<const M: usize>(&mut self, scale: f64, terms: [(f64, &Self); M]) {
        combination_slices(self.components_mut(), scale, terms.map(|(c, x)| (c, x.components())));
    }
}

impl<const N: usize> OdeState for SVector<f64, N> {
    fn dim(&self) -> usize {
        N
    }
    fn zeros_like(&self) -> Self {
        Self::zeros()
    }
    fn components(&self) -> &[f64] {
        self.as_slice()
    }
    fn components_mut(&mut self) -> &mut [f64] {
        self.as_mut_slice()
    }
    #[inline(always)]
    fn set_stage<const M: usize>(&mut self, base: &Self, h: f64, terms: [(f64, &Self); M]) {
        // Term by term into a fixed-size accumulator: each pass is a bounds-check-free axpy
        // that vectorises, with the per-component operations of the slice kernel in the same
        // order (0 + c_0 x_0 + c_1 x_1 + ..., then base + h acc).
        let acc = accumulate(terms);
        let b = &base.data.0[0];
        for ((o, &bi), &ai) in self.data.0[0].iter_mut().zip(b).zip(&acc) {
            *o = bi + h * ai;
        }
    }
    #[inline(always)]
    fn set_combination<const M: usize>(&mut self, scale: f64, terms: [(f64, &Self); M]) {
        let acc = accumulate(terms);
        for (o, &ai) in self.data.0[0].iter_mut().zip(&acc) {
            *o = scale * ai;
        }
    }
}

/// sum_m c_m x_m for fixed-size vectors, summed in the order of `terms`.
#[inline(always)]
fn accumulate<const N: usize, const M: usize>(terms: [(f64, &SVector<f64, N>); M]) -> [f64; N] {
    let mut acc = [0.0; N];
    for (c, x) in terms {
        for (a, &xi) in acc.iter_mut().zip(&x.data.0[0]) {
            *a += c * xi;
        }
    }
    acc
}

impl OdeState for DVector<f64> {
    fn dim(&self) -> usize {
        self.len()
    }
    fn zeros_like(&self) -> Self {
        DVector::zeros(self.len())
    }
    fn components(&self) -> &[f64] {
        self.as_slice()
    }
    fn components_mut(&mut self) -> &mut [f64] {
        self.as_mut_slice()
    }
}

/// Counters of one solve.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Stats {
    /// Right-hand-side evaluations (including the one of the initial-step estimate and the 3
    /// dense-output stages of every accepted step).
    pub n_eval: usize,
    /// Accepted steps.
    pub n_accepted: usize,
    /// Rejected steps (all of them, also those before the first accepted step).
    pub n_rejected: usize,
}

/// Direction of a zero crossing of an event function g(t, x), along the direction of
/// integration: integrating backward, `Rising` means g grows as t decreases.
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

/// Queries this close to an end of the span (relative to the larger of |t0|, |t1|) are
/// accepted and clamped to the end: a few ulps of round-off in a caller's `t0 + T`.
const SPAN_TOLERANCE: f64 = 64.0 * f64::EPSILON;

/// A solved trajectory with 7th-order dense output over [t0, t1] (either direction of time).
///
/// Per accepted step it stores the start time, the step size h and Hairer's 8 dense-output
/// coefficient vectors, so that with s = (t - t_start) / h and s1 = 1 - s
/// `x(t) = c0 + s (c1 + s1 (c2 + s (c3 + s1 (c4 + s (c5 + s1 (c6 + s c7))))))`
/// (Hairer's `CONTD8`).
#[derive(Debug, Clone)]
pub struct Solution<S> {
    x0: S,
    final_state: S,
    t0: f64,
    t1: f64,
    /// Step boundaries t0 = times[0], ..., times[n] = t1 for n accepted steps. After an event
    /// stop the last boundary is the event time, inside the last step's original span.
    times: Vec<f64>,
    /// Step size of each accepted step, the scale of the interpolation variable s.
    h: Vec<f64>,
    /// Dense-output coefficients, 8 * dim per step, coefficient-major within a step.
    cont: Vec<f64>,
    stats: Stats,
}

impl<S: OdeState> Solution<S> {
    /// The solution of an empty span: x(t0) = x0 and nothing else.
    fn trivial(t0: f64, x0: S) -> Self {
        Solution {
            final_state: x0.clone(),
            x0,
            t0,
            t1: t0,
            times: vec![t0],
            h: Vec::new(),
            cont: Vec::new(),
            stats: Stats::default(),
        }
    }

    /// Initial time.
    pub fn t0(&self) -> f64 {
        self.t0
    }
    /// Final time (the event time if the solve stopped on an event).
    pub fn t1(&self) -> f64 {
        self.t1
    }
    /// State at the initial time.
    pub fn initial_state(&self) -> &S {
        &self.x0
    }
    /// State at the final time.
    pub fn final_state(&self) -> &S {
        &self.final_state
    }
    /// State at any t in the span, from the dense output; `Error::OutOfSpan` outside it.
    ///
    /// Exactly at t0 and t1 the stored end states are returned; a query within a few ulps
    /// outside the span is clamped to its end.
    pub fn state_at(&self, t: f64) -> Result<S> {
        let mut out = self.x0.zeros_like();
        self.state_at_into(t, &mut out)?;
        Ok(out)
    }
    /// Like [`Solution::state_at`], writing into `out` (no allocation). `out` must have the
    /// dimension of the solution (`Error::InvalidInput` otherwise).
    pub fn state_at_into(&self, t: f64, out: &mut S) -> Result<()> {
        if out.dim() != self.x0.dim() {
            return Err(Error::invalid(
                "output state",
                format!("dimension {} differs from the solution's {}", out.dim(), self.x0.dim()),
            ));
        }
        let (t0, t1) = (self.t0, self.t1);
        let dir = if t1 >= t0 { 1.0 } else { -1.0 };
        let tol = SPAN_TOLERANCE * t0.abs().max(t1.abs()) + f64::MIN_POSITIVE;
        // Written so that a NaN t fails the test.
        let inside = dir * (t - t0) >= -tol && dir * (t - t1) <= tol;
        if !inside {
            return Err(Error::OutOfSpan { t, t0, t1 });
        }
        if t == t1 {
            out.components_mut().copy_from_slice(self.final_state.components());
            return Ok(());
        }
        if t == t0 || self.h.is_empty() {
            out.components_mut().copy_from_slice(self.x0.components());
            return Ok(());
        }
        // Clamp the round-off overshoot onto the span.
        let t = if dir * (t - t0) < 0.0 {
            t0
        } else if dir * (t - t1) > 0.0 {
            t1
        } else {
            t
        };
        let n = self.h.len();
        // Interior boundaries strictly before t (in the direction of integration): that many
        // steps lie wholly before t, so t is in step `i` (a boundary itself is the end, s = 1,
        // of the step before it).
        let i = self.times[1..n].partition_point(|&b| dir * (b - t) < 0.0);
        self.eval_step(i, t, out.components_mut());
        Ok(())
    }
    /// Times of the accepted steps, t0 first and t1 last.
    pub fn step_times(&self) -> Vec<f64> {
        self.times.clone()
    }
    /// Evaluation counters.
    pub fn stats(&self) -> Stats {
        self.stats
    }

    /// Hairer's `CONTD8` on step `i` at time `t`.
    fn eval_step(&self, i: usize, t: f64, out: &mut [f64]) {
        let n = out.len();
        let c = &self.cont[8 * n * i..8 * n * (i + 1)];
        let (c0, c1, c2, c3) = (&c[..n], &c[n..2 * n], &c[2 * n..3 * n], &c[3 * n..4 * n]);
        let (c4, c5, c6, c7) =
            (&c[4 * n..5 * n], &c[5 * n..6 * n], &c[6 * n..7 * n], &c[7 * n..8 * n]);
        let s = (t - self.times[i]) / self.h[i];
        let s1 = 1.0 - s;
        for (j, o) in out.iter_mut().enumerate() {
            let conpar = c4[j] + s * (c5[j] + s1 * (c6[j] + s * c7[j]));
            *o = c0[j] + s * (c1[j] + s1 * (c2[j] + s * (c3[j] + s1 * conpar)));
        }
    }
}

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
    integrate(f, t0, x0, t1, opts, &mut NoEvents)
}

/// Like [`solve`], locating zero crossings of `g(t, x)` in `direction` (a zero at t0 itself is
/// not a crossing). The solve stops at the `stop_after`-th crossing when it is `Some(k)`; the
/// returned solution then ends at that event. All crossings found are returned in time order.
///
/// `g` is evaluated at every step end; a sign change (strict, or onto an exact zero at the
/// step end) in the requested direction is refined with Brent's method on the dense output to
/// about 4 ulps of t. Crossings come in at most one per step: a pair of crossings inside one
/// step leaves no sign change and is not seen. `stop_after: Some(0)` is `Error::InvalidInput`.
#[allow(clippy::too_many_arguments)] // the API contract: problem, event, and settings
pub fn solve_with_events<S, F, G>(
    f: F,
    t0: f64,
    x0: S,
    t1: f64,
    g: G,
    direction: Direction,
    stop_after: Option<usize>,
    opts: &Options,
) -> Result<(Solution<S>, Vec<EventHit<S>>)>
where
    S: OdeState,
    F: FnMut(f64, &S, &mut S),
    G: FnMut(f64, &S) -> f64,
{
    if stop_after == Some(0) {
        return Err(Error::invalid("stop_after", "Some(0): the count of crossings starts at 1"));
    }
    let mut watch = EventWatch {
        g,
        direction,
        stop_after,
        g_prev: f64::NAN,
        hits: Vec::new(),
        buf: x0.zeros_like(),
    };
    let sol = integrate(f, t0, x0, t1, opts, &mut watch)?;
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
#[allow(clippy::too_many_arguments)] // mirrors solve_with_events
pub fn propagate_with_events<D, G>(
    model: &D,
    t0: f64,
    x0: Vec6,
    t1: f64,
    g: G,
    direction: Direction,
    stop_after: Option<usize>,
    opts: &Options,
) -> Result<(Solution<Vec6>, Vec<EventHit<Vec6>>)>
where
    D: Dynamics,
    G: FnMut(f64, &Vec6) -> f64,
{
    let f = |t, x: &Vec6, dx: &mut Vec6| *dx = model.derivative(t, x);
    solve_with_events(f, t0, x0, t1, g, direction, stop_after, opts)
}

/// The 42-component state of a propagation with STM: x (6) then Phi column-major (36).
pub type StmState = SVector<f64, 42>;

/// Pack a state and an STM into the 42-component [`StmState`].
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

/// The STM part (column-major components 6..42) of a packed [`StmState`].
pub fn unpack_stm(y: &StmState) -> Mat6 {
    // The slice has exactly 36 entries (42 - 6), so from_column_slice cannot fail.
    Mat6::from_column_slice(&y.as_slice()[6..])
}

/// The variational right-hand side: x' = f(t, x), Phi' = A(t, x) Phi.
fn stm_rhs<D: Dynamics>(model: &D, t: f64, y: &StmState, dy: &mut StmState) {
    let x = unpack_state(y);
    let phi = unpack_stm(y);
    let dx = model.derivative(t, &x);
    let dphi = model.jacobian(t, &x) * phi;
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
    pub solution: Solution<SVector<f64, 42>>,
}

impl StmTrajectory {
    /// State at t.
    pub fn state_at(&self, t: f64) -> Result<Vec6> {
        self.solution.state_at(t).map(|y| unpack_state(&y))
    }
    /// Phi(t, t0) at t.
    pub fn stm_at(&self, t: f64) -> Result<Mat6> {
        self.solution.state_at(t).map(|y| unpack_stm(&y))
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

/// Propagate a 6-state model with its variational equations Phi' = A(t, x) Phi, Phi(t0) = I.
pub fn propagate_stm<D: Dynamics>(
    model: &D,
    t0: f64,
    x0: Vec6,
    t1: f64,
    opts: &Options,
) -> Result<StmTrajectory> {
    let y0 = pack_stm(&x0, &Mat6::identity());
    let f = |t, y: &StmState, dy: &mut StmState| stm_rhs(model, t, y, dy);
    let solution = solve(f, t0, y0, t1, opts)?;
    Ok(StmTrajectory { solution })
}

/// [`propagate_stm`] with event location on the state: `g(t, x)` sees the 6-state only (see
/// [`solve_with_events`] for the crossing rules). With `stop_after: Some(k)` the trajectory ends
/// at the k-th crossing, so `final_state` / `final_stm` are the state and Phi at the event
/// (e.g. the half-period plane crossing of a periodic-orbit corrector).
#[allow(clippy::too_many_arguments)] // mirrors solve_with_events
pub fn propagate_stm_with_events<D, G>(
    model: &D,
    t0: f64,
    x0: Vec6,
    t1: f64,
    mut g: G,
    direction: Direction,
    stop_after: Option<usize>,
    opts: &Options,
) -> Result<(StmTrajectory, Vec<EventHit<Vec6>>)>
where
    D: Dynamics,
    G: FnMut(f64, &Vec6) -> f64,
{
    let y0 = pack_stm(&x0, &Mat6::identity());
    let f = |t, y: &StmState, dy: &mut StmState| stm_rhs(model, t, y, dy);
    let g42 = |t, y: &StmState| g(t, &unpack_state(y));
    let (solution, hits) = solve_with_events(f, t0, y0, t1, g42, direction, stop_after, opts)?;
    let hits =
        hits.into_iter().map(|h| EventHit { t: h.t, state: unpack_state(&h.state) }).collect();
    Ok((StmTrajectory { solution }, hits))
}

// ---------------------------------------------------------------------------------------------
// The stepper
// ---------------------------------------------------------------------------------------------

/// Hairer's `SAFE`.
const SAFE: f64 = 0.9;
/// 1 / `FAC1` (FAC1 = 0.333): a step shrinks at most by this factor.
const FACC1: f64 = 1.0 / 0.333;
/// 1 / `FAC2` (FAC2 = 6): a step grows at most 6 times.
const FACC2: f64 = 1.0 / 6.0;
/// Hairer's PI-control `BETA`; 0 (plain control) is dop853's default.
const BETA: f64 = 0.0;
/// Error exponent 1/8 - 0.2 BETA (`EXPO1`).
const EXPO1: f64 = 1.0 / 8.0 - BETA * 0.2;
/// Consecutive non-finite step attempts (each shrinking h by 1/3) before giving up.
const MAX_NONFINITE_RETRIES: usize = 40;

/// What the driver asks after every accepted step.
trait Observer<S> {
    /// Called once before stepping with the initial point.
    fn start(&mut self, t0: f64, x0: &S);
    /// Called after an accepted step has been appended to `sol` (its end is `t`, `y`); returns
    /// `Some((t_stop, x_stop))` to end the solution there.
    fn step(&mut self, sol: &Solution<S>, t: f64, y: &S) -> Option<(f64, S)>;
}

/// Plain solve: observe nothing.
struct NoEvents;

impl<S> Observer<S> for NoEvents {
    fn start(&mut self, _t0: f64, _x0: &S) {}
    fn step(&mut self, _sol: &Solution<S>, _t: f64, _y: &S) -> Option<(f64, S)> {
        None
    }
}

/// Event location on the dense output.
struct EventWatch<G, S> {
    g: G,
    direction: Direction,
    stop_after: Option<usize>,
    g_prev: f64,
    hits: Vec<EventHit<S>>,
    buf: S,
}

impl<S: OdeState, G: FnMut(f64, &S) -> f64> Observer<S> for EventWatch<G, S> {
    fn start(&mut self, t0: f64, x0: &S) {
        self.g_prev = (self.g)(t0, x0);
    }

    fn step(&mut self, sol: &Solution<S>, t: f64, y: &S) -> Option<(f64, S)> {
        let g_new = (self.g)(t, y);
        let g_old = self.g_prev;
        self.g_prev = g_new;
        // A zero at the start of a step (in particular at t0) is not a crossing; a zero at the
        // end is, and the next step then starts from zero and does not count it again.
        let rising = g_old < 0.0 && g_new >= 0.0;
        let falling = g_old > 0.0 && g_new <= 0.0;
        let crossed = match self.direction {
            Direction::Rising => rising,
            Direction::Falling => falling,
            Direction::Either => rising || falling,
        };
        if !crossed {
            return None;
        }
        // The step just appended; `sol` has at least one step here.
        let i = sol.h.len() - 1;
        let ta = sol.times[i];
        let (te, state) = if g_new == 0.0 {
            (t, y.clone())
        } else {
            let EventWatch { g, buf, .. } = self;
            let xtol = 4.0 * f64::EPSILON * ta.abs().max(t.abs());
            let te = brent(
                |s| {
                    sol.eval_step(i, s, buf.components_mut());
                    g(s, buf)
                },
                ta,
                t,
                g_old,
                g_new,
                xtol,
            );
            let mut state = y.zeros_like();
            sol.eval_step(i, te, state.components_mut());
            (te, state)
        };
        self.hits.push(EventHit { t: te, state: state.clone() });
        match self.stop_after {
            Some(k) if self.hits.len() >= k => Some((te, state)),
            _ => None,
        }
    }
}

/// Brent's root finder (R. P. Brent, *Algorithms for Minimization without Derivatives*, 1973,
/// ch. 4, `zero`) on a bracket [a, b] with f(a) f(b) <= 0, to an absolute tolerance `xtol`
/// (plus 2 eps |x|). Works for a > b as well.
fn brent<F: FnMut(f64) -> f64>(
    mut f: F,
    mut a: f64,
    mut b: f64,
    mut fa: f64,
    mut fb: f64,
    xtol: f64,
) -> f64 {
    let mut c = b;
    let mut fc = fb;
    let mut d = b - a;
    let mut e = d;
    for _ in 0..200 {
        if (fb > 0.0 && fc > 0.0) || (fb < 0.0 && fc < 0.0) {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol1 = 2.0 * f64::EPSILON * b.abs() + 0.5 * xtol;
        let xm = 0.5 * (c - b);
        if xm.abs() <= tol1 || fb == 0.0 {
            return b;
        }
        if e.abs() >= tol1 && fa.abs() > fb.abs() {
            // Inverse quadratic interpolation, or the secant when only two points differ.
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * xm * s;
                q = 1.0 - s;
            } else {
                let qq = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * xm * qq * (qq - r) - (b - a) * (r - 1.0));
                q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * xm * q - (tol1 * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = xm;
                e = d;
            }
        } else {
            d = xm;
            e = d;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol1 { d } else { tol1.copysign(xm) };
        fb = f(b);
    }
    b
}

/// out_i = base_i + h * sum_m coef_m * term_m,i : one Runge-Kutta stage argument in one pass.
/// A slice shorter than `out` (a right-hand side that changed the dimension of a `DVector`)
/// reads as NaN instead of panicking; the driver reports the dimension error.
fn stage_slices<const M: usize>(out: &mut [f64], base: &[f64], h: f64, terms: [(f64, &[f64]); M]) {
    for (i, o) in out.iter_mut().enumerate() {
        let mut acc = 0.0;
        for (c, x) in &terms {
            acc += c * x.get(i).copied().unwrap_or(f64::NAN);
        }
        *o = base.get(i).copied().unwrap_or(f64::NAN) + h * acc;
    }
}

/// out_i = scale * sum_m coef_m * term_m,i (short slices read as NaN, see [`stage_slices`]).
fn combination_slices<const M: usize>(out: &mut [f64], scale: f64, terms: [(f64, &[f64]); M]) {
    for (i, o) in out.iter_mut().enumerate() {
        let mut acc = 0.0;
        for (c, x) in &terms {
            acc += c * x.get(i).copied().unwrap_or(f64::NAN);
        }
        *o = scale * acc;
    }
}

/// A right-hand side must not change the dimension of its output (possible with `DVector`).
fn check_dims<S: OdeState>(k: &[S], n: usize, t: f64) -> Result<()> {
    match k.iter().find(|s| s.dim() != n) {
        Some(bad) => Err(Error::invalid(
            "right-hand side",
            format!(
                "at t = {t} it wrote a derivative of dimension {} for a state of {n}",
                bad.dim()
            ),
        )),
        None => Ok(()),
    }
}

fn all_finite(x: &[f64]) -> bool {
    x.iter().all(|v| v.is_finite())
}

fn check_tolerance(name: &'static str, value: f64) -> Result<()> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(Error::invalid(name, format!("{value} must be positive and finite")))
    }
}

/// Hairer's `HINIT`: a first step from the size of x0, f(t0, x0) and an estimate of the second
/// derivative by one explicit Euler step (Hairer, Nørsett & Wanner, Sec. II.4).
#[allow(clippy::too_many_arguments)] // private helper: the solver's buffers
fn initial_step<S: OdeState, F: FnMut(f64, &S, &mut S)>(
    f: &mut F,
    t0: f64,
    y0: &S,
    f0: &S,
    dir: f64,
    hmax: f64,
    opts: &Options,
    y1: &mut S,
    f1: &mut S,
) -> f64 {
    let (rtol, atol) = (opts.rtol, opts.atol);
    let (mut dnf, mut dny) = (0.0, 0.0);
    for (&y, &d) in y0.components().iter().zip(f0.components()) {
        let sk = atol + rtol * y.abs();
        dnf += (d / sk) * (d / sk);
        dny += (y / sk) * (y / sk);
    }
    let mut h = if dnf <= 1e-10 || dny <= 1e-10 { 1e-6 } else { (dny / dnf).sqrt() * 0.01 };
    h = h.min(hmax);
    y1.set_stage(y0, dir * h, [(1.0, f0)]);
    f(t0 + dir * h, y1, f1);
    let mut der2 = 0.0;
    for ((&y, &a), &b) in y0.components().iter().zip(f0.components()).zip(f1.components()) {
        let sk = atol + rtol * y.abs();
        der2 += ((b - a) / sk) * ((b - a) / sk);
    }
    let der2 = der2.sqrt() / h;
    // f64::max ignores a NaN operand, so a non-finite f1 falls back on the f0 estimate.
    let der12 = der2.max(dnf.sqrt());
    let h1 = if der12 <= 1e-15 { (1e-6f64).max(h * 1e-3) } else { (0.01 / der12).powf(1.0 / 8.0) };
    let h = (100.0 * h).min(h1).min(hmax);
    dir * h
}

/// The DOP853 driver shared by all public entry points.
///
/// On x86-64 CPUs with AVX2 the driver runs in a copy compiled for AVX2 (wider vectors in the
/// stage combinations, about twice as fast there). Only AVX2 is enabled, not FMA, so every
/// operation rounds as in the baseline build and the results do not depend on the CPU.
fn integrate<S, F, O>(
    f: F,
    t0: f64,
    x0: S,
    t1: f64,
    opts: &Options,
    obs: &mut O,
) -> Result<Solution<S>>
where
    S: OdeState,
    F: FnMut(f64, &S, &mut S),
    O: Observer<S>,
{
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: `integrate_avx2` only requires AVX2, which the running CPU has (detected
            // just above).
            return unsafe { integrate_avx2(f, t0, x0, t1, opts, obs) };
        }
    }
    integrate_impl(f, t0, x0, t1, opts, obs)
}

/// [`integrate_impl`] compiled with AVX2 enabled.
///
/// # Safety
/// The CPU must support AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn integrate_avx2<S, F, O>(
    f: F,
    t0: f64,
    x0: S,
    t1: f64,
    opts: &Options,
    obs: &mut O,
) -> Result<Solution<S>>
where
    S: OdeState,
    F: FnMut(f64, &S, &mut S),
    O: Observer<S>,
{
    integrate_impl(f, t0, x0, t1, opts, obs)
}

/// The DOP853 stepping loop (Hairer's `DP86CO`).
#[inline(always)]
fn integrate_impl<S, F, O>(
    mut f: F,
    t0: f64,
    x0: S,
    t1: f64,
    opts: &Options,
    obs: &mut O,
) -> Result<Solution<S>>
where
    S: OdeState,
    F: FnMut(f64, &S, &mut S),
    O: Observer<S>,
{
    use tableau::*;

    if !t0.is_finite() {
        return Err(Error::invalid("initial time", format!("{t0} is not finite")));
    }
    if !t1.is_finite() {
        return Err(Error::invalid("final time", format!("{t1} is not finite")));
    }
    check_tolerance("relative tolerance", opts.rtol)?;
    check_tolerance("absolute tolerance", opts.atol)?;
    if let Some(h) = opts.h_initial {
        check_tolerance("initial step", h.abs())?;
    }
    if let Some(h) = opts.h_max {
        check_tolerance("maximum step", h)?;
    }
    let n = x0.dim();
    if n == 0 {
        return Err(Error::invalid("initial state", "the state has no components"));
    }
    if !all_finite(x0.components()) {
        return Err(Error::invalid("initial state", format!("{:?} is not finite", x0)));
    }
    obs.start(t0, &x0);
    if t0 == t1 {
        return Ok(Solution::trivial(t0, x0));
    }

    let dir = if t1 > t0 { 1.0 } else { -1.0 };
    let span = (t1 - t0).abs();
    let hmax = opts.h_max.unwrap_or(span);
    // Below this |h| the step no longer changes t meaningfully (Hairer: 0.1|h| <= |t| uround).
    let h_floor_scale = 10.0 * f64::EPSILON;

    let mut stats = Stats::default();
    let mut sol = Solution {
        final_state: x0.clone(),
        x0: x0.clone(),
        t0,
        t1,
        times: vec![t0],
        h: Vec::new(),
        cont: Vec::with_capacity(8 * n * 64),
        stats,
    };

    // Stage buffers, allocated once: k[0..12] the 12 stages (k[0] = f(t, y)), k[12] the
    // derivative at the new point, k[13..16] the dense-output stages (0-based Hairer k_{j+1}).
    let mut k: [S; 16] = std::array::from_fn(|_| x0.zeros_like());
    let mut ys = x0.zeros_like();
    let mut incr = x0.zeros_like();
    let mut ynew = x0.zeros_like();
    let mut y = x0;
    let mut t = t0;

    f(t, &y, &mut k[0]);
    stats.n_eval += 1;
    check_dims(&k[..1], n, t)?;
    if !all_finite(k[0].components()) {
        return Err(Error::Integration {
            t,
            reason: "the right-hand side is not finite at the initial state".into(),
        });
    }

    let mut h = match opts.h_initial {
        Some(h0) => dir * h0.abs().min(hmax),
        None => {
            let (k0, rest) = k.split_at_mut(1);
            stats.n_eval += 1;
            initial_step(&mut f, t, &y, &k0[0], dir, hmax, opts, &mut ys, &mut rest[0])
        }
    };
    if !(h.is_finite() && h != 0.0) {
        h = dir * (1e-6 * span).min(hmax);
    }

    let mut facold: f64 = 1e-4;
    let mut reject = false;
    let mut n_steps = 0usize;
    let mut nonfinite_retries = 0usize;

    loop {
        if n_steps >= opts.max_steps {
            return Err(Error::Integration {
                t,
                reason: format!(
                    "maximum number of steps ({}) reached before t1 = {t1} (h = {h:.3e})",
                    opts.max_steps
                ),
            });
        }
        if h.abs() <= h_floor_scale * t.abs().max(span) {
            let why = if nonfinite_retries > 0 {
                " after the right-hand side returned non-finite values"
            } else {
                ""
            };
            return Err(Error::Integration {
                t,
                reason: format!("step size underflow (h = {h:.3e}){why}"),
            });
        }
        let mut last = false;
        if dir * (t + 1.01 * h - t1) > 0.0 {
            h = t1 - t;
            last = true;
        }
        n_steps += 1;

        // ---- the 12 stages (Hairer's dop853 tableau, 0-based stage index) ----
        {
            macro_rules! kk {
                ($j:expr) => {
                    &k[$j]
                };
            }
            ys.set_stage(&y, h, [(A21, kk!(0))]);
            f(t + C2 * h, &ys, &mut k[1]);
            ys.set_stage(&y, h, [(A31, kk!(0)), (A32, kk!(1))]);
            f(t + C3 * h, &ys, &mut k[2]);
            ys.set_stage(&y, h, [(A41, kk!(0)), (A43, kk!(2))]);
            f(t + C4 * h, &ys, &mut k[3]);
            ys.set_stage(&y, h, [(A51, kk!(0)), (A53, kk!(2)), (A54, kk!(3))]);
            f(t + C5 * h, &ys, &mut k[4]);
            ys.set_stage(&y, h, [(A61, kk!(0)), (A64, kk!(3)), (A65, kk!(4))]);
            f(t + C6 * h, &ys, &mut k[5]);
            ys.set_stage(&y, h, [(A71, kk!(0)), (A74, kk!(3)), (A75, kk!(4)), (A76, kk!(5))]);
            f(t + C7 * h, &ys, &mut k[6]);
            ys.set_stage(
                &y,
                h,
                [(A81, kk!(0)), (A84, kk!(3)), (A85, kk!(4)), (A86, kk!(5)), (A87, kk!(6))],
            );
            f(t + C8 * h, &ys, &mut k[7]);
            ys.set_stage(
                &y,
                h,
                [
                    (A91, kk!(0)),
                    (A94, kk!(3)),
                    (A95, kk!(4)),
                    (A96, kk!(5)),
                    (A97, kk!(6)),
                    (A98, kk!(7)),
                ],
            );
            f(t + C9 * h, &ys, &mut k[8]);
            ys.set_stage(
                &y,
                h,
                [
                    (A101, kk!(0)),
                    (A104, kk!(3)),
                    (A105, kk!(4)),
                    (A106, kk!(5)),
                    (A107, kk!(6)),
                    (A108, kk!(7)),
                    (A109, kk!(8)),
                ],
            );
            f(t + C10 * h, &ys, &mut k[9]);
            ys.set_stage(
                &y,
                h,
                [
                    (A111, kk!(0)),
                    (A114, kk!(3)),
                    (A115, kk!(4)),
                    (A116, kk!(5)),
                    (A117, kk!(6)),
                    (A118, kk!(7)),
                    (A119, kk!(8)),
                    (A1110, kk!(9)),
                ],
            );
            f(t + C11 * h, &ys, &mut k[10]);
            ys.set_stage(
                &y,
                h,
                [
                    (A121, kk!(0)),
                    (A124, kk!(3)),
                    (A125, kk!(4)),
                    (A126, kk!(5)),
                    (A127, kk!(6)),
                    (A128, kk!(7)),
                    (A129, kk!(8)),
                    (A1210, kk!(9)),
                    (A1211, kk!(10)),
                ],
            );
            f(t + h, &ys, &mut k[11]);
            stats.n_eval += 11;
            check_dims(&k[..12], n, t)?;

            // 8th-order increment and solution.
            incr.set_combination(
                1.0,
                [
                    (B1, kk!(0)),
                    (B6, kk!(5)),
                    (B7, kk!(6)),
                    (B8, kk!(7)),
                    (B9, kk!(8)),
                    (B10, kk!(9)),
                    (B11, kk!(10)),
                    (B12, kk!(11)),
                ],
            );
        }
        ynew.set_stage(&y, h, [(1.0, &incr)]);

        // ---- error estimate: 5th-order (ER) and 3rd-order (B - BHH) parts, Hairer's norm ----
        let (mut err5, mut err3) = (0.0, 0.0);
        let mut finite = true;
        {
            let yv = &y.components()[..n];
            let yn = &ynew.components()[..n];
            let inc = &incr.components()[..n];
            let k0 = &k[0].components()[..n];
            let k5 = &k[5].components()[..n];
            let k6 = &k[6].components()[..n];
            let k7 = &k[7].components()[..n];
            let k8 = &k[8].components()[..n];
            let k9 = &k[9].components()[..n];
            let k10 = &k[10].components()[..n];
            let k11 = &k[11].components()[..n];
            for i in 0..n {
                finite &= yn[i].is_finite();
                let sk = opts.atol + opts.rtol * yv[i].abs().max(yn[i].abs());
                let e3 = inc[i] - BHH1 * k0[i] - BHH2 * k8[i] - BHH3 * k11[i];
                let e5 = ER1 * k0[i]
                    + ER6 * k5[i]
                    + ER7 * k6[i]
                    + ER8 * k7[i]
                    + ER9 * k8[i]
                    + ER10 * k9[i]
                    + ER11 * k10[i]
                    + ER12 * k11[i];
                err3 += (e3 / sk) * (e3 / sk);
                err5 += (e5 / sk) * (e5 / sk);
            }
        }
        let mut deno = err5 + 0.01 * err3;
        if deno <= 0.0 {
            deno = 1.0;
        }
        let err = h.abs() * err5 * (1.0 / (n as f64 * deno)).sqrt();

        if !(finite && err.is_finite()) {
            // An infinite error: shrink as far as one rejection may, and retry.
            nonfinite_retries += 1;
            if nonfinite_retries > MAX_NONFINITE_RETRIES {
                return Err(Error::Integration {
                    t,
                    reason: format!(
                        "non-finite state or derivative in {nonfinite_retries} consecutive step \
                         attempts (h = {h:.3e})"
                    ),
                });
            }
            stats.n_rejected += 1;
            reject = true;
            h /= FACC1;
            continue;
        }

        // ---- step-size control (Hairer's dop853, with FAC1 = 0.333, FAC2 = 6) ----
        let fac11 = err.powf(EXPO1);
        let fac = if BETA > 0.0 { fac11 / facold.powf(BETA) } else { fac11 };
        // err is finite here (checked above), so fac is not NaN and clamp cannot panic.
        let fac = (fac / SAFE).clamp(FACC2, FACC1);
        let mut hnew = h / fac;

        if err > 1.0 {
            stats.n_rejected += 1;
            reject = true;
            h /= FACC1.min(fac11 / SAFE);
            continue;
        }

        // ---- accepted: derivative at the new point and the 3 dense-output stages ----
        let t_new = if last { t1 } else { t + h };
        f(t_new, &ynew, &mut k[12]);
        {
            macro_rules! kk {
                ($j:expr) => {
                    &k[$j]
                };
            }
            ys.set_stage(
                &y,
                h,
                [
                    (A141, kk!(0)),
                    (A147, kk!(6)),
                    (A148, kk!(7)),
                    (A149, kk!(8)),
                    (A1410, kk!(9)),
                    (A1411, kk!(10)),
                    (A1412, kk!(11)),
                    (A1413, kk!(12)),
                ],
            );
            f(t + C14 * h, &ys, &mut k[13]);
            ys.set_stage(
                &y,
                h,
                [
                    (A151, kk!(0)),
                    (A156, kk!(5)),
                    (A157, kk!(6)),
                    (A158, kk!(7)),
                    (A1511, kk!(10)),
                    (A1512, kk!(11)),
                    (A1513, kk!(12)),
                    (A1514, kk!(13)),
                ],
            );
            f(t + C15 * h, &ys, &mut k[14]);
            ys.set_stage(
                &y,
                h,
                [
                    (A161, kk!(0)),
                    (A166, kk!(5)),
                    (A167, kk!(6)),
                    (A168, kk!(7)),
                    (A169, kk!(8)),
                    (A1613, kk!(12)),
                    (A1614, kk!(13)),
                    (A1615, kk!(14)),
                ],
            );
            f(t + C16 * h, &ys, &mut k[15]);
            stats.n_eval += 4;
            check_dims(&k[12..], n, t)?;
        }
        if !k[12..16].iter().all(|s| all_finite(s.components())) {
            nonfinite_retries += 1;
            if nonfinite_retries > MAX_NONFINITE_RETRIES {
                return Err(Error::Integration {
                    t,
                    reason: format!(
                        "non-finite derivative in {nonfinite_retries} consecutive step attempts \
                         (h = {h:.3e})"
                    ),
                });
            }
            stats.n_rejected += 1;
            reject = true;
            h /= FACC1;
            continue;
        }
        nonfinite_retries = 0;
        facold = err.max(1e-4);
        stats.n_accepted += 1;

        // ---- dense-output coefficients (Hairer's CONT(1..8)) ----
        {
            let base = sol.cont.len();
            sol.cont.resize(base + 8 * n, 0.0);
            let dst = &mut sol.cont[base..];
            let (c0, rest) = dst.split_at_mut(n);
            let (c1, rest) = rest.split_at_mut(n);
            let (c2, rest) = rest.split_at_mut(n);
            let (c3, rest) = rest.split_at_mut(n);
            let (c4, rest) = rest.split_at_mut(n);
            let (c5, rest) = rest.split_at_mut(n);
            let (c6, c7) = rest.split_at_mut(n);
            let yv = &y.components()[..n];
            let yn = &ynew.components()[..n];
            let k0 = &k[0].components()[..n];
            let k12 = &k[12].components()[..n];
            for i in 0..n {
                let ydiff = yn[i] - yv[i];
                let bspl = h * k0[i] - ydiff;
                c0[i] = yv[i];
                c1[i] = ydiff;
                c2[i] = bspl;
                c3[i] = ydiff - h * k12[i] - bspl;
            }
            // ys is free now: build each row there (fixed-size kernel), then store it.
            macro_rules! dense_row {
                ($out:expr, $d:ident) => {
                    ys.set_combination(
                        h,
                        [
                            ($d[0], &k[0]),
                            ($d[1], &k[5]),
                            ($d[2], &k[6]),
                            ($d[3], &k[7]),
                            ($d[4], &k[8]),
                            ($d[5], &k[9]),
                            ($d[6], &k[10]),
                            ($d[7], &k[11]),
                            ($d[8], &k[12]),
                            ($d[9], &k[13]),
                            ($d[10], &k[14]),
                            ($d[11], &k[15]),
                        ],
                    );
                    $out.copy_from_slice(ys.components());
                };
            }
            dense_row!(c4, D4);
            dense_row!(c5, D5);
            dense_row!(c6, D6);
            dense_row!(c7, D7);
        }
        sol.times.push(t_new);
        sol.h.push(h);

        // Advance: y <- ynew, k[0] <- f(t_new, y_new) (FSAL).
        std::mem::swap(&mut y, &mut ynew);
        k.swap(0, 12);
        t = t_new;

        if let Some((te, xe)) = obs.step(&sol, t, &y) {
            if let Some(end) = sol.times.last_mut() {
                *end = te;
            }
            sol.t1 = te;
            sol.final_state = xe;
            sol.stats = stats;
            return Ok(sol);
        }
        if last {
            sol.final_state = y;
            sol.stats = stats;
            return Ok(sol);
        }

        if hnew.abs() > hmax {
            hnew = dir * hmax;
        }
        if reject {
            hnew = dir * hnew.abs().min(h.abs());
        }
        reject = false;
        h = hnew;
    }
}

/// The DOP853 coefficients of Hairer's `dop853.f` (E. Hairer, G. Wanner; Hairer, Nørsett &
/// Wanner, *Solving ODEs I*, Sec. II.5), digits as published there. Names are Hairer's 1-based
/// ones: `Aij` is a_{i,j}, `Ci` is c_i, `Bi` the 8th-order weights, `BHHi` the 3rd-order
/// weights (on stages 1, 9, 12), `ERi` the 5th-order error weights, `A14j..A16j` the three
/// dense-output stages (stage 13 is f(t + h, y1)), `D4..D7` the dense-output coefficients on
/// the stages 1, 6..16.
#[allow(clippy::excessive_precision, clippy::unreadable_literal)]
mod tableau {
    pub const C2: f64 = 0.526001519587677318785587544488e-01;
    pub const C3: f64 = 0.789002279381515978178381316732e-01;
    pub const C4: f64 = 0.118350341907227396726757197510;
    pub const C5: f64 = 0.281649658092772603273242802490;
    pub const C6: f64 = 0.333333333333333333333333333333;
    pub const C7: f64 = 0.25;
    pub const C8: f64 = 0.307692307692307692307692307692;
    pub const C9: f64 = 0.651282051282051282051282051282;
    pub const C10: f64 = 0.6;
    pub const C11: f64 = 0.857142857142857142857142857142;
    pub const C14: f64 = 0.1;
    pub const C15: f64 = 0.2;
    pub const C16: f64 = 0.777777777777777777777777777778;

    pub const B1: f64 = 5.42937341165687622380535766363e-2;
    pub const B6: f64 = 4.45031289275240888144113950566;
    pub const B7: f64 = 1.89151789931450038304281599044;
    pub const B8: f64 = -5.8012039600105847814672114227;
    pub const B9: f64 = 3.1116436695781989440891606237e-1;
    pub const B10: f64 = -1.52160949662516078556178806805e-1;
    pub const B11: f64 = 2.01365400804030348374776537501e-1;
    pub const B12: f64 = 4.47106157277725905176885569043e-2;

    pub const BHH1: f64 = 0.244094488188976377952755905512;
    pub const BHH2: f64 = 0.733846688281611857341361741547;
    pub const BHH3: f64 = 0.220588235294117647058823529412e-1;

    pub const ER1: f64 = 0.1312004499419488073250102996e-1;
    pub const ER6: f64 = -0.1225156446376204440720569753e1;
    pub const ER7: f64 = -0.4957589496572501915214079952;
    pub const ER8: f64 = 0.1664377182454986536961530415e1;
    pub const ER9: f64 = -0.3503288487499736816886487290;
    pub const ER10: f64 = 0.3341791187130174790297318841;
    pub const ER11: f64 = 0.8192320648511571246570742613e-1;
    pub const ER12: f64 = -0.2235530786388629525884427845e-1;

    pub const A21: f64 = 5.26001519587677318785587544488e-2;
    pub const A31: f64 = 1.97250569845378994544595329183e-2;
    pub const A32: f64 = 5.91751709536136983633785987549e-2;
    pub const A41: f64 = 2.95875854768068491816892993775e-2;
    pub const A43: f64 = 8.87627564304205475450678981324e-2;
    pub const A51: f64 = 2.41365134159266685502369798665e-1;
    pub const A53: f64 = -8.84549479328286085344864962717e-1;
    pub const A54: f64 = 9.24834003261792003115737966543e-1;
    pub const A61: f64 = 3.7037037037037037037037037037e-2;
    pub const A64: f64 = 1.70828608729473871279604482173e-1;
    pub const A65: f64 = 1.25467687566822425016691814123e-1;
    pub const A71: f64 = 3.7109375e-2;
    pub const A74: f64 = 1.70252211019544039314978060272e-1;
    pub const A75: f64 = 6.02165389804559606850219397283e-2;
    pub const A76: f64 = -1.7578125e-2;
    pub const A81: f64 = 3.70920001185047927108779319836e-2;
    pub const A84: f64 = 1.70383925712239993810214054705e-1;
    pub const A85: f64 = 1.07262030446373284651809199168e-1;
    pub const A86: f64 = -1.53194377486244017527936158236e-2;
    pub const A87: f64 = 8.27378916381402288758473766002e-3;
    pub const A91: f64 = 6.24110958716075717114429577812e-1;
    pub const A94: f64 = -3.36089262944694129406857109825;
    pub const A95: f64 = -8.68219346841726006818189891453e-1;
    pub const A96: f64 = 2.75920996994467083049415600797e1;
    pub const A97: f64 = 2.01540675504778934086186788979e1;
    pub const A98: f64 = -4.34898841810699588477366255144e1;
    pub const A101: f64 = 4.77662536438264365890433908527e-1;
    pub const A104: f64 = -2.48811461997166764192642586468;
    pub const A105: f64 = -5.90290826836842996371446475743e-1;
    pub const A106: f64 = 2.12300514481811942347288949897e1;
    pub const A107: f64 = 1.52792336328824235832596922938e1;
    pub const A108: f64 = -3.32882109689848629194453265587e1;
    pub const A109: f64 = -2.03312017085086261358222928593e-2;
    pub const A111: f64 = -9.3714243008598732571704021658e-1;
    pub const A114: f64 = 5.18637242884406370830023853209;
    pub const A115: f64 = 1.09143734899672957818500254654;
    pub const A116: f64 = -8.14978701074692612513997267357;
    pub const A117: f64 = -1.85200656599969598641566180701e1;
    pub const A118: f64 = 2.27394870993505042818970056734e1;
    pub const A119: f64 = 2.49360555267965238987089396762;
    pub const A1110: f64 = -3.0467644718982195003823669022;
    pub const A121: f64 = 2.27331014751653820792359768449;
    pub const A124: f64 = -1.05344954667372501984066689879e1;
    pub const A125: f64 = -2.00087205822486249909675718444;
    pub const A126: f64 = -1.79589318631187989172765950534e1;
    pub const A127: f64 = 2.79488845294199600508499808837e1;
    pub const A128: f64 = -2.85899827713502369474065508674;
    pub const A129: f64 = -8.87285693353062954433549289258;
    pub const A1210: f64 = 1.23605671757943030647266201528e1;
    pub const A1211: f64 = 6.43392746015763530355970484046e-1;

    pub const A141: f64 = 5.61675022830479523392909219681e-2;
    pub const A147: f64 = 2.53500210216624811088794765333e-1;
    pub const A148: f64 = -2.46239037470802489917441475441e-1;
    pub const A149: f64 = -1.24191423263816360469010140626e-1;
    pub const A1410: f64 = 1.5329179827876569731206322685e-1;
    pub const A1411: f64 = 8.20105229563468988491666602057e-3;
    pub const A1412: f64 = 7.56789766054569976138603589584e-3;
    pub const A1413: f64 = -8.298e-3;
    pub const A151: f64 = 3.18346481635021405060768473261e-2;
    pub const A156: f64 = 2.83009096723667755288322961402e-2;
    pub const A157: f64 = 5.35419883074385676223797384372e-2;
    pub const A158: f64 = -5.49237485713909884646569340306e-2;
    pub const A1511: f64 = -1.08347328697249322858509316994e-4;
    pub const A1512: f64 = 3.82571090835658412954920192323e-4;
    pub const A1513: f64 = -3.40465008687404560802977114492e-4;
    pub const A1514: f64 = 1.41312443674632500278074618366e-1;
    pub const A161: f64 = -4.28896301583791923408573538692e-1;
    pub const A166: f64 = -4.69762141536116384314449447206;
    pub const A167: f64 = 7.68342119606259904184240953878;
    pub const A168: f64 = 4.06898981839711007970213554331;
    pub const A169: f64 = 3.56727187455281109270669543021e-1;
    pub const A1613: f64 = -1.39902416515901462129418009734e-3;
    pub const A1614: f64 = 2.9475147891527723389556272149;
    pub const A1615: f64 = -9.15095847217987001081870187138;

    /// Hairer's D41, D46..D416 (stages 1, 6, 7, ..., 16).
    pub const D4: [f64; 12] = [
        -0.84289382761090128651353491142e1,
        0.56671495351937776962531783590,
        -0.30689499459498916912797304727e1,
        0.23846676565120698287728149680e1,
        0.21170345824450282767155149946e1,
        -0.87139158377797299206789907490,
        0.22404374302607882758541771650e1,
        0.63157877876946881815570249290,
        -0.88990336451333310820698117400e-1,
        0.18148505520854727256656404962e2,
        -0.91946323924783554000451984436e1,
        -0.44360363875948939664310572000e1,
    ];
    /// Hairer's D51, D56..D516.
    pub const D5: [f64; 12] = [
        0.10427508642579134603413151009e2,
        0.24228349177525818288430175319e3,
        0.16520045171727028198505394887e3,
        -0.37454675472269020279518312152e3,
        -0.22113666853125306036270938578e2,
        0.77334326684722638389603898808e1,
        -0.30674084731089398182061213626e2,
        -0.93321305264302278729567221706e1,
        0.15697238121770843886131091075e2,
        -0.31139403219565177677282850411e2,
        -0.93529243588444783865713862664e1,
        0.35816841486394083752465898540e2,
    ];
    /// Hairer's D61, D66..D616.
    pub const D6: [f64; 12] = [
        0.19985053242002433820987653617e2,
        -0.38703730874935176555105901742e3,
        -0.18917813819516756882830838328e3,
        0.52780815920542364900561016686e3,
        -0.11573902539959630126141871134e2,
        0.68812326946963000169666922661e1,
        -0.10006050966910838403183860980e1,
        0.77771377980534432092869265740,
        -0.27782057523535084065932004339e1,
        -0.60196695231264120758267380846e2,
        0.84320405506677161018159903784e2,
        0.11992291136182789328035130030e2,
    ];
    /// Hairer's D71, D76..D716.
    pub const D7: [f64; 12] = [
        -0.25693933462703749003312586129e2,
        -0.15418974869023643374053993627e3,
        -0.23152937917604549567536039109e3,
        0.35763911791061412378285349910e3,
        0.93405324183624310003907691704e2,
        -0.37458323136451633156875139351e2,
        0.10409964950896230045147246184e3,
        0.29840293426660503123344363579e2,
        -0.43533456590011143754432175058e2,
        0.96324553959188282948394950600e2,
        -0.39177261675615439165231486172e2,
        -0.14972683625798562581422125276e3,
    ];
}

#[cfg(test)]
mod tests {
    use super::tableau::*;

    /// Row sums of the tableau equal the nodes (c_i = sum_j a_ij): a typo check.
    #[test]
    fn tableau_rows_sum_to_nodes() {
        let rows: [(f64, f64); 14] = [
            (C2, A21),
            (C3, A31 + A32),
            (C4, A41 + A43),
            (C5, A51 + A53 + A54),
            (C6, A61 + A64 + A65),
            (C7, A71 + A74 + A75 + A76),
            (C8, A81 + A84 + A85 + A86 + A87),
            (C9, A91 + A94 + A95 + A96 + A97 + A98),
            (C10, A101 + A104 + A105 + A106 + A107 + A108 + A109),
            (C11, A111 + A114 + A115 + A116 + A117 + A118 + A119 + A1110),
            (1.0, A121 + A124 + A125 + A126 + A127 + A128 + A129 + A1210 + A1211),
            (C14, A141 + A147 + A148 + A149 + A1410 + A1411 + A1412 + A1413),
            (C15, A151 + A156 + A157 + A158 + A1511 + A1512 + A1513 + A1514),
            (C16, A161 + A166 + A167 + A168 + A169 + A1613 + A1614 + A1615),
        ];
        for (i, (c, s)) in rows.iter().enumerate() {
            assert!((c - s).abs() < 1e-14, "row {i}: c = {c}, sum a = {s}");
        }
        let b = B1 + B6 + B7 + B8 + B9 + B10 + B11 + B12;
        assert!((b - 1.0).abs() < 1e-14);
        assert!((BHH1 + BHH2 + BHH3 - 1.0).abs() < 1e-14);
        let er = ER1 + ER6 + ER7 + ER8 + ER9 + ER10 + ER11 + ER12;
        assert!(er.abs() < 1e-14);
        // The dense-output rows c4..c7 vanish for f = const (sum of d_j = 0).
        for d in [D4, D5, D6, D7] {
            assert!(d.iter().sum::<f64>().abs() < 1e-11);
        }
    }
}
