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

use crate::astro::linalg::{self, Mat63};
use crate::astro::modes::FundamentalSolutions;
use crate::astro::{Error, Result, Vec6};

/// The largest |component| of modal constants a plan accepts (length units: km, or LU). Past
/// it the burns are absurd (1e12 km is 7000 au) and their products overflow.
pub const MAX_CONSTANT: f64 = 1e12;

/// c0 and c_target finite and within [`MAX_CONSTANT`].
pub fn check_constants(c0: &Vec6, c_target: &Vec6) -> Result<()> {
    for (what, c) in [("c0", c0), ("c_target", c_target)] {
        if let Some((i, x)) = c.iter().enumerate().find(|(_, x)| !x.is_finite()) {
            return Err(Error::invalid("constants", format!("{what}[{i}] = {x} is not finite")));
        }
        if let Some((i, x)) = c.iter().enumerate().find(|(_, x)| x.abs() > MAX_CONSTANT) {
            return Err(Error::invalid(
                "constants",
                format!(
                    "{what}[{i}] = {x:e} is beyond +-{MAX_CONSTANT:e} length units: no plan \
                     is meaningful there"
                ),
            ));
        }
    }
    Ok(())
}

/// B&S Eq. 31/33: B_c(t) = Psi(t)^-1 [0; I], the change of c per unit impulse at t.
/// [`Error::Singular`] (with the condition number) when Psi(t) fails the core's conditioning
/// rule ([`crate::astro::linalg`], independent of the units of c and of the rows).
pub fn control_matrix<F: FundamentalSolutions + ?Sized>(modes: &F, t: f64) -> Result<Mat63> {
    let inv = linalg::equilibrated_inverse(&modes.psi(t)?, "fundamental-solution matrix")
        .map_err(|e| e.context(format!("Psi(t = {t}), so B_c(t) is undefined")))?;
    Ok(inv.fixed_view::<6, 3>(0, 3).into_owned())
}

/// B_c(t) at each of `times`, in order, on all cores (each as [`control_matrix`] alone, so
/// the serial bits); an error is the one of the earliest failing time.
pub fn control_matrices<F: FundamentalSolutions + ?Sized>(
    modes: &F,
    times: &[f64],
) -> Result<Vec<Mat63>> {
    crate::astro::interrupt::par_map(times, |&t| control_matrix(modes, t))?.into_iter().collect()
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
