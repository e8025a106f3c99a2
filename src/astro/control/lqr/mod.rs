//! LQR in c-space (B&S Section III.B, Eq. 52-55).
//!
//! Tracking a natural reference x_r(t) = Psi(t) c_r (u_r = 0) is a regulator problem in the
//! error dc = c - c_r, whose dynamics have no plant matrix (Eq. 52): dc' = B_c(t) u. With the
//! cost (Eq. 53) J = 1/2 dc(tf)^T S dc(tf) + 1/2 int (dc^T Q dc + u^T R u) dt the optimal
//! control is u = -R^-1 B_c^T K dc (Eq. 54) with the Riccati equation (Eq. 55)
//! K' = K B_c R^-1 B_c^T K - Q, K(tf) = S, integrated backward. Eq. 53-55 hold as printed
//! (the standard Riccati equation -K' = A^T K + K A - K B R^-1 B^T K + Q with A = 0).
//!
//! # Units and scaling
//! J is a number: with dc in km (normalised constants) and u in km/s^2, S is in 1/km^2, Q in
//! 1/(km^2 s) and R in s^3/km^2 (LU and TU in the CR3BP). Only the ratios of the weights matter
//! (scaling all three scales J, not the control); the inverse sweep below divides the cost
//! by |R| so its integration tolerances see O(1) numbers.
//!
//! # The sweep
//! With M = B_c R^-1 B_c^T, the Riccati equation is stiff near tf when |M| |S| (tf - t0) is
//! large (K falls from S to ~(M (tf - t))^-1 on the time scale 1 / (|M| |S|), which a large
//! terminal weight or a cheap control makes smaller than the round-off of t: "step size
//! underflow"). Then, for a positive definite S, the inverse P = K^-1 is integrated instead:
//! P' = -M + P Q P, P(tf) = S^-1 (no transient), and the closed loop in the costate
//! w = K dc = P^-1 dc: w' = -Q P w, dc = P w, u = -R^-1 B_c^T w (the sweep method; no gain
//! K appears, so the closed loop is not stiff either). The choice is [`INVERSE_SWEEP_STIFFNESS`].
//!
//! The optimal cost from (t0, dc0) is 1/2 dc0^T K(t0) dc0; the closed-loop simulation
//! accumulates the three cost terms separately, and their sum matches that prediction to the
//! integration tolerance (`tests/control.rs`).
//!
//! # Fast closed loops: the sampled-data LQR
//! A large Q with a cheap control stays stiff in both forms: the closed-loop rate of the
//! directions B_c moves directly, sqrt(lambda_max(M Q)), times tf - t0 above [`STIFF_RATE`]
//! (with u in km/s^2, q = r = 1 is ~1.5e9 for the Table 1 chief over two orbits). Those
//! weights, an explicit `hold`, and any weights whose continuous sweeps fail are solved as the
//! sampled-data LQR of [`sampled`]: exact for controls held over intervals of h (default ~1000
//! per orbit), costing at least the continuous optimum and tending to it as h -> 0. The
//! solution says so ([`LqrSolution::hold`], `note`, which names the Riccati solve, the
//! weights and the rate).

mod sampled;

pub use sampled::{default_holds, MAX_ASKED_HOLDS, MAX_HOLDS};

use super::control_matrix;
use crate::astro::integrate::{solve, Options, Solution};
use crate::astro::modes::FundamentalSolutions;
use crate::astro::{Error, Mat3, Mat6, Result, Vec3, Vec6};
use nalgebra::SVector;
use sampled::lqr_sampled;
use std::cell::RefCell;

/// Riccati state: K column-major.
type Vec36 = SVector<f64, 36>;
/// Closed-loop state: dc, then the accumulated 1/2 dc'Qdc, 1/2 u'Ru and |u|.
type Vec9 = SVector<f64, 9>;

/// Weights of Eq. 53.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LqrWeights {
    /// State weight Q (6x6, symmetric positive semi-definite).
    pub q: Mat6,
    /// Control weight R (3x3, symmetric positive definite).
    pub r: Mat3,
    /// Terminal weight S (6x6, symmetric positive semi-definite).
    pub s: Mat6,
}

