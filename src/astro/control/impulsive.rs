//! The fuel-optimal impulsive plan of B&S Section III.C (after Guffanti & D'Amico, Ref. 5).
//!
//! **Primal** (Eq. 56-57): over candidate times t_1..t_N,
//! minimise J = sum_j ||dv_j|| subject to sum_j B_c(t_j) dv_j = dc* = c* - c0,
//! posed for clarabel as a second-order cone program with one cone (s_j, dv_j), s_j >= ||dv_j||,
//! per candidate time and the objective sum_j s_j.
//!
//! **Dual** (Eq. 61): maximise eta^T dc* subject to ||B_c(t_j)^T eta|| <= 1 for all j. It is
//! read from clarabel's equality multipliers: clarabel solves min q^T x, A x + s = b, s in K,
//! with the dual max -b^T z, A^T z + q = 0; the equality rows carry b = dc*, so
//! eta = -z_eq (in the scaled coordinates, mapped back below). The optimum satisfies
//! J_min = eta^T dc* (Eq. 60 with max_t ||B_c^T eta|| = 1), the burns sit where
//! ||B_c(t)^T eta|| = 1 (the active times) and point along B_c(t_i)^T eta (Eq. 62), and their
//! magnitudes solve the linear system of Eq. 63.
//!
//! Reading of the OCR text: Eq. 57 refers to "the dynamics in Eq. (63)", meaning Eq. 56;
//! Eq. 58 lost its norms and the Dirac impulses (u(t) = sum_i dv_i delta(t - t_i) with
//! sum_i ||dv_i|| <= J); in Eq. 62 the time is t_i. Eq. 60-61 and 63 hold as printed and are
//! checked numerically (`tests/control.rs`: primal and dual agree, Eq. 63 reproduces the
//! primal magnitudes).
//!
//! **Scaling.** The constants can be ~1e-6 (CR3BP, LU) while B_c's rows differ by orders of
//! magnitude (unnormalised modes). The equality rows are scaled by D = diag(1 / max_j
//! ||row_i B_c(t_j)||), rotated onto the range of the Gram matrix sum_j D B_j B_j^T D (so a
//! rank-deficient candidate set is handled, and a target outside its range is reported as
//! infeasible), and the right-hand side is divided by sigma = its norm: the solver sees an
//! O(1) problem, and dv, J and eta are mapped back exactly.
//!
//! **Working set.** The optimum has at most six burns, so most cones are inactive. Above 48
//! candidates the SOCP is first solved on 32 evenly spaced ones, then the candidates where
//! the switching function ||B_c(t_j)^T eta|| exceeds 1 (dual infeasible) are added and the
//! SOCP solved again, until none does. The result is the optimum of the full problem (eta is
//! dual feasible for all candidates and the burns primal feasible with the same cost), at a
//! cost that grows with the number of candidates only through the evaluation of B_c.
//! `working_set = false` solves the full problem with one cone per candidate in one go.
//!
//! **Polishing.** The interior-point solution has tiny non-zero dv at inactive times (and
//! an active time next to a burn split across two grid points can carry a negligible share);
//! burns below `min_dv_fraction J` (default 1e-5 J) are dropped and the remaining burns are corrected by the minimum-norm
//! change that makes sum B_c dv = dc* hold to round-off (the correction is of the order of the
//! solver tolerance, ~1e-9 J).
//!
//! **Merging.** When the continuous optimum lies between two grid points the SOCP may split
//! that burn across the two neighbours (nearly parallel dv, both times active). With
//! `merge = true` such neighbours (angle below `merge_angle`) are replaced by one burn at their
//! |dv|-weighted mean time and the SOCP is solved again on the reduced set of times; the
//! merge is kept only if it does not raise the cost by more than `merge_tol` (relative) and
//! reported in the warnings. On a coarse grid whose neighbours are genuinely separate burns
//! (the T/16 grids of Tables 3-4) leave it off.
//!
//! The file is a little over 600 lines because these five steps are one pipeline on the same
//! scaled problem (the SOCP of the working set, its dual, Eq. 63, polish, merge); half of it
//! is this description.

