//! A solved trajectory with Hairer's 7th-order dense output, and the counters of a solve.

use super::state::OdeState;
use crate::astro::{Error, Result};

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
    pub(super) x0: S,
    pub(super) final_state: S,
    pub(super) t0: f64,
    pub(super) t1: f64,
    /// Step boundaries t0 = times[0], ..., times[n] = t1 for n accepted steps. After an event
    /// stop the last boundary is the event time, inside the last step's original span.
    pub(super) times: Vec<f64>,
    /// Step size of each accepted step, the scale of the interpolation variable s.
    pub(super) h: Vec<f64>,
    /// Dense-output coefficients, 8 * dim per step, coefficient-major within a step.
    pub(super) cont: Vec<f64>,
    pub(super) stats: Stats,
    /// Whether `cont` holds the dense output (else only the end states are known).
    pub(super) dense: bool,
}

impl<S: OdeState> Solution<S> {
    /// The solution of an empty span: x(t0) = x0 and nothing else.
    pub(super) fn trivial(t0: f64, x0: S) -> Self {
        Solution {
            final_state: x0.clone(),
            x0,
            t0,
            t1: t0,
            times: vec![t0],
            h: Vec::new(),
            cont: Vec::new(),
            stats: Stats::default(),
            dense: true,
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
        if !self.dense {
            return Err(Error::invalid(
                "trajectory",
                format!("t = {t}: this solve kept only its end states ({t0} and {t1})"),
            ));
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
    pub(super) fn eval_step(&self, i: usize, t: f64, out: &mut [f64]) {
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