/// The closed loop of an LQR in c-space.
#[derive(Debug, Clone)]
pub struct LqrSolution {
    /// Sample times.
    pub times: Vec<f64>,
    /// dc(t) = c(t) - c_r on the samples.
    pub dc: Vec<Vec6>,
    /// u(t) on the samples (acceleration, modes' frame).
    pub u: Vec<Vec3>,
    /// K(t0).
    pub k0: Mat6,
    /// 1/2 dc(tf)^T S dc(tf).
    pub terminal_cost: f64,
    /// 1/2 int dc^T Q dc dt.
    pub state_cost: f64,
    /// 1/2 int u^T R u dt.
    pub control_cost: f64,
    /// 1/2 dc0^T K(t0) dc0: the optimal cost predicted by the Riccati solution.
    pub predicted_cost: f64,
    /// int ||u|| dt: the velocity budget of the control.
    pub delta_v: f64,
    /// The hold interval of a sampled-data solution (module doc); None for the continuous LQR.
    pub hold: Option<f64>,
    /// Why the sampled-data LQR was solved when no hold was asked for.
    pub note: Option<String>,
    riccati: Riccati,
    /// The factor K of the unit-scaled weights is multiplied by (|R|).
    gain_scale: f64,
    /// The final time tf.
    tf: f64,
}

/// The backward Riccati solution: K itself, or its inverse P (module doc).
#[derive(Debug, Clone)]
enum Riccati {
    Gain(Solution<Vec36>),
    Inverse(Solution<Vec36>),
    /// The cost-to-go P_k on the hold boundaries t0 + k h (sampled-data LQR).
    Sampled {
        t0: f64,
        h: f64,
        cost_to_go: Vec<Mat6>,
    },
}

impl LqrSolution {
    /// Total simulated cost (Eq. 53).
    pub fn total_cost(&self) -> f64 {
        self.terminal_cost + self.state_cost + self.control_cost
    }

    /// K(t) of the backward Riccati solution (symmetrised), for the caller's weights; for a
    /// sampled-data solution the cost-to-go P_k of the hold interval that contains t.
    pub fn gain_at(&self, t: f64) -> Result<Mat6> {
        let k = match &self.riccati {
            Riccati::Sampled { t0, h, cost_to_go } => {
                if !(t.is_finite() && t >= *t0 && t <= self.tf) {
                    return Err(Error::invalid(
                        "t",
                        format!("{t} is outside the LQR interval [{t0}, {}]", self.tf),
                    ));
                }
                let k = (((t - t0) / h).floor() as usize).min(cost_to_go.len() - 1);
                cost_to_go[k]
            }
            Riccati::Gain(s) => Mat6::from_column_slice(s.state_at(t)?.as_slice()),
            Riccati::Inverse(s) => crate::astro::linalg::inverse(
                &Mat6::from_column_slice(s.state_at(self.tf - t)?.as_slice()),
                "inverse Riccati solution P(t)",
            )?,
        };
        Ok((k + k.transpose()) * (0.5 * self.gain_scale))
    }
}

/// |M| |S| (tf - t0) above which (for a positive definite S) the inverse Riccati equation is
/// integrated (module doc); below it the gain sweep runs, and the inverse sweep is tried when
/// that fails. B&S's tracking example (`lqr_tracking.rhai`) has ~4e6; the gain sweep fails
/// from ~1e11 (the issue's `r: 1, s: 1e-3` and up).
pub const INVERSE_SWEEP_STIFFNESS: f64 = 1e8;

/// Closed-loop rate sqrt(lambda_max(M Q)) times tf - t0 above which the sampled-data LQR is
/// solved instead of the continuous one (module doc): the explicit sweeps would take more
/// than ~3e4 steps of the closed loop's time scale (B&S's tracking example has ~3).
pub const STIFF_RATE: f64 = 1e5;

/// The weights as a short text for error messages.
fn describe(w: &LqrWeights) -> String {
    let range = |m: &[f64]| {
        let (lo, hi) = m
            .iter()
            .fold((f64::INFINITY, 0.0f64), |(lo, hi), x| (lo.min(x.abs()), hi.max(x.abs())));
        format!("{lo:.3e}..{hi:.3e}")
    };
    let diag6 = |m: &Mat6| (0..6).map(|i| m[(i, i)]).collect::<Vec<_>>();
    let diag3 = |m: &Mat3| (0..3).map(|i| m[(i, i)]).collect::<Vec<_>>();
    format!(
        "diagonals q {}, r {}, s {}",
        range(&diag6(&w.q)),
        range(&diag3(&w.r)),
        range(&diag6(&w.s))
    )
}