use super::plan::{Burn, ManeuverPlan};
use super::{control_matrices, control_matrix};
use crate::astro::linalg::Mat63;
use crate::astro::modes::FundamentalSolutions;
use crate::astro::{Error, Result, Vec3, Vec6};
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};
use nalgebra::{DMatrix, DVector, SMatrix};

/// Settings of the impulsive plan.
#[derive(Debug, Clone, PartialEq)]
pub struct ImpulsiveOptions {
    /// Candidate burn times (sorted and deduplicated by the solver).
    pub times: Vec<f64>,
    /// Largest allowed |dv| of one burn (none by default).
    pub max_dv: Option<f64>,
    /// Merge burns split across adjacent grid points (see the module doc).
    pub merge: bool,
    /// Largest angle (rad) between neighbouring burns that are merged.
    pub merge_angle: f64,
    /// Largest relative cost increase a merge may cause.
    pub merge_tol: f64,
    /// A candidate time is active when ||B_c(t)^T eta|| > 1 - `active_tol`.
    pub active_tol: f64,
    /// Solve on a growing working set of candidates (exact; see the module doc).
    pub working_set: bool,
    /// Burns smaller than this fraction of J are dropped before polishing (default 1e-5).
    pub min_dv_fraction: f64,
}

impl ImpulsiveOptions {
    /// Defaults on the given candidate times: no cap, no merge, merge angle 5 deg,
    /// merge tolerance 1e-3, active tolerance 1e-4, working set on, burns below 1e-5 J dropped.
    pub fn on(times: Vec<f64>) -> Self {
        ImpulsiveOptions {
            times,
            max_dv: None,
            merge: false,
            merge_angle: 5f64.to_radians(),
            merge_tol: 1e-3,
            active_tol: 1e-4,
            working_set: true,
            min_dv_fraction: 1e-5,
        }
    }
}

/// The optimal plan with its certificate.
#[derive(Debug, Clone, PartialEq)]
pub struct ImpulsiveSolution {
    /// The plan (merged if requested and accepted).
    pub plan: ManeuverPlan,
    /// The plan on the candidate grid, before any merge.
    pub grid_plan: ManeuverPlan,
    /// Primal optimum J = sum ||dv_j|| on the grid (Eq. 57).
    pub cost_primal: f64,
    /// Dual optimum: eta^T dc* (Eq. 61) minus, with a Dv cap, the cap's multiplier term.
    pub cost_dual: f64,
    /// |primal - dual| / primal.
    pub gap: f64,
    /// The dual vector eta of Eq. 61 (in the units of 1/c per velocity: eta^T dc* is a dv).
    pub eta: Vec6,
    /// The sorted candidate times.
    pub times: Vec<f64>,
    /// ||B_c(t_j)^T eta|| at each candidate (the switching function: <= 1, = 1 at burns).
    pub switching: Vec<f64>,
    /// Indices of the active candidates (|switching - 1| < active_tol).
    pub active: Vec<usize>,
    /// Eq. 63: the magnitudes solving sum_i B_c(t_i) u_i dv_i = dc* on the active times.
    pub eq63_magnitudes: Vec<f64>,
    /// Eq. 63 relative residual ||sum B u dv - dc*|| / ||dc*||.
    pub eq63_residual: f64,
    /// Largest |Eq. 63 magnitude - primal |dv|| over the active times, relative to J
    /// (NaN when more than 6 times are active: the system is then underdetermined).
    pub eq63_vs_primal: f64,
    /// Largest angle (rad) between a primal burn and B_c(t)^T eta (Eq. 62).
    pub direction_error: f64,
    /// Clarabel's status.
    pub status: String,
    /// Clarabel's iterations (of the last grid solve).
    pub iterations: u32,
    /// SOCP solves of the working-set method (1 without it).
    pub rounds: usize,
    /// Candidates in the final SOCP (all of them without the working-set method).
    pub working_set: usize,
}

