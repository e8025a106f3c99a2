//! The sampled-data LQR: the cost of Eq. 53 minimised over controls held constant on each of
//! N equal intervals (a zero-order hold of h = (tf - t0) / N), solved exactly.
//!
//! When the continuous closed loop is fast next to the horizon (a cheap control or a heavy
//! state weight: rate sqrt(lambda_max(M Q)) times tf - t0 in the 1e5 and up), the Riccati
//! equation of Eq. 55 is stiff in both of its forms and no explicit sweep reaches t0 in a
//! useful number of steps; an implicit one (Radau IIA, tried) was not reliable beyond 1e-5
//! there.
//! The held problem has no such limit. On an interval, with u constant and no plant matrix
//! (Eq. 52), dc(t) = dc_k + G(t) u, G(t) = int_tk^t B_c, so the interval's cost is an exact
//! quadratic form in (dc_k, u) with
//!
//! ```text
//! Gamma = G(t_k+1),  W = [ h Q      Q IG           ]   IG   = int G dt
//!                        [ IG^T Q   IGQG + h R     ],  IGQG = int G^T Q G dt
//! ```
//!
//! and the discrete Riccati recursion (A = I) gives the optimal held control
//! u_k = -K_k dc_k with P_N = S,
//!
//! ```text
//! K_k = (R_k + Gamma^T P Gamma)^-1 (N_k^T + Gamma^T P),
//! P_k = (I - Gamma K)^T P (I - Gamma K) + [I; -K]^T W [I; -K]      (P = P_k+1)
//! ```
//!
//! written as the cost of the policy (a sum of positive semi-definite terms, so P stays one for
//! any weights, unlike the subtractive form). B_c is taken on 4 Gauss-Legendre points per
//! interval and the integrals are those of its interpolating cubic: exact to O(h^4) relative.
//! The optimum over held controls costs at least the continuous optimum (fewer controls) and
//! tends to it as h -> 0 (`tests/control.rs`).

use super::{LqrSolution, LqrWeights, Riccati};
use crate::astro::control::control_matrices;
use crate::astro::linalg::Mat63;
use crate::astro::modes::FundamentalSolutions;
use crate::astro::{interrupt, Error, Mat3, Mat6, Result, Vec3, Vec6};
use nalgebra::{Matrix3x6, SMatrix};

/// Gauss-Legendre nodes and weights on [0, 1] (4 points).
fn gauss4() -> ([f64; 4], [f64; 4]) {
    let a = (3.0 / 7.0 - 2.0 / 7.0 * (6.0f64 / 5.0).sqrt()).sqrt();
    let b = (3.0 / 7.0 + 2.0 / 7.0 * (6.0f64 / 5.0).sqrt()).sqrt();
    let wa = (18.0 + 30f64.sqrt()) / 36.0;
    let wb = (18.0 - 30f64.sqrt()) / 36.0;
    let c = [(1.0 - b) / 2.0, (1.0 - a) / 2.0, (1.0 + a) / 2.0, (1.0 + b) / 2.0];
    (c, [wb / 2.0, wa / 2.0, wa / 2.0, wb / 2.0])
}

/// Gauss-Legendre nodes and weights on [0, 1] (5 points: exact to degree 9, so for the
/// degree-8 integrand [I, G]^T Q [I, G] of an interval).
fn gauss5() -> ([f64; 5], [f64; 5]) {
    let r = 2.0 * (10.0f64 / 7.0).sqrt();
    let (a, b) = ((5.0 - r).sqrt() / 3.0, (5.0 + r).sqrt() / 3.0);
    let wa = (322.0 + 13.0 * 70f64.sqrt()) / 900.0;
    let wb = (322.0 - 13.0 * 70f64.sqrt()) / 900.0;
    let x = [-b, -a, 0.0, a, b];
    let w = [wb, wa, 128.0 / 225.0, wa, wb];
    (x.map(|x| (1.0 + x) / 2.0), w.map(|w| w / 2.0))
}