fn check_weights(w: &LqrWeights) -> Result<Mat3> {
    let sym = |m: &Mat6, name: &'static str| -> Result<()> {
        let asym = (m - m.transpose()).norm();
        if m.iter().any(|x| !x.is_finite()) || asym > 1e-12 * m.norm().max(1e-300) {
            return Err(Error::invalid(name, "must be finite and symmetric"));
        }
        let lmin = m.symmetric_eigen().eigenvalues.min();
        if lmin < -1e-12 * m.norm() {
            return Err(Error::invalid(
                name,
                format!("must be positive semi-definite (eigenvalue {lmin:e})"),
            ));
        }
        Ok(())
    };
    sym(&w.q, "LQR weight Q")?;
    sym(&w.s, "LQR weight S")?;
    let r = (w.r + w.r.transpose()) * 0.5;
    r.cholesky()
        .map(|c| c.inverse())
        .ok_or_else(|| Error::invalid("LQR weight R", "must be symmetric positive definite"))
}

/// B&S Eq. 52-55: the LQR from c0 to the natural reference c_ref over [t0, tf], the closed loop
/// sampled on `samples` equally spaced times (at least 2). Weights: units and scaling in the
/// module doc; a failed solve names the Riccati equation and the weights.
///
/// `hold` (seconds / TU) asks for the sampled-data LQR with that hold (rounded down to a whole
/// number of holds per sample interval); without it the continuous LQR is solved where its
/// sweeps can, the sampled-data one otherwise (module doc).
#[allow(clippy::too_many_arguments)]
pub fn lqr<F: FundamentalSolutions + ?Sized>(
    modes: &F,
    c0: &Vec6,
    c_ref: &Vec6,
    t0: f64,
    tf: f64,
    weights: &LqrWeights,
    samples: usize,
    hold: Option<f64>,
) -> Result<LqrSolution> {
    if !(t0.is_finite() && tf.is_finite() && tf > t0) {
        return Err(Error::invalid("LQR interval", format!("need t0 < tf, got {t0}, {tf}")));
    }
    if samples < 2 {
        return Err(Error::invalid("samples", "need at least 2"));
    }
    // |M| |S| (tf - t0) and the closed loop's rate, with M sampled at a few times. The rate of
    // the directions B_c controls directly is sqrt(lambda_max(M Q)) (the scalar sqrt(m q));
    // M Q has the nonzero eigenvalues of the symmetric L^T B_c^T Q B_c L, R^-1 = L L^T.
    let r_inv = check_weights(weights)?;
    let l_inv = r_inv.cholesky().map(|c| c.l()).unwrap_or_else(|| r_inv.map(f64::sqrt));
    let (mut m_norm, mut rate2): (f64, f64) = (0.0, 0.0);
    for k in 0..=8 {
        let b = control_matrix(modes, t0 + (tf - t0) * k as f64 / 8.0)?;
        m_norm = m_norm.max((b * r_inv * b.transpose()).norm());
        let bl = b * l_inv;
        rate2 = rate2.max((bl.transpose() * weights.q * bl).symmetric_eigenvalues().max());
    }
    let span = tf - t0;
    let rate = rate2.max(0.0).sqrt();
    let sampled = |holds: usize, note: Option<String>| {
        lqr_sampled(modes, c0, c_ref, t0, tf, weights, samples, holds)
            .map(|sol| LqrSolution { note, ..sol })
            .map_err(|e| {
                e.context(format!(
                    "the sampled-data Riccati recursion failed for the weights {}",
                    describe(weights)
                ))
            })
    };
    let default_holds = || default_holds(span, modes.period(), samples);
    if let Some(hold) = hold {
        if !(hold.is_finite() && hold > 0.0) {
            return Err(Error::invalid("hold", format!("must be a positive time, got {hold}")));
        }
        let per = samples - 1;
        let wanted = (span / hold).ceil();
        if wanted > sampled::MAX_ASKED_HOLDS as f64 {
            return Err(Error::invalid(
                "hold",
                format!(
                    "{hold:e} gives {wanted:.1e} intervals over {span:e} (at most {})",
                    sampled::MAX_ASKED_HOLDS
                ),
            ));
        }
        let holds = (wanted as usize).max(1).div_ceil(per) * per;
        return sampled(holds, None);
    }
    if rate * span > STIFF_RATE {
        let holds = default_holds();
        return sampled(
            holds,
            Some(format!(
                "for the weights {} the continuous closed loop is too fast for a Riccati sweep \
                 (B&S Eq. 55; rate sqrt(lambda_max(M Q)) = {rate:.2e} /time unit over {span:.3e}: \
                 {:.1e} > {STIFF_RATE:.0e}); solved as the sampled-data LQR with a hold of \
                 {:.4e} (rate x hold = {:.1e}), whose cost is at least the continuous optimum; \
                 give `hold` to choose it",
                describe(weights),
                rate * span,
                span / holds as f64,
                rate * span / holds as f64
            )),
        );
    }
    let s_eig = weights.s.symmetric_eigen().eigenvalues;
    let s_definite = s_eig.min() > 1e-12 * s_eig.max();
    let stiffness = m_norm * weights.s.norm() * (tf - t0);
    let inverse = s_definite && stiffness > INVERSE_SWEEP_STIFFNESS;
    // Only the weights' ratios matter: J / |R| has the same optimal control. The inverse
    // sweep runs on the weights scaled so (O(1) numbers for its tolerances); the gain sweep
    // on the weights as given (its tolerances scale with them already).
    let inverse_sweep = || {
        let scale = weights.r.norm();
        let scaled =
            LqrWeights { q: weights.q / scale, r: weights.r / scale, s: weights.s / scale };
        lqr_inverse(modes, c0, c_ref, t0, tf, &scaled, samples).map(|s| (s, scale))
    };
    let run = if inverse {
        inverse_sweep()
    } else {
        match lqr_gain(modes, c0, c_ref, t0, tf, weights, samples) {
            Ok(sol) => Ok((sol, 1.0)),
            Err(_) if s_definite => inverse_sweep(),
            Err(e) => Err(e),
        }
    };
    let (mut sol, scale) = match run {
        Ok(ok) => ok,
        Err(e @ Error::Stopped(_)) => return Err(e),
        Err(e) => {
            let holds = default_holds();
            return sampled(
                holds,
                Some(format!(
                    "the Riccati solve (B&S Eq. 55) failed for the weights {} (|M| |S| (tf - t0) \
                     = {stiffness:.1e}; closed-loop rate sqrt(lambda_max(M Q)) = {rate:.1e} \
                     /time unit over tf - t0 = {span:.3e}: {e}); solved as the sampled-data \
                     LQR with a hold of {:.4e}, whose cost is at least the continuous optimum",
                    describe(weights),
                    span / holds as f64
                )),
            );
        }
    };
    // Back to the caller's weights: every cost scales with them.
    sol.k0 *= scale;
    sol.terminal_cost *= scale;
    sol.state_cost *= scale;
    sol.control_cost *= scale;
    sol.predicted_cost *= scale;
    sol.gain_scale = scale;
    Ok(sol)
}