/// Result of one SOCP solve on a set of times.
struct Socp {
    dv: Vec<Vec3>,
    eta: Vec6,
    dual: f64,
    status: SolverStatus,
    iterations: u32,
}

/// B&S Eq. 56-63: the fuel-optimal impulsive plan from `c0` to `c_target` on the candidate
/// times of `opts`.
///
/// Errors: [`Error::InvalidInput`] for fewer than 2 distinct finite times or a bad option;
/// [`Error::Infeasible`] when dc* is not reachable with burns at the candidate times (or not
/// within the Dv cap); [`Error::NoConvergence`] when clarabel stops without a solution.
/// Clarabel's reduced-accuracy statuses are accepted and reported in `plan.warnings`.
pub fn plan_impulsive<F: FundamentalSolutions + ?Sized>(
    modes: &F,
    c0: &Vec6,
    c_target: &Vec6,
    opts: &ImpulsiveOptions,
) -> Result<ImpulsiveSolution> {
    let mut times = opts.times.clone();
    if let Some(t) = times.iter().find(|t| !t.is_finite()) {
        return Err(Error::invalid("candidate times", format!("{t} is not finite")));
    }
    times.sort_by(f64::total_cmp);
    times.dedup();
    if times.len() < 2 {
        return Err(Error::invalid(
            "candidate times",
            format!("{} distinct time(s): a plan needs at least 2", times.len()),
        ));
    }
    if let Some(cap) = opts.max_dv {
        if !(cap.is_finite() && cap > 0.0) {
            return Err(Error::invalid("max_dv", format!("{cap} must be positive")));
        }
    }
    if !(0.0..1e-2).contains(&opts.min_dv_fraction) {
        return Err(Error::invalid(
            "min_dv_fraction",
            format!("{} must be in [0, 0.01)", opts.min_dv_fraction),
        ));
    }
    if !(opts.active_tol > 0.0 && opts.active_tol < 1.0) {
        return Err(Error::invalid("active_tol", format!("{} must be in (0, 1)", opts.active_tol)));
    }
    super::check_constants(c0, c_target)?;
    let frame = modes.frame();
    let dc = c_target - c0;
    let bs = control_matrices(modes, &times)?;
    if dc.norm() == 0.0 {
        let plan = ManeuverPlan::new(*c0, *c_target, Vec::new(), frame);
        return Ok(ImpulsiveSolution {
            grid_plan: plan.clone(),
            plan,
            cost_primal: 0.0,
            cost_dual: 0.0,
            gap: 0.0,
            eta: Vec6::zeros(),
            switching: vec![0.0; times.len()],
            times,
            active: Vec::new(),
            eq63_magnitudes: Vec::new(),
            eq63_residual: 0.0,
            eq63_vs_primal: 0.0,
            direction_error: 0.0,
            status: "trivial (c* = c0)".into(),
            iterations: 0,
            rounds: 0,
            working_set: 0,
        });
    }

    let (socp, rounds, working) = solve_all(&bs, &dc, opts.max_dv, opts.working_set)?;
    let mut warnings = Vec::new();
    if let Some(w) = status_warning(socp.status) {
        warnings.push(w);
    }
    let cost_primal: f64 = socp.dv.iter().map(|v| v.norm()).sum();
    let gap = (cost_primal - socp.dual).abs() / cost_primal.max(f64::MIN_POSITIVE);

    // Certificate: switching function, active set, Eq. 62 directions, Eq. 63 magnitudes.
    let eta = socp.eta;
    let switching: Vec<f64> = bs.iter().map(|b| (b.transpose() * eta).norm()).collect();
    let active: Vec<usize> = (0..times.len())
        .filter(|&j| (switching[j] - 1.0).abs() < opts.active_tol || switching[j] > 1.0)
        .collect();
    let (eq63_magnitudes, eq63_residual) = eq63(&bs, &eta, &dc, &active);
    let eq63_vs_primal = if active.len() <= 6 {
        active
            .iter()
            .zip(&eq63_magnitudes)
            .map(|(&j, a)| (a - socp.dv[j].norm()).abs())
            .fold(0.0, f64::max)
            / cost_primal
    } else {
        f64::NAN
    };
    let direction_error = socp
        .dv
        .iter()
        .zip(&bs)
        .filter(|(v, _)| v.norm() > 1e-4 * cost_primal)
        .map(|(v, b)| v.angle(&(b.transpose() * eta)))
        .fold(0.0, f64::max);

    let grid_burns =
        polish(&times, &bs, &socp.dv, &dc, opts.min_dv_fraction * cost_primal, &mut warnings);
    let mut grid_plan = ManeuverPlan::new(*c0, *c_target, grid_burns, frame);
    grid_plan.warnings = warnings.clone();
    let mut plan = grid_plan.clone();
    if opts.merge {
        if let Some(merged) = merge(modes, &grid_plan, &times, opts, cost_primal)? {
            plan = merged;
        }
    }
    Ok(ImpulsiveSolution {
        plan,
        grid_plan,
        cost_primal,
        cost_dual: socp.dual,
        gap,
        eta,
        times,
        switching,
        active,
        eq63_magnitudes,
        eq63_residual,
        eq63_vs_primal,
        direction_error,
        status: format!("{:?}", socp.status),
        iterations: socp.iterations,
        rounds,
        working_set: working,
    })
}

