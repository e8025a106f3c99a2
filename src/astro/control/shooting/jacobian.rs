//! The Newton Jacobian DF of a shooting problem: from the STM of the nonlinear relative motion
//! (DF = G(w_f) K_f^-1 Phi(t_f, t0) K_0 (dw_0 / dp) S, see the parent module doc) or by finite
//! differences of the constraints.

use super::quantity::{wrap, Quantity};
use crate::astro::elements::geometric::Nonsingular;
use crate::astro::{Mat6, Result};
use nalgebra::DMatrix;

/// How the Newton Jacobian DF is computed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum JacobianMethod {
    /// First-order forward differences (E&B, after Eq. 54), one extra propagation per free
    /// variable. The step of variable j is `relative_step * max(|V_j|, scale_j)` with scale_j
    /// the rate that changes the position by the formation size over the time of flight
    /// (size / TOF for length rates, 1 / TOF for theta-dot).
    FiniteDifference {
        /// Relative step (default 1e-6).
        relative_step: f64,
    },
    /// The STM of the nonlinear relative EOM along the chaser (one 48-state propagation).
    Stm,
}

impl Default for JacobianMethod {
    fn default() -> Self {
        JacobianMethod::FiniteDifference { relative_step: 1e-6 }
    }
}

/// Finite-difference scale of each free variable (see [`JacobianMethod::FiniteDifference`]):
/// the rate that changes the position by the formation size over the time of flight.
pub(super) fn fd_scales(
    departure: &Nonsingular,
    free: &[Quantity],
    constraints: &[(Quantity, f64)],
    tof: f64,
) -> Vec<f64> {
    let mut size = departure.eps().max(departure.h.abs());
    for (q, v) in constraints {
        if matches!(q, Quantity::Eps | Quantity::Alpha | Quantity::Beta | Quantity::H) {
            size = size.max(v.abs());
        }
    }
    if size.is_nan() || size <= 0.0 {
        size = 1e-6;
    }
    free.iter().map(|q| if *q == Quantity::ThetaDot { 1.0 / tof } else { size / tof }).collect()
}

/// DF from the STM: the constraint gradients G(w_f) (one row per constraint) times
/// `kinv_phi` = K_f^-1 Phi(t_f, t0) times `dq0` = dq0 / dV.
pub(super) fn stm_jacobian(
    constraints: &[(Quantity, f64)],
    wf: &Nonsingular,
    kinv_phi: &Mat6,
    dq0: &DMatrix<f64>,
) -> Result<DMatrix<f64>> {
    let mut g = DMatrix::zeros(constraints.len(), 6);
    for (i, (q, _)) in constraints.iter().enumerate() {
        let row = q.gradient(wf)?.transpose() * kinv_phi;
        for c in 0..6 {
            g[(i, c)] = row[c];
        }
    }
    Ok(g * dq0)
}

/// DF by differences of `eval` (the constraints at V) about V = `v`: forward differences from
/// `f` = F(V) (`central: false`), or central differences; variable j steps by
/// `relative_step * max(|V_j|, scales_j)`, angle constraints wrapped.
pub(super) fn differences(
    v: &[f64],
    f: &[f64],
    constraints: &[(Quantity, f64)],
    scales: &[f64],
    relative_step: f64,
    central: bool,
    mut eval: impl FnMut(&[f64]) -> Result<Vec<f64>>,
) -> Result<DMatrix<f64>> {
    let n = v.len();
    let mut jac = DMatrix::zeros(constraints.len(), n);
    for j in 0..n {
        let step = relative_step * v[j].abs().max(scales[j]);
        let at = |sign: f64| {
            let mut vp = v.to_vec();
            vp[j] += sign * step;
            vp
        };
        let (plus, minus, width) = if central {
            (eval(&at(1.0))?, eval(&at(-1.0))?, 2.0 * step)
        } else {
            (eval(&at(1.0))?, f.to_vec(), step)
        };
        for (i, (q, _)) in constraints.iter().enumerate() {
            let d = plus[i] - minus[i];
            let d = if q.is_angle() { wrap(d) } else { d };
            jac[(i, j)] = d / width;
        }
    }
    Ok(jac)
}
