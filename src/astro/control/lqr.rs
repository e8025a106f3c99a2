//! LQR in c-space (B&S Section III.B, Eq. 52-55).
//!
//! Tracking a natural reference x_r(t) = Psi(t) c_r (u_r = 0) is a regulator problem in the
//! error dc = c - c_r, whose dynamics have no plant matrix (Eq. 52): dc' = B_c(t) u. With the
//! cost (Eq. 53) J = 1/2 dc(tf)^T S dc(tf) + 1/2 int (dc^T Q dc + u^T R u) dt the optimal
//! control is u = -R^-1 B_c^T K dc (Eq. 54) with the Riccati equation (Eq. 55)
//! K' = K B_c R^-1 B_c^T K - Q, K(tf) = S, integrated backward. Eq. 53-55 hold as printed
//! (the standard Riccati equation -K' = A^T K + K A - K B R^-1 B^T K + Q with A = 0).
//!
//! The optimal cost from (t0, dc0) is 1/2 dc0^T K(t0) dc0; the closed-loop simulation
//! accumulates the three cost terms separately, and their sum matches that prediction to the
//! integration tolerance (`tests/control.rs`).

use super::control_matrix;
use crate::astro::integrate::{solve, Options, Solution};
use crate::astro::modes::FundamentalSolutions;
use crate::astro::{Error, Mat3, Mat6, Result, Vec3, Vec6};
use nalgebra::SVector;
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
    /// int ||u|| dt: the velocity budget of the continuous control.
    pub delta_v: f64,
    riccati: Solution<Vec36>,
}

impl LqrSolution {
    /// Total simulated cost (Eq. 53).
    pub fn total_cost(&self) -> f64 {
        self.terminal_cost + self.state_cost + self.control_cost
    }

    /// K(t) of the backward Riccati solution (symmetrised).
    pub fn gain_at(&self, t: f64) -> Result<Mat6> {
        let k = Mat6::from_column_slice(self.riccati.state_at(t)?.as_slice());
        Ok((k + k.transpose()) * 0.5)
    }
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
/// sampled on `samples` equally spaced times (at least 2).
pub fn lqr<F: FundamentalSolutions + ?Sized>(
    modes: &F,
    c0: &Vec6,
    c_ref: &Vec6,
    t0: f64,
    tf: f64,
    weights: &LqrWeights,
    samples: usize,
) -> Result<LqrSolution> {
    if !(t0.is_finite() && tf.is_finite() && tf > t0) {
        return Err(Error::invalid("LQR interval", format!("need t0 < tf, got {t0}, {tf}")));
    }
    if samples < 2 {
        return Err(Error::invalid("samples", "need at least 2"));
    }
    let r_inv = check_weights(weights)?;
    let failure: RefCell<Option<Error>> = RefCell::new(None);
    let b_at = |t: f64| -> Option<super::Mat63> {
        match control_matrix(modes, t) {
            Ok(b) => Some(b),
            Err(e) => {
                failure.borrow_mut().get_or_insert(e);
                None
            }
        }
    };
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
        match riccati.state_at(t) {
            Ok(k) => {
                let k = Mat6::from_column_slice(k.as_slice());
                Some((k + k.transpose()) * 0.5)
            }
            Err(e) => {
                failure.borrow_mut().get_or_insert(e);
                None
            }
        }
    };
    let dc0 = c0 - c_ref;
    let control = |t: f64, dc: &Vec6| -> Option<(super::Mat63, Vec3)> {
        let (b, k) = (b_at(t)?, k_at(t)?);
        Some((b, -(r_inv * b.transpose() * k * dc)))
    };
    let mut y0 = Vec9::zeros();
    y0.fixed_rows_mut::<6>(0).copy_from(&dc0);
    let scale = dc0.norm().max(1e-300);
    let closed = solve(
        |t, y: &Vec9, dy: &mut Vec9| {
            let dc: Vec6 = y.fixed_rows::<6>(0).into_owned();
            match control(t, &dc) {
                Some((b, u)) => {
                    dy.fixed_rows_mut::<6>(0).copy_from(&(b * u));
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
        let y = closed.state_at(t)?;
        let dc: Vec6 = y.fixed_rows::<6>(0).into_owned();
        let u = control(t, &dc).map(|(_, u)| u);
        if let Some(e) = failure.borrow_mut().take() {
            return Err(e);
        }
        dcs.push(dc);
        us.push(u.unwrap_or_else(Vec3::zeros));
    }
    let yf = closed.final_state();
    let dcf: Vec6 = yf.fixed_rows::<6>(0).into_owned();
    let k0 = Mat6::from_column_slice(riccati.final_state().as_slice());
    let k0 = (k0 + k0.transpose()) * 0.5;
    Ok(LqrSolution {
        times,
        dc: dcs,
        u: us,
        k0,
        terminal_cost: 0.5 * dcf.dot(&(weights.s * dcf)),
        state_cost: yf[6],
        control_cost: yf[7],
        predicted_cost: 0.5 * dc0.dot(&(k0 * dc0)),
        delta_v: yf[8],
        riccati,
    })
}