/// Candidate counts up to this are solved in one SOCP even with the working-set method.
const WORKING_SET_MIN: usize = 48;
/// Initial working-set size.
const WORKING_SET_START: usize = 32;
/// A candidate outside the working set violates dual feasibility when ||B^T eta|| exceeds
/// 1 + this (the certified optimum is then within this relative margin of the full one).
const VIOLATION: f64 = 1e-9;

/// The SOCP over all candidates, directly or by the working-set method: solve on a subset W,
/// evaluate the switching function ||B_c(t_j)^T eta|| on every candidate, add the violators
/// (its local maxima above 1, and the largest ones) to W, repeat. When no candidate
/// violates, eta is dual feasible for the full problem and the W-supported burns are primal
/// feasible with the same cost: the full optimum (within [`VIOLATION`]). A subset that
/// cannot reach the target or a solve that fails falls back to the full problem.
/// Returns the solution on all candidates, the number of solves and the final size of W.
fn solve_all(
    bs: &[Mat63],
    dc: &Vec6,
    max_dv: Option<f64>,
    working_set: bool,
) -> Result<(Socp, usize, usize)> {
    let sc = scaling(bs, dc)?;
    let n = bs.len();
    if !working_set || n <= WORKING_SET_MIN {
        return Ok((solve_socp(bs, &sc, max_dv)?, 1, n));
    }
    let mut ws: Vec<usize> =
        (0..WORKING_SET_START).map(|k| k * (n - 1) / (WORKING_SET_START - 1)).collect();
    ws.dedup();
    let mut rounds = 0;
    while rounds < 40 && ws.len() < n / 2 {
        crate::astro::interrupt::check()?;
        rounds += 1;
        let sub: Vec<Mat63> = ws.iter().map(|&j| bs[j]).collect();
        let sol = match solve_socp(&sub, &sc, max_dv) {
            Ok(s) => s,
            Err(_) => break,
        };
        let sw: Vec<f64> = bs.iter().map(|b| (b.transpose() * sol.eta).norm()).collect();
        let mut member = vec![false; n];
        ws.iter().for_each(|&j| member[j] = true);
        let mut violators: Vec<usize> =
            (0..n).filter(|&j| !member[j] && sw[j] > 1.0 + VIOLATION).collect();
        if violators.is_empty() {
            let mut dv = vec![Vec3::zeros(); n];
            for (k, &j) in ws.iter().enumerate() {
                dv[j] = sol.dv[k];
            }
            let len = ws.len();
            return Ok((Socp { dv, ..sol }, rounds, len));
        }
        let peak = |j: usize| (j == 0 || sw[j] >= sw[j - 1]) && (j + 1 == n || sw[j] >= sw[j + 1]);
        let mut add: Vec<usize> = violators.iter().copied().filter(|&j| peak(j)).collect();
        violators.sort_by(|a, b| sw[*b].total_cmp(&sw[*a]));
        add.extend(violators.iter().take(8));
        ws.extend(add);
        ws.sort_unstable();
        ws.dedup();
    }
    Ok((solve_socp(bs, &sc, max_dv)?, rounds + 1, n))
}