/// `r`'s value, or None with its error kept in `failure` (the first one): a right-hand side
/// cannot return an error, so the sweep reports it after the integrator returns.
fn kept<T>(failure: &RefCell<Option<Error>>, r: Result<T>) -> Option<T> {
    r.map_err(|e| {
        failure.borrow_mut().get_or_insert(e);
    })
    .ok()
}

/// A continuous closed loop, sampled, with its accumulated cost terms.
struct ClosedLoop {
    times: Vec<f64>,
    dc: Vec<Vec6>,
    u: Vec<Vec3>,
    /// The loop state at tf (dc, or the inverse sweep's costate w).
    z_final: Vec6,
    state_cost: f64,
    control_cost: f64,
    delta_v: f64,
}

/// Integrate a sweep's closed loop from the loop state z0 (dc itself, or the inverse sweep's
/// costate w) with `law(t, z) = (z', dc, u)`, accumulating 1/2 dc'Qdc, 1/2 u'Ru and |u|, and
/// sample it on `samples` times. `failure` holds an error met inside `law`.
fn simulate_closed_loop(
    z0: &Vec6,
    t0: f64,
    tf: f64,
    samples: usize,
    weights: &LqrWeights,
    failure: &RefCell<Option<Error>>,
    law: impl Fn(f64, &Vec6) -> Option<(Vec6, Vec6, Vec3)>,
) -> Result<ClosedLoop> {
    let mut y0 = Vec9::zeros();
    y0.fixed_rows_mut::<6>(0).copy_from(z0);
    let scale = z0.norm().max(1e-300);
    let closed = solve(
        |t, y: &Vec9, dy: &mut Vec9| {
            let z: Vec6 = y.fixed_rows::<6>(0).into_owned();
            match law(t, &z) {
                Some((rate, dc, u)) => {
                    dy.fixed_rows_mut::<6>(0).copy_from(&rate);
                    dy[6] = 0.5 * dc.dot(&(weights.q * dc));
                    dy[7] = 0.5 * u.dot(&(weights.r * u));
                    dy[8] = u.norm();
                }
                None => dy.fill(f64::NAN),
            }
        },
        t0,
        y0,
        tf,
        &Options::with_tol(1e-11, 1e-13 * scale),
    );
    if let Some(e) = failure.borrow_mut().take() {
        return Err(e);
    }
    let closed = closed?;
    let times = super::grid(t0, tf, samples)?;
    let mut dcs = Vec::with_capacity(samples);
    let mut us = Vec::with_capacity(samples);
    for &t in &times {
        let z: Vec6 = closed.state_at(t)?.fixed_rows::<6>(0).into_owned();
        let (_, dc, u) = law(t, &z).ok_or_else(|| {
            failure.borrow_mut().take().unwrap_or_else(|| Error::invalid("LQR", "no control"))
        })?;
        dcs.push(dc);
        us.push(u);
    }
    let yf = closed.final_state();
    Ok(ClosedLoop {
        times,
        dc: dcs,
        u: us,
        z_final: yf.fixed_rows::<6>(0).into_owned(),
        state_cost: yf[6],
        control_cost: yf[7],
        delta_v: yf[8],
    })
}