/// L_j(s) = int_0^s l_j of the Lagrange basis through `c` (module doc), at s.
fn lagrange_integral(c: &[f64; 4], j: usize, s: f64) -> f64 {
    // l_j is a cubic: Gauss-Legendre with 4 points on [0, s] integrates it exactly.
    let (g, w) = gauss4();
    (0..4)
        .map(|i| {
            let x = s * g[i];
            let mut l = 1.0;
            for (m, &cm) in c.iter().enumerate() {
                if m != j {
                    l *= (x - cm) / (c[j] - cm);
                }
            }
            s * w[i] * l
        })
        .sum()
}

/// The interval integrals of the cubic through the Gauss nodes, per unit step: for the
/// Lagrange basis l_j and L_j(s) = int_0^s l_j, returns (L_j(1), int_0^1 L_j, int_0^1 L_j L_l).
fn interval_weights(c: &[f64; 4]) -> ([f64; 4], [f64; 4], [[f64; 4]; 4]) {
    // Monomial coefficients of L_j (degree 4, no constant term).
    let mut big_l = [[0.0; 5]; 4];
    for j in 0..4 {
        let mut p = vec![1.0];
        let mut denom = 1.0;
        for (i, &ci) in c.iter().enumerate() {
            if i != j {
                // p *= (s - ci)
                let mut q = vec![0.0; p.len() + 1];
                for (k, &pk) in p.iter().enumerate() {
                    q[k + 1] += pk;
                    q[k] -= ci * pk;
                }
                p = q;
                denom *= c[j] - ci;
            }
        }
        for (k, &pk) in p.iter().enumerate() {
            big_l[j][k + 1] = pk / denom / (k + 1) as f64;
        }
    }
    let at_one = big_l.map(|l| l.iter().sum::<f64>());
    let mean = big_l.map(|l| l.iter().enumerate().map(|(k, x)| x / (k + 1) as f64).sum());
    let mut cross = [[0.0; 4]; 4];
    for j in 0..4 {
        for l in 0..4 {
            for (a, x) in big_l[j].iter().enumerate() {
                for (b, y) in big_l[l].iter().enumerate() {
                    cross[j][l] += x * y / (a + b + 1) as f64;
                }
            }
        }
    }
    (at_one, mean, cross)
}

/// One held interval: Gamma, N = Q IG and the control block IGQG + h R of its cost (module
/// doc), and G(t) on the 5-point Gauss nodes (the square root of its cost, below).
struct Interval {
    gamma: Mat63,
    n: Mat63,
    r: Mat3,
    g: [Mat63; 5],
}

/// Hold intervals for `samples` output times over `span`: the default is ~1000 per `period`
/// (capped at [`MAX_HOLDS`]), a multiple of the sample intervals so every sample is a hold
/// boundary.
pub fn default_holds(span: f64, period: f64, samples: usize) -> usize {
    let per_sample = samples.saturating_sub(1).max(1);
    let wanted = if period.is_finite() && period > 0.0 {
        (1000.0 * span / period).ceil() as usize
    } else {
        1000
    };
    let wanted = wanted.clamp(per_sample, MAX_HOLDS.max(per_sample));
    wanted.div_ceil(per_sample) * per_sample
}

/// Largest default number of hold intervals (each costs four B_c evaluations and a QR of
/// 39 x 9; 20 000 take ~0.1 s for a Kepler chief).
pub const MAX_HOLDS: usize = 20_000;

/// Largest number of hold intervals asked for with `hold` (~1 kB each while solving).
pub const MAX_ASKED_HOLDS: usize = 200_000;