fn status_warning(status: SolverStatus) -> Option<String> {
    match status {
        SolverStatus::Solved => None,
        s => Some(format!(
            "clarabel finished with status {s:?} (reduced accuracy): the plan is usable, \
             check the primal-dual gap and the target error"
        )),
    }
}

/// The scaled, range-projected equality rows shared by every solve on subsets of `bs`.
struct Scaling {
    /// W = U^T D (r x 6).
    w: DMatrix<f64>,
    /// ||W dc*||.
    sigma: f64,
    /// W dc* / sigma.
    rhs: DVector<f64>,
}

/// Row scaling and range of the inputs over all candidates (see the module doc); a target
/// outside the range is [`Error::Infeasible`].
fn scaling(bs: &[Mat63], dc: &Vec6) -> Result<Scaling> {
    // Row scaling D.
    let mut d = Vec6::zeros();
    for i in 0..6 {
        let r = bs.iter().map(|b| b.row(i).norm()).fold(0.0, f64::max);
        if r == 0.0 || !r.is_finite() {
            if dc[i] != 0.0 {
                return Err(Error::Infeasible {
                    what: "impulsive plan",
                    reason: format!(
                        "no burn at the candidate times changes c{} (row {} of B_c is zero), \
                         but dc*{} = {:e}",
                        i + 1,
                        i + 1,
                        i + 1,
                        dc[i]
                    ),
                });
            }
            d[i] = 0.0;
        } else {
            d[i] = 1.0 / r;
        }
    }
    // Gram matrix of the scaled inputs and its range.
    let mut gram = SMatrix::<f64, 6, 6>::zeros();
    for b in bs {
        let db = Mat63::from_fn(|i, k| d[i] * b[(i, k)]);
        gram += db * db.transpose();
    }
    let eig = gram.symmetric_eigen();
    let lmax = eig.eigenvalues.max();
    let keep: Vec<usize> = (0..6).filter(|&i| eig.eigenvalues[i] > 1e-13 * lmax).collect();
    let r = keep.len();
    let u = DMatrix::from_fn(6, r, |i, k| eig.eigenvectors[(i, keep[k])]);
    let ddc = Vec6::from_fn(|i, _| d[i] * dc[i]);
    let proj = &u * (u.transpose() * DVector::from_column_slice(ddc.as_slice()));
    let outside = (DVector::from_column_slice(ddc.as_slice()) - &proj).norm();
    if outside > 1e-9 * ddc.norm() {
        return Err(Error::Infeasible {
            what: "impulsive plan",
            reason: format!(
                "dc* is not reachable with burns at the candidate times: [B_c(t_j)] has rank \
                 {r} and {:.2e} of the (scaled) target lies outside its range; add times or \
                 widen the interval",
                outside / ddc.norm()
            ),
        });
    }
    // W = U^T D: rows of the constraint.
    let w = DMatrix::from_fn(r, 6, |k, i| u[(i, k)] * d[i]);
    let wdc = &w * DVector::from_column_slice(dc.as_slice());
    let sigma = wdc.norm();
    let rhs = &wdc / sigma;
    Ok(Scaling { w, sigma, rhs })
}