/// The Riccati equation for K (module doc), with unit-scaled weights.
fn lqr_gain<F: FundamentalSolutions + ?Sized>(
    modes: &F,
    c0: &Vec6,
    c_ref: &Vec6,
    t0: f64,
    tf: f64,
    weights: &LqrWeights,
    samples: usize,
) -> Result<LqrSolution> {
    let r_inv = check_weights(weights)?;
    let failure: RefCell<Option<Error>> = RefCell::new(None);
    let b_at = |t: f64| kept(&failure, control_matrix(modes, t));
    let ks = weights.s.norm().max(weights.q.norm() * (tf - t0)).max(1e-300);
    let opts = Options::with_tol(1e-11, 1e-13 * ks);
    let riccati = solve(
        |t, k: &Vec36, dk: &mut Vec36| {
            let kk = Mat6::from_column_slice(k.as_slice());
            let kd = match b_at(t) {
                Some(b) => kk * b * r_inv * b.transpose() * kk - weights.q,
                None => Mat6::from_element(f64::NAN),
            };
            dk.copy_from_slice(kd.as_slice());
        },
        tf,
        Vec36::from_column_slice(weights.s.as_slice()),
        t0,
        &opts,
    );
    if let Some(e) = failure.borrow_mut().take() {
        return Err(e);
    }
    let riccati = riccati?;
    let k_at = |t: f64| -> Option<Mat6> {
        let k = Mat6::from_column_slice(kept(&failure, riccati.state_at(t))?.as_slice());
        Some((k + k.transpose()) * 0.5)
    };
    let dc0 = c0 - c_ref;
    let control = |t: f64, dc: &Vec6| -> Option<(super::Mat63, Vec3)> {
        let (b, k) = (b_at(t)?, k_at(t)?);
        Some((b, -(r_inv * b.transpose() * k * dc)))
    };
    let closed = simulate_closed_loop(&dc0, t0, tf, samples, weights, &failure, |t, dc| {
        control(t, dc).map(|(b, u)| (b * u, *dc, u))
    })?;
    let dcf = closed.z_final;
    let k0 = Mat6::from_column_slice(riccati.final_state().as_slice());
    let k0 = (k0 + k0.transpose()) * 0.5;
    Ok(LqrSolution {
        times: closed.times,
        dc: closed.dc,
        u: closed.u,
        k0,
        terminal_cost: 0.5 * dcf.dot(&(weights.s * dcf)),
        state_cost: closed.state_cost,
        control_cost: closed.control_cost,
        predicted_cost: 0.5 * dc0.dot(&(k0 * dc0)),
        delta_v: closed.delta_v,
        hold: None,
        note: None,
        riccati: Riccati::Gain(riccati),
        gain_scale: 1.0,
        tf,
    })
}