/// The sampled-data LQR over [t0, tf] with `holds` equal intervals, sampled on `samples`
/// equally spaced times (`holds` a multiple of `samples - 1`).
#[allow(clippy::too_many_arguments)]
pub(super) fn lqr_sampled<F: FundamentalSolutions + ?Sized>(
    modes: &F,
    c0: &Vec6,
    c_ref: &Vec6,
    t0: f64,
    tf: f64,
    weights: &LqrWeights,
    samples: usize,
    holds: usize,
) -> Result<LqrSolution> {
    let per = samples - 1;
    if holds == 0 || holds % per != 0 {
        return Err(Error::invalid(
            "hold",
            format!("{holds} intervals are not a multiple of the {per} sample intervals"),
        ));
    }
    if holds > MAX_ASKED_HOLDS {
        return Err(Error::invalid(
            "hold",
            format!("{holds} hold intervals (at most {MAX_ASKED_HOLDS}): ask for fewer samples"),
        ));
    }
    let h = (tf - t0) / holds as f64;
    if !h.is_finite() || h <= 0.0 || t0 + h == t0 {
        return Err(Error::invalid("hold", format!("{h:e} s is not a representable step")));
    }
    let (c, w) = gauss4();
    let (at_one, mean, cross) = interval_weights(&c);
    let times: Vec<f64> = (0..holds).flat_map(|k| c.map(|ci| t0 + (k as f64 + ci) * h)).collect();
    let b = control_matrices(modes, &times)?;
    let q = &weights.q;
    let (g5, w5) = gauss5();
    let l_at: [[f64; 4]; 5] = g5.map(|s| [0, 1, 2, 3].map(|j| lagrange_integral(&c, j, s)));
    // An interval's integrals from its four B_c (computed again in each pass: they are cheap
    // next to the B_c themselves, and keeping them would triple the memory).
    let interval = |bj: &[Mat63]| {
        let mut gamma = Mat63::zeros();
        let mut ig = Mat63::zeros();
        let mut igqg = Mat3::zeros();
        for j in 0..4 {
            gamma += bj[j] * (h * at_one[j]);
            ig += bj[j] * (h * h * mean[j]);
            let qb = q * bj[j];
            for (l, bl) in bj.iter().enumerate() {
                igqg += bl.transpose() * qb * (h * h * h * cross[l][j]);
            }
        }
        let g = l_at.map(|l| (0..4).fold(Mat63::zeros(), |acc, j| acc + bj[j] * (h * l[j])));
        Interval { gamma, n: q * ig, r: (igqg + igqg.transpose()) * 0.5 + weights.r * h, g }
    };
    debug_assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-12);

    // Backward, in square-root form: the cost-to-go 1/2 |C_k dc|^2 and the gains. A step is
    // min over u of |W^1/2 [dc; u]|^2 + |C_k+1 (dc + Gamma u)|^2, an orthogonal (QR)
    // reduction of the stacked rows with the u columns first: [R_uu R_ux; 0 C_k]. No product
    // P = C^T C is formed, so a cheap control with a heavy weight (Gamma^T P Gamma beyond
    // 1 / epsilon of R_k) keeps its digits: P_k = C_k^T C_k.
    let mut c = psd_sqrt6(&weights.s);
    let q_root = psd_sqrt6(q);
    let r_root = weights
        .r
        .cholesky()
        .map(|l| l.l().transpose())
        .ok_or_else(|| Error::invalid("LQR weight R", "must be symmetric positive definite"))?;
    let mut cost_to_go = vec![Mat6::zeros(); holds + 1];
    cost_to_go[holds] = c.transpose() * c;
    let mut gains = vec![Matrix3x6::zeros(); holds];
    for k in (0..holds).rev() {
        if k % 256 == 0 {
            interrupt::check()?;
        }
        let iv = interval(&b[4 * k..4 * k + 4]);
        // The interval's cost as rows: sqrt(w_i h) Q^1/2 [I, G(s_i)] on the 5 Gauss nodes
        // (exact for its degree-8 integrand) and sqrt(h) R^1/2 [0, I]; then C_k+1 [I, Gamma].
        // Columns: u first, then dc.
        let mut stacked = SMatrix::<f64, 39, 9>::zeros();
        for (i, (wi, gi)) in w5.iter().zip(&iv.g).enumerate() {
            let sq = q_root * (wi * h).sqrt();
            stacked.fixed_view_mut::<6, 3>(6 * i, 0).copy_from(&(sq * gi));
            stacked.fixed_view_mut::<6, 6>(6 * i, 3).copy_from(&sq);
        }
        stacked.fixed_view_mut::<3, 3>(30, 0).copy_from(&(r_root * h.sqrt()));
        stacked.fixed_view_mut::<6, 3>(33, 0).copy_from(&(c * iv.gamma));
        stacked.fixed_view_mut::<6, 6>(33, 3).copy_from(&c);
        let r = stacked.qr().r();
        debug_assert_eq!(r.nrows(), 9);
        let ruu = r.fixed_view::<3, 3>(0, 0).into_owned();
        let rux = r.fixed_view::<3, 6>(0, 3).into_owned();
        let gain = ruu.solve_upper_triangular(&rux).filter(|g| g.iter().all(|x| x.is_finite()));
        let Some(gain) = gain else {
            return Err(Error::invalid(
                "sampled-data Riccati recursion",
                format!("the control block is singular at hold {k}"),
            ));
        };
        c = r.fixed_view::<6, 6>(3, 3).into_owned();
        if c.iter().any(|x| !x.is_finite()) {
            return Err(Error::invalid(
                "sampled-data Riccati recursion",
                format!("the cost-to-go is not finite at hold {k}"),
            ));
        }
        gains[k] = gain;
        cost_to_go[k] = c.transpose() * c;
    }

    // Forward: the held closed loop, exact on the boundaries, with its cost terms.
    let dc0 = c0 - c_ref;
    let mut dc = dc0;
    let (mut state_cost, mut control_cost, mut delta_v) = (0.0, 0.0, 0.0);
    let mut dcs = Vec::with_capacity(samples);
    let mut us = Vec::with_capacity(samples);
    let mut u_last = Vec3::zeros();
    for (k, bj) in b.chunks_exact(4).enumerate() {
        let iv = interval(bj);
        let u = -(gains[k] * dc);
        if k % (holds / per) == 0 {
            dcs.push(dc);
            us.push(u);
        }
        // 1/2 int dc' Q dc over the interval, and 1/2 h u' R u.
        let igqg_u = iv.r - weights.r * h;
        state_cost +=
            0.5 * (h * dc.dot(&(q * dc)) + 2.0 * dc.dot(&(iv.n * u)) + u.dot(&(igqg_u * u)));
        control_cost += 0.5 * h * u.dot(&(weights.r * u));
        delta_v += h * u.norm();
        dc += iv.gamma * u;
        u_last = u;
    }
    dcs.push(dc);
    us.push(u_last);
    let times = super::super::grid(t0, tf, samples)?;
    let k0 = cost_to_go[0];
    let c0_cost = 0.5 * (c * dc0).norm_squared();
    Ok(LqrSolution {
        times,
        dc: dcs,
        u: us,
        k0,
        terminal_cost: 0.5 * dc.dot(&(weights.s * dc)),
        state_cost,
        control_cost,
        predicted_cost: c0_cost,
        delta_v,
        hold: Some(h),
        note: None,
        riccati: Riccati::Sampled { t0, h, cost_to_go },
        gain_scale: 1.0,
        tf,
    })
}