/// Solve the SOCP of Eq. 57 on the input matrices `bs` with the rows of `sc`.
fn solve_socp(bs: &[Mat63], sc: &Scaling, max_dv: Option<f64>) -> Result<Socp> {
    let n = bs.len();
    let (w, sigma, rhs) = (&sc.w, sc.sigma, &sc.rhs);
    let r = w.nrows();
    let cap = max_dv.map(|c| c / sigma);

    // Variables per time j: (s_j, dv_j) at columns 4j..4j+3.
    // Rows: r equalities, then 4 cone rows per time, then (with a cap) one row per time.
    let m = r + 4 * n + if cap.is_some() { n } else { 0 };
    let mut colptr = Vec::with_capacity(4 * n + 1);
    let mut rowval = Vec::with_capacity(n * (2 + 3 * (r + 1)));
    let mut nzval = Vec::with_capacity(rowval.capacity());
    colptr.push(0);
    for (j, b) in bs.iter().enumerate() {
        rowval.push(r + 4 * j);
        nzval.push(-1.0);
        if cap.is_some() {
            rowval.push(r + 4 * n + j);
            nzval.push(1.0);
        }
        colptr.push(rowval.len());
        let wb = w * DMatrix::from_column_slice(6, 3, b.as_slice());
        for k in 0..3 {
            for i in 0..r {
                rowval.push(i);
                nzval.push(wb[(i, k)]);
            }
            rowval.push(r + 4 * j + 1 + k);
            nzval.push(-1.0);
            colptr.push(rowval.len());
        }
    }
    let a = CscMatrix::new(m, 4 * n, colptr, rowval, nzval);
    let p = CscMatrix::zeros((4 * n, 4 * n));
    let mut q = vec![0.0; 4 * n];
    for j in 0..n {
        q[4 * j] = 1.0;
    }
    let mut bvec = vec![0.0; m];
    bvec[..r].copy_from_slice(rhs.as_slice());
    let mut cones = vec![SupportedConeT::ZeroConeT(r)];
    cones.extend((0..n).map(|_| SupportedConeT::SecondOrderConeT(4)));
    if let Some(c) = cap {
        bvec[r + 4 * n..].iter_mut().for_each(|x| *x = c);
        cones.push(SupportedConeT::NonnegativeConeT(n));
    }
    let settings = DefaultSettingsBuilder::default()
        .verbose(std::env::var("RELMO_CLARABEL_VERBOSE").is_ok())
        .tol_gap_abs(1e-10)
        .tol_gap_rel(1e-10)
        .tol_feas(1e-10)
        .max_iter(200)
        .build()
        .map_err(|e| Error::invalid("clarabel settings", e.to_string()))?;
    let mut solver = DefaultSolver::new(&p, &q, &a, &bvec, &cones, settings)
        .map_err(|e| Error::invalid("impulsive SOCP", format!("clarabel refused it: {e}")))?;
    solver.solve();
    let sol = &solver.solution;
    match sol.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => {}
        SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
            return Err(Error::Infeasible {
                what: "impulsive plan",
                reason: match max_dv {
                    Some(c) => format!(
                        "dc* cannot be reached with |dv| <= {c:e} per burn at these {n} times \
                         (clarabel: {:?}); raise max_dv or add times",
                        sol.status
                    ),
                    None => format!("clarabel reports {:?}", sol.status),
                },
            })
        }
        SolverStatus::DualInfeasible | SolverStatus::AlmostDualInfeasible => {
            // J >= 0 is bounded below, so this can only be a numerical breakdown.
            return Err(Error::invalid(
                "impulsive SOCP",
                format!("clarabel reports {:?}: the problem data are ill-posed", sol.status),
            ));
        }
        _ => {
            return Err(Error::NoConvergence {
                what: "impulsive SOCP (clarabel)",
                iterations: sol.iterations as usize,
                residual: sol.r_prim.max(sol.r_dual),
            })
        }
    }
    let dv: Vec<Vec3> = (0..n)
        .map(|j| Vec3::new(sol.x[4 * j + 1], sol.x[4 * j + 2], sol.x[4 * j + 3]) * sigma)
        .collect();
    // Dual: y = -z_eq in the scaled rows; eta = W^T y (see the module doc).
    let y = DVector::from_iterator(r, sol.z[..r].iter().map(|z| -z));
    let eta_d = w.transpose() * &y;
    let rhs = rhs.clone();
    let eta = Vec6::from_column_slice(eta_d.as_slice());
    // Dual objective -b^T z, mapped back by sigma.
    let mut dual = y.dot(&rhs);
    if let Some(c) = cap {
        dual -= c * sol.z[r + 4 * n..].iter().sum::<f64>();
    }
    Ok(Socp { dv, eta, dual: dual * sigma, status: sol.status, iterations: sol.iterations })
}

