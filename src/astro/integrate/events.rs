//! Event location: zero crossings of g(t, x) found at step ends and refined with Brent's
//! method on the dense output.
//!
//! g is evaluated at every accepted step end; a sign change (strict, or onto an exact zero at
//! the step end) in the requested direction is refined to about 4 ulps of t. Crossings come in
//! at most one per step: a pair of crossings inside one step leaves no sign change and is not
//! seen. A zero at t0 itself is not a crossing.

use super::solution::Solution;
use super::state::OdeState;
use crate::astro::{Error, Result};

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

/// An event: the zero crossings of g(t, x) in one direction, optionally ending the solve at
/// the k-th of them.
#[derive(Debug, Clone, Copy)]
pub struct Event<G> {
    /// The event function g(t, x).
    pub g: G,
    /// Which crossings count.
    pub direction: Direction,
    /// `Some(k)` ends the solve at the k-th crossing (k >= 1); `None` records them all.
    pub stop_after: Option<usize>,
}

impl<G> Event<G> {
    /// Every crossing of g in `direction`, recorded without stopping.
    pub fn new(g: G, direction: Direction) -> Self {
        Event { g, direction, stop_after: None }
    }

    /// The same event ending the solve at its k-th crossing.
    pub fn stop_after(self, k: usize) -> Self {
        Event { stop_after: Some(k), ..self }
    }
}

/// What the driver asks after every accepted step.
pub(super) trait Observer<S> {
    /// Called once before stepping with the initial point.
    fn start(&mut self, t0: f64, x0: &S);
    /// Called after an accepted step has been appended to `sol` (its end is `t`, `y`); returns
    /// `Some((t_stop, x_stop))` to end the solution there.
    fn step(&mut self, sol: &Solution<S>, t: f64, y: &S) -> Option<(f64, S)>;
    /// Whether the solution keeps its dense output (3 more stages a step). The steps and the
    /// end state do not depend on it.
    fn dense(&self) -> bool {
        true
    }
}

/// Plain solve: observe nothing.
pub(super) struct NoEvents;

impl<S> Observer<S> for NoEvents {
    fn start(&mut self, _t0: f64, _x0: &S) {}
    fn step(&mut self, _sol: &Solution<S>, _t: f64, _y: &S) -> Option<(f64, S)> {
        None
    }
}

/// Plain solve that keeps only the end states (no dense output): for a caller that needs
/// x(t1) alone (a Newton iteration of the periodic-orbit corrector).
pub(super) struct EndsOnly;

impl<S> Observer<S> for EndsOnly {
    fn start(&mut self, _t0: f64, _x0: &S) {}
    fn step(&mut self, _sol: &Solution<S>, _t: f64, _y: &S) -> Option<(f64, S)> {
        None
    }
    fn dense(&self) -> bool {
        false
    }
}

/// Event location on the dense output.
pub(super) struct EventWatch<G, S> {
    g: G,
    direction: Direction,
    stop_after: Option<usize>,
    g_prev: f64,
    /// The crossings found, in time order.
    pub(super) hits: Vec<EventHit<S>>,
    buf: S,
}

impl<G, S: OdeState> EventWatch<G, S> {
    /// Watch `event` on states shaped like `x0`; `stop_after: Some(0)` is an error.
    pub(super) fn new(event: Event<G>, x0: &S) -> Result<Self> {
        if event.stop_after == Some(0) {
            return Err(Error::invalid(
                "stop_after",
                "Some(0): the count of crossings starts at 1",
            ));
        }
        Ok(EventWatch {
            g: event.g,
            direction: event.direction,
            stop_after: event.stop_after,
            g_prev: f64::NAN,
            hits: Vec::new(),
            buf: x0.zeros_like(),
        })
    }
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