/// A square root of a symmetric positive semi-definite matrix: W^1/2 with W = (W^1/2)^T W^1/2
/// (rows sqrt(lambda_i) v_i^T; round-off negatives count as 0).
macro_rules! psd_sqrt {
    ($name:ident, $n:literal) => {
        fn $name(w: &SMatrix<f64, $n, $n>) -> SMatrix<f64, $n, $n> {
            let eig = ((w + w.transpose()) * 0.5).symmetric_eigen();
            let mut root = eig.eigenvectors.transpose();
            for (i, l) in eig.eigenvalues.iter().enumerate() {
                root.row_mut(i).scale_mut(l.max(0.0).sqrt());
            }
            root
        }
    };
}
psd_sqrt!(psd_sqrt6, 6);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_interval_weights_integrate_cubics_exactly() {
        let (c, w) = gauss4();
        let (at_one, mean, cross) = interval_weights(&c);
        // B(s) = s^3: G(s) = s^4 / 4, int G = 1/20, int G^2 = 1/144.
        let b: Vec<f64> = c.iter().map(|s| s * s * s).collect();
        let g1: f64 = (0..4).map(|j| at_one[j] * b[j]).sum();
        let ig: f64 = (0..4).map(|j| mean[j] * b[j]).sum();
        let igg: f64 = (0..4)
            .flat_map(|j| (0..4).map(move |l| (j, l)))
            .map(|(j, l)| cross[j][l] * b[j] * b[l])
            .sum();
        assert!((g1 - 0.25).abs() < 1e-15 && (ig - 0.05).abs() < 1e-15, "{g1} {ig}");
        assert!((igg - 1.0 / 144.0).abs() < 1e-15, "{igg}");
        assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-15);
        for j in 0..4 {
            assert!(
                (at_one[j] - w[j]).abs() < 1e-14 && (mean[j] - w[j] * (1.0 - c[j])).abs() < 1e-14
            );
        }
    }
}
