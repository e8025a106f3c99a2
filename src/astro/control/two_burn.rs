//! Two burns at given times (B&S Section III.C, last paragraph): with c(t) constant between
//! burns, [B_c(t1) B_c(t2)] [dv1; dv2] = dc* is a 6x6 linear system. "By necessity" it gives
//! the same answer as the classical factorisation of the Cartesian STM
//! Phi(t2, t1) = Psi(t2) Psi(t1)^-1 (checked in `tests/control.rs`).
//!
//! The system is singular when the two burns cannot reach every direction of c, e.g. when
//! t2 - t1 approaches a multiple of the period in which the position sub-block of the STM
//! loses rank. Its condition number kappa (rows equilibrated) is reported, and the
//! sensitivity of the total to the burn times, d(|dv1| + |dv2|)/dt (central differences,
//! step 1e-5 T). A timing error dt perturbs B_c by ~ n dt relative (n = 2 pi / T), so the
//! solution moves by ~ kappa n dt: above kappa = [`ILL_CONDITIONED`] (1e3: a 1e-3 error of
//! phase changes the answer by O(1)), or when one degree of phase changes the total by more
//! than 10 %, the result carries a warning. kappa is this sensitivity measure (2-norm, rows
//! equilibrated); whether the system is singular (an error) is decided, as for every solve of
//! the core, by [`crate::astro::linalg`]'s conditioning rule.

use super::control_matrix;
use super::plan::{Burn, ManeuverPlan};
use crate::astro::linalg::{self, Mat63};
use crate::astro::modes::FundamentalSolutions;
use crate::astro::{Error, Mat6, Result, Vec3, Vec6};

/// Condition number above which a two-burn solve is flagged as near-singular.
pub const ILL_CONDITIONED: f64 = 1e3;

/// A two-burn transfer.
#[derive(Debug, Clone, PartialEq)]
pub struct TwoBurn {
    /// The two burns.
    pub plan: ManeuverPlan,
    /// 2-norm condition number of [B_c(t1) B_c(t2)] (after row equilibration).
    pub condition: f64,
    /// d(total)/dt1 and d(total)/dt2 (velocity per time unit; NaN if a neighbour is singular).
    pub sensitivity: [f64; 2],
}

fn total_at<F: FundamentalSolutions + ?Sized>(modes: &F, dc: &Vec6, t1: f64, t2: f64) -> f64 {
    match (control_matrix(modes, t1), control_matrix(modes, t2)) {
        (Ok(b1), Ok(b2)) => linalg::solve(&system(&b1, &b2), dc, "two-burn geometry")
            .map_or(f64::NAN, |x| x.fixed_rows::<3>(0).norm() + x.fixed_rows::<3>(3).norm()),
        _ => f64::NAN,
    }
}

fn system(b1: &Mat63, b2: &Mat63) -> Mat6 {
    let mut m = Mat6::zeros();
    m.fixed_view_mut::<6, 3>(0, 0).copy_from(b1);
    m.fixed_view_mut::<6, 3>(0, 3).copy_from(b2);
    m
}

/// Condition number of the row-equilibrated system (so a choice of units for c does not
/// count as ill-conditioning).
fn condition(m: &Mat6) -> f64 {
    let mut e = *m;
    for i in 0..6 {
        let r = e.row(i).norm();
        if r > 0.0 {
            e.row_mut(i).unscale_mut(r);
        }
    }
    let sv = e.singular_values();
    sv.max() / sv.min()
}