/// The inverse sweep (module doc): P = K^-1 backward, the costate w = K dc forward.
fn lqr_inverse<F: FundamentalSolutions + ?Sized>(
    modes: &F,
    c0: &Vec6,
    c_ref: &Vec6,
    t0: f64,
    tf: f64,
    weights: &LqrWeights,
    samples: usize,
) -> Result<LqrSolution> {
    let r_inv = check_weights(weights)?;
    let failure: RefCell<Option<Error>> = RefCell::new(None);
    let b_at = |t: f64| kept(&failure, control_matrix(modes, t));
    let p_tf = crate::astro::linalg::inverse(&weights.s, "LQR terminal weight S")?;
    let mut m_norm: f64 = 0.0;
    for k in 0..=8 {
        if let Some(b) = b_at(t0 + (tf - t0) * k as f64 / 8.0) {
            m_norm = m_norm.max((b * r_inv * b.transpose()).norm());
        }
    }
    let ps = p_tf.norm().max(m_norm * (tf - t0)).max(1e-300);
    // In the time to go sigma = tf - t (dP/dsigma = M - P Q P from sigma = 0): P doubles
    // within ~1 / (|M| |S|) of tf, a step far below the round-off of tf itself, while sigma
    // starts at 0 where such steps are representable (P is then nearly linear in sigma and
    // the steps grow geometrically).
    let riccati = solve(
        |sigma, p: &Vec36, dp: &mut Vec36| {
            let pp = Mat6::from_column_slice(p.as_slice());
            let d = match b_at(tf - sigma) {
                Some(b) => b * r_inv * b.transpose() - pp * weights.q * pp,
                None => Mat6::from_element(f64::NAN),
            };
            dp.copy_from_slice(d.as_slice());
        },
        0.0,
        Vec36::from_column_slice(p_tf.as_slice()),
        tf - t0,
        // The default first-step heuristic takes |P| / |P'| ~ 1 / (|M| |S|): too small to be
        // representable; P is smooth (nearly linear) there, so start at 1e-6 of the span.
        &Options { h_initial: Some(1e-6 * (tf - t0)), ..Options::with_tol(1e-11, 1e-13 * ps) },
    );
    if let Some(e) = failure.borrow_mut().take() {
        return Err(e);
    }
    let riccati = riccati?;
    let p_at = |t: f64| -> Result<Mat6> {
        let p = Mat6::from_column_slice(riccati.state_at((tf - t).max(0.0))?.as_slice());
        Ok((p + p.transpose()) * 0.5)
    };
    let p0 = p_at(t0)?;
    let dc0 = c0 - c_ref;
    let w0 = crate::astro::linalg::solve(&p0, &dc0, "inverse Riccati solution P(t0)")?;
    let loop_at = |t: f64, w: &Vec6| -> Option<(Vec6, Vec3)> {
        let b = b_at(t)?;
        let p = kept(&failure, p_at(t))?;
        Some((p * w, -(r_inv * b.transpose() * w)))
    };
    let closed = simulate_closed_loop(&w0, t0, tf, samples, weights, &failure, |t, w| {
        loop_at(t, w).map(|(dc, u)| (-(weights.q * dc), dc, u))
    })?;
    let dcf = p_at(tf)? * closed.z_final;
    let k0 = crate::astro::linalg::inverse(&p0, "inverse Riccati solution P(t0)")?;
    let k0 = (k0 + k0.transpose()) * 0.5;
    Ok(LqrSolution {
        times: closed.times,
        dc: closed.dc,
        u: closed.u,
        k0,
        terminal_cost: 0.5 * dcf.dot(&(weights.s * dcf)),
        state_cost: closed.state_cost,
        control_cost: closed.control_cost,
        predicted_cost: 0.5 * dc0.dot(&w0),
        delta_v: closed.delta_v,
        hold: None,
        note: None,
        riccati: Riccati::Inverse(riccati),
        gain_scale: 1.0,
        tf,
    })
}