/// Eq. 63: magnitudes a_i >= 0 with sum_i B_c(t_i) u_i a_i = dc*, u_i = B^T eta / ||B^T eta||
/// (least squares, minimum norm when underdetermined). Returns (a, relative residual).
fn eq63(bs: &[Mat63], eta: &Vec6, dc: &Vec6, active: &[usize]) -> (Vec<f64>, f64) {
    if active.is_empty() {
        return (Vec::new(), 1.0);
    }
    let m = DMatrix::from_fn(6, active.len(), |i, k| {
        let b = &bs[active[k]];
        let u = b.transpose() * eta;
        (b * u.normalize())[i]
    });
    let rhs = DVector::from_column_slice(dc.as_slice());
    let a = m
        .clone()
        .svd(true, true)
        .solve(&rhs, 1e-12)
        .unwrap_or_else(|_| DVector::zeros(active.len()));
    let res = (&m * &a - &rhs).norm() / rhs.norm();
    (a.iter().copied().collect(), res)
}

/// Drop the interior-point dust and correct the remaining burns so the target holds exactly.
fn polish(
    times: &[f64],
    bs: &[Mat63],
    dv: &[Vec3],
    dc: &Vec6,
    threshold: f64,
    warnings: &mut Vec<String>,
) -> Vec<Burn> {
    let keep: Vec<usize> = (0..dv.len()).filter(|&j| dv[j].norm() > threshold).collect();
    let mut dvs: Vec<Vec3> = keep.iter().map(|&j| dv[j]).collect();
    let reached: Vec6 = keep.iter().zip(&dvs).map(|(&j, v)| bs[j] * v).sum();
    let res = dc - reached;
    // No burn left (all were dust): nothing to correct, and nalgebra's SVD panics on 6 x 0.
    if res.norm() > 0.0 && !keep.is_empty() {
        let m = DMatrix::from_fn(6, 3 * keep.len(), |i, c| bs[keep[c / 3]][(i, c % 3)]);
        if let Ok(corr) =
            m.svd(true, true).solve(&DVector::from_column_slice(res.as_slice()), 1e-14)
        {
            for (k, v) in dvs.iter_mut().enumerate() {
                *v += Vec3::new(corr[3 * k], corr[3 * k + 1], corr[3 * k + 2]);
            }
        }
    }
    let after: Vec6 = keep.iter().zip(&dvs).map(|(&j, v)| bs[j] * v).sum();
    let err = (dc - after).norm() / dc.norm();
    if err > 1e-9 {
        warnings.push(format!("the burns reach dc* only to {err:.1e} (relative)"));
    }
    keep.iter().zip(dvs).map(|(&j, v)| Burn { t: times[j], dv: v, dc: bs[j] * v }).collect()
}

