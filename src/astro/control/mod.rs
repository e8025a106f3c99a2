//! Maneuver plans in the space of modal constants c (B&S Sections III.B-C).
//!
//! With no perturbation the constants only move under control (B&S Eq. 31):
//! c' = B_c(t) u with B_c(t) = Psi(t)^-1 B_x and B_x = [0_3x3; I_3x3] (the control is an
//! acceleration, an impulse changes only the velocity). An impulse dv at t_j therefore moves c
//! by B_c(t_j) dv (Eq. 56). Everything here is written once against
//! [`FundamentalSolutions`], so Keplerian (LVLH, seconds) and CR3BP (rotating or LVLH, TU)
//! modes are served alike; dv is in the modes' frame and velocity unit.
//!
//! | module | what it holds |
//! |---|---|
//! | [`impulsive`] | the fuel-optimal impulsive plan: the SOCP of Eq. 57 with clarabel, its dual (Eq. 61) |
//! | [`two_burn`] | two burns at given times (the 6x6 solve), condition numbers, scans over pairs |
//! | [`lqr`] | LQR in c-space (Eq. 52-55): the backward Riccati equation, the closed loop |
//! | [`plan`] | [`plan::ManeuverPlan`]: burns, c(t), linear and nonlinear application, export |
//! | [`shooting`] | two-impulse single shooting in E&B geometric relative elements (Eq. 52-57) |

pub mod impulsive;
pub mod lqr;
pub mod plan;
pub mod shooting;
pub mod two_burn;

use crate::astro::modes::FundamentalSolutions;
use crate::astro::{Error, Result};
use nalgebra::SMatrix;

/// A 6x3 input matrix (B_c).
pub type Mat63 = SMatrix<f64, 6, 3>;

/// Condition number above which Psi(t) is treated as singular (as in [`crate::astro::modes::solve`]).
const PSI_SINGULAR: f64 = 1e14;

/// B&S Eq. 31/33: B_c(t) = Psi(t)^-1 [0; I], the change of c per unit impulse at t.
///
/// The singularity test must not depend on the units of c (a column scaling of Psi, e.g.
/// Eq. 26's normalisation) nor on km vs km/s rows, so Psi is equilibrated first
/// (E = R Psi C with unit column, then unit row norms) and the 1-norm condition number of E
/// decides. Errors with [`Error::Singular`] when it exceeds 1e14.
pub fn control_matrix<F: FundamentalSolutions + ?Sized>(modes: &F, t: f64) -> Result<Mat63> {
    let psi = modes.psi(t)?;
    let singular = |cond: f64| Error::Singular {
        what: "fundamental-solution matrix",
        reason: format!("Psi(t = {t}) has condition number {cond:.3e}; B_c(t) is undefined"),
    };
    let mut e = psi;
    let mut col = [1.0; 6];
    for (j, cj) in col.iter_mut().enumerate() {
        let n = e.column(j).norm();
        if !(n > 0.0 && n.is_finite()) {
            return Err(singular(f64::INFINITY));
        }
        *cj = 1.0 / n;
        e.column_mut(j).scale_mut(*cj);
    }
    let mut row = [1.0; 6];
    for (i, ri) in row.iter_mut().enumerate() {
        let n = e.row(i).norm();
        if !(n > 0.0 && n.is_finite()) {
            return Err(singular(f64::INFINITY));
        }
        *ri = 1.0 / n;
        e.row_mut(i).scale_mut(*ri);
    }
    let inv = e.lu().try_inverse().ok_or_else(|| singular(f64::INFINITY))?;
    let norm1 = |m: &crate::astro::Mat6| {
        (0..6).map(|j| m.column(j).iter().map(|x| x.abs()).sum::<f64>()).fold(0.0, f64::max)
    };
    let cond = norm1(&e) * norm1(&inv);
    if !cond.is_finite() || cond > PSI_SINGULAR {
        return Err(singular(cond));
    }
    // Psi^-1 = C E^-1 R, so B_c = C (E^-1 R)[:, 3..6].
    Ok(Mat63::from_fn(|i, k| col[i] * inv[(i, 3 + k)] * row[3 + k]))
}

/// Candidate burn times: `points` equally spaced times on [from, to] (both ends included).
pub fn grid(from: f64, to: f64, points: usize) -> Result<Vec<f64>> {
    if !(from.is_finite() && to.is_finite()) {
        return Err(Error::invalid("burn interval", format!("[{from}, {to}] is not finite")));
    }
    if to <= from {
        return Err(Error::invalid(
            "burn interval",
            format!("to = {to} must exceed from = {from}"),
        ));
    }
    if points < 2 {
        return Err(Error::invalid("points", format!("{points}: need at least 2 candidate times")));
    }
    let n = points - 1;
    Ok((0..points).map(|k| from + (to - from) * k as f64 / n as f64).collect())
}