/// Two burns at t1 < t2 taking c0 to c_target.
///
/// Errors: [`Error::InvalidInput`] unless t1 < t2 (finite); [`Error::Singular`] when the 6x6
/// system is numerically singular ([`crate::astro::linalg`]).
pub fn two_burn<F: FundamentalSolutions + ?Sized>(
    modes: &F,
    c0: &Vec6,
    c_target: &Vec6,
    t1: f64,
    t2: f64,
) -> Result<TwoBurn> {
    if !(t1.is_finite() && t2.is_finite() && t1 < t2) {
        return Err(Error::invalid("burn times", format!("need t1 < t2, got {t1}, {t2}")));
    }
    super::check_constants(c0, c_target)?;
    let (b1, b2) = (control_matrix(modes, t1)?, control_matrix(modes, t2)?);
    let m = system(&b1, &b2);
    let dc = c_target - c0;
    let x = linalg::solve(&m, &dc, "two-burn geometry")
        .map_err(|e| e.context(format!("[B_c(t1) B_c(t2)] at t1 = {t1}, t2 = {t2}")))?;
    let cond = condition(&m);
    let dv1 = Vec3::new(x[0], x[1], x[2]);
    let dv2 = Vec3::new(x[3], x[4], x[5]);
    if !(dv1.norm() + dv2.norm()).is_finite() {
        return Err(Error::invalid(
            "two-burn transfer",
            format!(
                "the burns at t1 = {t1}, t2 = {t2} overflow: |dv1| = {:e}, |dv2| = {:e}",
                dv1.norm(),
                dv2.norm()
            ),
        ));
    }
    let burns = vec![Burn { t: t1, dv: dv1, dc: b1 * dv1 }, Burn { t: t2, dv: dv2, dc: b2 * dv2 }];
    let mut plan = ManeuverPlan::new(*c0, *c_target, burns, modes.frame());
    let h = 1e-5 * modes.period();
    let d1 = (total_at(modes, &dc, t1 + h, t2) - total_at(modes, &dc, t1 - h, t2)) / (2.0 * h);
    let d2 = (total_at(modes, &dc, t1, t2 + h) - total_at(modes, &dc, t1, t2 - h)) / (2.0 * h);
    let total = plan.total_dv();
    let per_degree = d1.abs().max(d2.abs()) * modes.period() / 360.0 / total;
    if cond > ILL_CONDITIONED || per_degree > 0.1 {
        plan.warnings.push(format!(
            "near-singular two-burn geometry at t1 = {t1}, t2 = {t2}: condition number \
             {cond:.3e}, d(total)/dt = ({d1:.3e}, {d2:.3e}) per time unit, i.e. {:.0} % of the \
             total per degree of orbital phase; the cost is very sensitive to the burn times",
            100.0 * per_degree
        ));
    }
    Ok(TwoBurn { plan, condition: cond, sensitivity: [d1, d2] })
}

/// One pair of a scan.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairCost {
    /// First burn time.
    pub t1: f64,
    /// Second burn time.
    pub t2: f64,
    /// |dv1| + |dv2| (NaN when singular).
    pub total_dv: f64,
    /// Condition number of the pair (infinite when singular).
    pub condition: f64,
}

/// Every pair t_i < t_j of `times` with its two-burn cost; the best pair is the one with the
/// smallest finite cost. B_c is evaluated once per time; the pairs run on all cores (the
/// results are the serial ones bit for bit).
pub fn two_burn_scan<F: FundamentalSolutions + ?Sized>(
    modes: &F,
    c0: &Vec6,
    c_target: &Vec6,
    times: &[f64],
) -> Result<(Vec<PairCost>, Option<PairCost>)> {
    let mut ts = times.to_vec();
    if ts.iter().any(|t| !t.is_finite()) {
        return Err(Error::invalid("scan times", "all times must be finite"));
    }
    ts.sort_by(f64::total_cmp);
    ts.dedup();
    if ts.len() < 2 {
        return Err(Error::invalid("scan times", "need at least 2 distinct times"));
    }
    let bs = super::control_matrices(modes, &ts)?;
    let dc = c_target - c0;
    // The rows of pairs (t_i, t_j > t_i) are independent: one per task on all cores, in order.
    let rows: Vec<usize> = (0..ts.len()).collect();
    let rows = crate::astro::interrupt::par_map(&rows, |&i| -> Result<Vec<PairCost>> {
        crate::astro::interrupt::charge(ts.len() as u64)?;
        Ok((i + 1..ts.len())
            .map(|j| {
                let m = system(&bs[i], &bs[j]);
                let cond = condition(&m);
                let total = linalg::solve(&m, &dc, "two-burn geometry").map_or(f64::NAN, |x| {
                    x.fixed_rows::<3>(0).norm() + x.fixed_rows::<3>(3).norm()
                });
                PairCost { t1: ts[i], t2: ts[j], total_dv: total, condition: cond }
            })
            .collect())
    })?;
    let mut out = Vec::with_capacity(ts.len() * (ts.len() - 1) / 2);
    for row in rows {
        out.extend(row?);
    }
    let best = out
        .iter()
        .filter(|p| p.total_dv.is_finite())
        .min_by(|a, b| a.total_dv.total_cmp(&b.total_dv))
        .copied();
    Ok((out, best))
}