/// Merge neighbouring, nearly parallel grid burns and re-solve on the reduced times.
fn merge<F: FundamentalSolutions + ?Sized>(
    modes: &F,
    grid: &ManeuverPlan,
    times: &[f64],
    opts: &ImpulsiveOptions,
    cost_grid: f64,
) -> Result<Option<ManeuverPlan>> {
    let index = |t: f64| times.iter().position(|&s| s == t);
    let mut groups: Vec<Vec<Burn>> = Vec::new();
    for b in &grid.burns {
        let joins = groups.last().and_then(|g| g.last()).is_some_and(|prev| {
            matches!((index(prev.t), index(b.t)), (Some(i), Some(j)) if j == i + 1)
                && prev.dv.angle(&b.dv) < opts.merge_angle
        });
        if joins {
            if let Some(g) = groups.last_mut() {
                g.push(*b);
            }
        } else {
            groups.push(vec![*b]);
        }
    }
    if groups.len() == grid.burns.len() {
        return Ok(None);
    }
    let new_times: Vec<f64> = groups
        .iter()
        .map(|g| {
            let w: f64 = g.iter().map(|b| b.dv.norm()).sum();
            g.iter().map(|b| b.t * b.dv.norm()).sum::<f64>() / w
        })
        .collect();
    let bs = new_times.iter().map(|&t| control_matrix(modes, t)).collect::<Result<Vec<_>>>()?;
    let dc = grid.c_target - grid.c0;
    let merged = match scaling(&bs, &dc).and_then(|sc| solve_socp(&bs, &sc, opts.max_dv)) {
        Ok(s) => s,
        Err(_) => return Ok(None),
    };
    let cost: f64 = merged.dv.iter().map(|v| v.norm()).sum();
    if cost > cost_grid * (1.0 + opts.merge_tol) {
        return Ok(None);
    }
    let mut warnings = grid.warnings.clone();
    if let Some(w) = status_warning(merged.status) {
        warnings.push(w);
    }
    let burns =
        polish(&new_times, &bs, &merged.dv, &dc, opts.min_dv_fraction * cost, &mut warnings);
    warnings.push(format!(
        "merged {} grid burns split across neighbouring times into {}: total {:.6e} (grid {:.6e})",
        grid.burns.len(),
        burns.len(),
        cost,
        cost_grid
    ));
    let mut plan = ManeuverPlan::new(grid.c0, grid.c_target, burns, &grid.frame);
    plan.warnings = warnings;
    Ok(Some(plan))
}

/// The pipeline's stages, one by one, for the benchmark's breakdown (`benches/control.rs`):
/// not an API, the same private functions [`plan_impulsive`] runs.
#[doc(hidden)]
pub mod stages {
    use super::*;

    /// B_c(t_j) at every candidate.
    pub fn control_matrices<F: FundamentalSolutions + ?Sized>(
        modes: &F,
        times: &[f64],
    ) -> Result<Vec<Mat63>> {
        super::control_matrices(modes, times)
    }

    /// The row scaling and range over all candidates.
    pub fn scaling_only(bs: &[Mat63], dc: &Vec6) -> Result<()> {
        super::scaling(bs, dc).map(|_| ())
    }

    /// The working-set SOCP rounds (or the single full solve): (eta, solves, final size).
    pub fn socp(bs: &[Mat63], dc: &Vec6) -> Result<(Vec6, usize, usize)> {
        let (s, rounds, ws) = solve_all(bs, dc, None, true)?;
        Ok((s.eta, rounds, ws))
    }

    /// One clarabel solve on the subset `ws` of the candidates (scaled over all of them).
    pub fn one_solve(bs: &[Mat63], dc: &Vec6, ws: &[usize]) -> Result<Vec6> {
        let sc = super::scaling(bs, dc)?;
        let sub: Vec<Mat63> = ws.iter().map(|&j| bs[j]).collect();
        Ok(solve_socp(&sub, &sc, None)?.eta)
    }

    /// The certificate after the solve: switching function, active set, Eq. 63, Eq. 62.
    pub fn certificate(bs: &[Mat63], dc: &Vec6, eta: &Vec6) -> usize {
        let switching: Vec<f64> = bs.iter().map(|b| (b.transpose() * eta).norm()).collect();
        let active: Vec<usize> = (0..bs.len())
            .filter(|&j| (switching[j] - 1.0).abs() < 1e-4 || switching[j] > 1.0)
            .collect();
        let (m, _) = eq63(bs, eta, dc, &active);
        m.len()
    }
}
