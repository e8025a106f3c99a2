//! Maneuver plans in c-space (B&S Section III.B-C): the impulsive SOCP and its dual, two-burn
//! transfers, LQR. Most tests plan on the library's CW modes of B&S Eq. 15 (cheap and exact), so
//! the generic planner is tested apart from the Keplerian and Floquet mode families; `keplerian`
//! repeats the paper's Section IV.C example. The CR3BP Tables 2-4 are script checks
//! (`scripts::table2_stable_halo_control` and the next two).

use crate::common::assert_rel;
use relmo::astro::constants::EARTH;
use relmo::astro::control::impulsive::{plan_impulsive, ImpulsiveOptions};
use relmo::astro::control::lqr::{lqr, LqrWeights};
use relmo::astro::control::plan::ManeuverPlan;
use relmo::astro::control::two_burn::{two_burn, two_burn_scan};
use relmo::astro::control::{control_matrix, grid};
use relmo::astro::dynamics::relative::LvlhTruth;
use relmo::astro::dynamics::twobody::TwoBody;
use relmo::astro::integrate::Options;
use relmo::astro::modes::cw::CwModes;
use relmo::astro::modes::{FundamentalSolutions, ModeKind, Normalized};
use relmo::astro::{Error, Mat3, Mat6, Result, Vec3, Vec6};

const MU: f64 = EARTH.mu;
const R_CHIEF: f64 = 7000.0;

/// The CW modes of B&S Eq. 15 about a 7000 km circular chief.
fn leo() -> CwModes {
    CwModes::new((MU / R_CHIEF.powi(3)).sqrt(), 0.0).expect("valid mean motion")
}

/// CW modes with their columns scaled by `s` (the constants scale by 1 / s).
struct Scaled {
    inner: CwModes,
    s: Vec6,
}

impl FundamentalSolutions for Scaled {
    fn psi(&self, t: f64) -> Result<Mat6> {
        let mut p = self.inner.psi(t)?;
        for i in 0..6 {
            p.column_mut(i).scale_mut(self.s[i]);
        }
        Ok(p)
    }
    fn epoch(&self) -> f64 {
        0.0
    }
    fn period(&self) -> f64 {
        self.inner.period()
    }
    fn kinds(&self) -> [ModeKind; 6] {
        self.inner.kinds()
    }
    fn names(&self) -> [&'static str; 6] {
        self.inner.names()
    }
    fn frame(&self) -> &'static str {
        "LVLH"
    }
}

/// An initial and a target set of constants (km, km/s of the unnormalised CW modes): a
/// drifting, inclined ellipse to a smaller non-drifting one.
fn example() -> (CwModes, Vec6, Vec6) {
    let cw = leo();
    let n = cw.n;
    let c0 = Vec6::new(1.0, 2e-4, 0.6 * n, -0.3 * n, 0.5 * n, 0.2 * n);
    let c1 = Vec6::new(0.0, 0.0, 0.3 * n, 0.0, 0.0, 0.0);
    (cw, c0, c1)
}

fn example_times(cw: &CwModes, points: usize) -> Vec<f64> {
    grid(0.1 * cw.period(), 1.6 * cw.period(), points).unwrap()
}

#[test]
fn primal_and_dual_optimum_agree_and_the_plan_reaches_the_target() {
    // Tolerances: clarabel's gap tolerance is 1e-10, so 1e-6 (asked) holds with margin;
    // the polished burns reach dc* to round-off (1e-7 asked).
    let (cw, c0, c1) = example();
    let sol =
        plan_impulsive(&cw, &c0, &c1, &ImpulsiveOptions::on(example_times(&cw, 100))).unwrap();
    let j = sol.cost_primal;
    let eta_dc = sol.eta.dot(&(c1 - c0));
    println!(
        "J primal {j:.10e}, dual {:.10e}, eta.dc {eta_dc:.10e}, gap {:.2e}, {} burns, status {}, \
         {} iterations, Eq. 63 residual {:.2e}, vs primal {:.2e}, Eq. 62 angle {:.2e}",
        sol.cost_dual,
        sol.gap,
        sol.plan.count(),
        sol.status,
        sol.iterations,
        sol.eq63_residual,
        sol.eq63_vs_primal,
        sol.direction_error
    );
    assert!(sol.gap < 1e-6, "gap {}", sol.gap);
    assert!(((eta_dc - j) / j).abs() < 1e-6, "Eq. 61 dual objective {eta_dc} vs {j}");
    assert!((sol.plan.total_dv() - j).abs() < 1e-6 * j);
    assert!(sol.plan.target_error() < 1e-7, "target error {}", sol.plan.target_error());
    // The switching function never exceeds 1 (dual feasibility) and is 1 at every burn.
    let smax = sol.switching.iter().copied().fold(0.0, f64::max);
    assert!(smax < 1.0 + 1e-6, "max ||B^T eta|| = {smax}");
    for b in &sol.plan.burns {
        let k = sol.times.iter().position(|&t| t == b.t).unwrap();
        assert!(sol.active.contains(&k), "burn at {} is not an active time", b.t);
    }
    // Eq. 62-63: directions along B^T eta, magnitudes from the linear system.
    assert!(sol.direction_error < 1e-3, "Eq. 62 angle {}", sol.direction_error);
    assert!(sol.eq63_residual < 1e-6, "Eq. 63 residual {}", sol.eq63_residual);
    if sol.active.len() <= 6 {
        assert!(sol.eq63_vs_primal < 1e-4, "Eq. 63 vs primal {}", sol.eq63_vs_primal);
    }
    // Every burn is needed: at most 6 (Ref. 5: N <= n), at least 2.
    assert!((2..=6).contains(&sol.plan.count()), "{} burns", sol.plan.count());
}

#[test]
fn the_optimum_does_not_depend_on_the_scaling_of_the_constants() {
    // Columns of Psi scaled by 1e-6 .. 1e3 (and by Eq. 26's normalisation): the constants
    // change by the inverse factors, the burns and the cost must not. 1e-6 relative (gap).
    let (cw, c0, c1) = example();
    let opts = ImpulsiveOptions::on(example_times(&cw, 100));
    let base = plan_impulsive(&cw, &c0, &c1, &opts).unwrap();
    let s = Vec6::new(1e-6, 1e3, 2.0, 1e-3, 50.0, 1e-5);
    let scaled = Scaled { inner: cw, s };
    let (c0s, c1s) = (c0.component_div(&s), c1.component_div(&s));
    let other = plan_impulsive(&scaled, &c0s, &c1s, &opts).unwrap();
    let norm = Normalized::new(cw).unwrap();
    let (c0n, c1n) = (c0.component_mul(&norm.scale), c1.component_mul(&norm.scale));
    let normed = plan_impulsive(&norm, &c0n, &c1n, &opts).unwrap();
    for sol in [&other, &normed] {
        assert_rel(sol.cost_primal, base.cost_primal, 1e-6);
        assert_eq!(sol.plan.count(), base.plan.count());
        for (a, b) in sol.plan.burns.iter().zip(&base.plan.burns) {
            assert_eq!(a.t, b.t);
            assert!((a.dv - b.dv).norm() < 1e-5 * base.cost_primal);
        }
        assert!(sol.plan.target_error() < 1e-7);
        assert!(sol.gap < 1e-6);
    }
    // The CR3BP magnitude: the same problem with constants ~1e-6 (units scaled by 1e-6).
    let tiny = plan_impulsive(&cw, &(c0 * 1e-6), &(c1 * 1e-6), &opts).unwrap();
    assert_rel(tiny.cost_primal, base.cost_primal * 1e-6, 1e-6);
    assert!(tiny.plan.target_error() < 1e-7);
}

#[test]
fn explicit_times_cap_and_merge() {
    let (cw, c0, c1) = example();
    let base =
        plan_impulsive(&cw, &c0, &c1, &ImpulsiveOptions::on(example_times(&cw, 100))).unwrap();
    // A cap above the largest burn changes nothing; one below it spreads the burns and costs
    // more; a tiny cap is infeasible with a clear error.
    let largest = base.plan.burns.iter().map(|b| b.dv.norm()).fold(0.0, f64::max);
    let mut opts = ImpulsiveOptions::on(example_times(&cw, 100));
    opts.max_dv = Some(1.5 * largest);
    let same = plan_impulsive(&cw, &c0, &c1, &opts).unwrap();
    assert_rel(same.cost_primal, base.cost_primal, 1e-6);
    assert!(same.gap < 1e-6, "gap with an inactive cap {}", same.gap);
    opts.max_dv = Some(0.6 * largest);
    let capped = plan_impulsive(&cw, &c0, &c1, &opts).unwrap();
    assert!(capped.plan.burns.iter().all(|b| b.dv.norm() <= 0.6 * largest * (1.0 + 1e-6)));
    assert!(capped.cost_primal >= base.cost_primal * (1.0 - 1e-9));
    assert!(capped.plan.target_error() < 1e-7);
    assert!(capped.gap < 1e-6, "gap with an active cap {}", capped.gap);
    opts.max_dv = Some(1e-3 * largest);
    match plan_impulsive(&cw, &c0, &c1, &opts) {
        Err(Error::Infeasible { reason, .. }) => assert!(reason.contains("max_dv"), "{reason}"),
        other => panic!("expected Infeasible, got {other:?}"),
    }
    // Too few times, and two times one period apart (rank-deficient: unreachable target).
    assert!(matches!(
        plan_impulsive(&cw, &c0, &c1, &ImpulsiveOptions::on(vec![100.0])),
        Err(Error::InvalidInput { .. })
    ));
    let t = 500.0;
    let pair = ImpulsiveOptions::on(vec![t, t + cw.period()]);
    assert!(matches!(plan_impulsive(&cw, &c0, &c1, &pair), Err(Error::Infeasible { .. })));
    // A fine grid splits burns between neighbours; merging them does not raise the cost by
    // more than merge_tol and keeps the target exact.
    let mut fine = ImpulsiveOptions::on(example_times(&cw, 1000));
    fine.merge = true;
    let merged = plan_impulsive(&cw, &c0, &c1, &fine).unwrap();
    assert!(merged.plan.count() <= merged.grid_plan.count());
    assert!(merged.plan.total_dv() <= merged.cost_primal * (1.0 + 1e-3));
    assert!(merged.plan.target_error() < 1e-7);
    println!(
        "fine grid: {} burns ({:.8e}), merged {} burns ({:.8e}); warnings {:?}",
        merged.grid_plan.count(),
        merged.cost_primal,
        merged.plan.count(),
        merged.plan.total_dv(),
        merged.plan.warnings
    );
    // The continuous optimum is approached from above as the grid is refined.
    assert!(merged.cost_primal <= base.cost_primal * (1.0 + 1e-9));
}

#[test]
fn two_burn_matches_the_cartesian_stm_factorisation() {
    // Classical two-burn: x(t1-) = Psi(t1) c0, Phi(t2, t1) = Psi(t2) Psi(t1)^-1, the first
    // burn from the position block Phi_rv, the second cancels the velocity difference.
    let (cw, c0, c1) = example();
    let (t1, t2) = (0.2 * cw.period(), 0.65 * cw.period());
    let tb = two_burn(&cw, &c0, &c1, t1, t2).unwrap();
    let p1 = cw.psi(t1).unwrap();
    let p2 = cw.psi(t2).unwrap();
    let phi = p2 * p1.try_inverse().unwrap();
    let x1 = p1 * c0;
    let target = p2 * c1;
    let free = phi * x1;
    let phi_rv: Mat3 = phi.fixed_view::<3, 3>(0, 3).into_owned();
    let dv1 = phi_rv.try_inverse().unwrap() * (target.fixed_rows::<3>(0) - free.fixed_rows::<3>(0));
    let mut x1p = x1;
    x1p.fixed_rows_mut::<3>(3).copy_from(&(x1.fixed_rows::<3>(3) + dv1));
    let arrive = phi * x1p;
    let dv2: Vec3 = target.fixed_rows::<3>(3) - arrive.fixed_rows::<3>(3);
    let scale = dv1.norm() + dv2.norm();
    assert!((tb.plan.burns[0].dv - dv1).norm() < 1e-9 * scale);
    assert!((tb.plan.burns[1].dv - dv2).norm() < 1e-9 * scale);
    assert!(tb.plan.target_error() < 1e-9);
    assert!(tb.condition.is_finite() && tb.condition < 1e3, "condition {}", tb.condition);
    assert!(tb.plan.warnings.is_empty(), "{:?}", tb.plan.warnings);
    // Two burns are never cheaper than the optimal multi-burn plan on a grid containing them.
    let times = example_times(&cw, 40);
    let (pairs, best) = two_burn_scan(&cw, &c0, &c1, &times).unwrap();
    assert_eq!(pairs.len(), 40 * 39 / 2);
    let best = best.unwrap();
    let opt = plan_impulsive(&cw, &c0, &c1, &ImpulsiveOptions::on(times)).unwrap();
    assert!(best.total_dv >= opt.cost_primal * (1.0 - 1e-9));
    // One period apart the CW two-burn problem is singular: an error, not a number.
    assert!(matches!(
        two_burn(&cw, &c0, &c1, 300.0, 300.0 + cw.period()),
        Err(Error::Singular { .. })
    ));
}

#[test]
fn the_riccati_solution_is_spd_and_the_closed_loop_converges() {
    // Riccati: K(t) symmetric (1e-12 relative) and positive definite over the interval; the
    // simulated cost equals 1/2 dc0^T K(t0) dc0 (integration tolerance 1e-11 -> 1e-6 asked);
    // with a terminal weight the error decays by orders of magnitude.
    let (cw, c0, c1) = example();
    let period = cw.period();
    let n = cw.n;
    // Weights in the units of c (km and km/s): Q ~ 1 / (scale^2 T), R ~ 1 / (n^2 ... ).
    let cs = Vec6::new(1.0, n, n, n, n, n);
    let q = Mat6::from_diagonal(&cs.map(|x| 1.0 / (x * x * period)));
    let s = Mat6::from_diagonal(&cs.map(|x| 100.0 / (x * x)));
    let r = Mat3::identity() * (1.0 / (n * n * n * n * n * period) * 1e-2);
    let w = LqrWeights { q, r, s };
    let sol = lqr(&cw, &c0, &c1, 0.0, 2.0 * period, &w, 201, None).unwrap();
    for &t in &[0.0, 0.5 * period, 1.9 * period] {
        let k = sol.gain_at(t).unwrap();
        assert!((k - k.transpose()).norm() < 1e-12 * k.norm());
        let lmin = k.symmetric_eigen().eigenvalues.min();
        assert!(lmin > 0.0, "K({t}) has eigenvalue {lmin:e}");
    }
    let dc0 = (c0 - c1).component_div(&cs).norm();
    let dcf = sol.dc.last().unwrap().component_div(&cs).norm();
    println!(
        "LQR: cost {:.6e} = {:.6e} (terminal) + {:.6e} (state) + {:.6e} (control), predicted \
         {:.6e}; dc {dc0:.3e} -> {dcf:.3e}; dv {:.4e} km/s",
        sol.total_cost(),
        sol.terminal_cost,
        sol.state_cost,
        sol.control_cost,
        sol.predicted_cost,
        sol.delta_v
    );
    assert_rel(sol.total_cost(), sol.predicted_cost, 1e-6);
    assert!(dcf < 1e-2 * dc0, "closed loop did not converge: {dc0} -> {dcf}");
    // Bad weights are refused.
    let bad = LqrWeights { r: Mat3::zeros(), ..w };
    assert!(lqr(&cw, &c0, &c1, 0.0, period, &bad, 10, None).is_err());
}

#[test]
fn sampled_data_lqr_tends_to_the_continuous_one() {
    // The held problem (exact for controls constant over each hold) costs at least the
    // continuous optimum and converges to it at second order in the hold: the gap falls by
    // ~4 per halving. Its own simulated cost equals its prediction to round-off.
    let (cw, c0, c1) = example();
    let period = cw.period();
    let n = cw.n;
    let cs = Vec6::new(1.0, n, n, n, n, n);
    let w = LqrWeights {
        q: Mat6::from_diagonal(&cs.map(|x| 1.0 / (x * x * period))),
        s: Mat6::from_diagonal(&cs.map(|x| 100.0 / (x * x))),
        r: Mat3::identity() * (1.0 / (n * n * n * n * n * period) * 1e-2),
    };
    let tf = 2.0 * period;
    let cont = lqr(&cw, &c0, &c1, 0.0, tf, &w, 21, None).unwrap();
    assert!(cont.hold.is_none());
    let mut gaps = vec![];
    for k in [100.0, 200.0, 400.0, 800.0] {
        let sol = lqr(&cw, &c0, &c1, 0.0, tf, &w, 21, Some(period / k)).unwrap();
        let h = sol.hold.unwrap();
        assert!(h <= period / k && h > 0.99 * period / k, "{h}");
        assert_rel(sol.total_cost(), sol.predicted_cost, 1e-12);
        gaps.push((sol.predicted_cost - cont.predicted_cost) / cont.predicted_cost);
        let ddc = (sol.dc[10] - cont.dc[10]).norm() / cont.dc[10].norm();
        println!("hold T/{k}: cost gap {:.3e}, dc(T) differs by {ddc:.2e}", gaps.last().unwrap());
    }
    for pair in gaps.windows(2) {
        assert!(pair[0] > 0.0 && pair[1] > 0.0, "{gaps:?}");
        let ratio = pair[1] / pair[0];
        assert!((0.2..0.3).contains(&ratio), "{gaps:?}");
    }
    assert!(gaps[3] < 1e-4, "{gaps:?}");
}

#[test]
fn burns_applied_in_two_body_dynamics_land_within_the_second_order_bound() {
    // CW modes about a circular two-body chief. The linear model neglects the second-order
    // gravity terms |d2a| <= 3 n^2 rho^2 / r; over tau they grow at most like
    // 3 |d2a| tau^2 / 2 along-track. Bound: 5 (n tau)^2 rho_max^2 / r; and halving the
    // constants must divide the residual by ~4 (second order).
    let (cw, c0, c1) = example();
    let times = example_times(&cw, 100);
    let t_end = 2.0 * cw.period();
    let chief0 = Vec6::new(R_CHIEF, 0.0, 0.0, 0.0, (MU / R_CHIEF).sqrt(), 0.0);
    let opts = Options::with_tol(1e-13, 1e-13);
    let model = LvlhTruth::new(TwoBody::new(MU), chief0, 0.0, t_end, opts).unwrap();
    let samples = grid(0.0, t_end, 400).unwrap();
    let run = |k: f64| -> (f64, f64) {
        let sol = plan_impulsive(&cw, &(c0 * k), &(c1 * k), &ImpulsiveOptions::on(times.clone()))
            .unwrap();
        let applied = sol.plan.apply(&cw, &model, 0.0, t_end, &samples).unwrap();
        let rho = applied.linear.iter().map(|s| s.x.fixed_rows::<3>(0).norm()).fold(0.0, f64::max);
        (applied.max_position_error, rho)
    };
    let (e1, rho1) = run(1.0);
    let (e2, _) = run(0.5);
    let tau = cw.n * t_end;
    let bound = 5.0 * tau * tau * rho1 * rho1 / R_CHIEF;
    println!("nonlinear vs linear: {e1:.3e} km (rho_max {rho1:.2} km, bound {bound:.3e}); half: {e2:.3e}");
    assert!(e1 < bound, "{e1} vs bound {bound}");
    assert!((3.5..4.5).contains(&(e1 / e2)), "not second order: ratio {}", e1 / e2);
}

#[test]
fn plan_history_and_exports() {
    let (cw, c0, c1) = example();
    let sol = plan_impulsive(&cw, &c0, &c1, &ImpulsiveOptions::on(example_times(&cw, 50))).unwrap();
    let plan: &ManeuverPlan = &sol.plan;
    let first = plan.burns[0].t;
    assert_eq!(plan.constants_at(first - 1.0), c0);
    assert_eq!(plan.constants_at(first), c0 + plan.burns[0].dc);
    assert!((plan.constants_at(1e9) - c1).norm() < 1e-9 * (c1 - c0).norm());
    let b = control_matrix(&cw, first).unwrap();
    assert!((b * plan.burns[0].dv - plan.burns[0].dc).norm() < 1e-15);
    let units = relmo::export::Units::KEPLER;
    let csv = relmo::export::plan_csv(plan, &units);
    // One header row with units, one row per burn, no comment lines.
    assert_eq!(csv.lines().count(), plan.count() + 1);
    assert!(csv.starts_with("t_s,dv_x_km_s,dv_y_km_s,dv_z_km_s,dv_km_s,dc1_km,"), "{csv}");
    assert!(!csv.contains('#'), "{csv}");
    let second: Vec<f64> =
        csv.lines().nth(1).unwrap().split(',').map(|c| c.parse().unwrap()).collect();
    assert_eq!(second[0], first);
    assert_eq!(second[1], plan.burns[0].dv[0]);
    let json = relmo::export::plan_json(plan, &units);
    assert_eq!(json["count"], plan.count());
    assert_eq!(json["units"]["dv"], "km/s");
    assert!(plan.table("s", "km/s").to_string().contains("|dv| [km/s]"));
    assert!(plan.to_string().contains("ManeuverPlan"));
}

#[test]
fn the_working_set_method_finds_the_full_optimum() {
    // 1000 candidates: the working-set solve (a few SOCPs on tens of candidates) and the full
    // SOCP (one cone per candidate) agree to the solvers' gap (1e-6 asked); the switching
    // function of the working-set eta is <= 1 on every candidate (dual feasible).
    let (cw, c0, c1) = example();
    let mut opts = ImpulsiveOptions::on(example_times(&cw, 1000));
    let ws = plan_impulsive(&cw, &c0, &c1, &opts).unwrap();
    opts.working_set = false;
    let full = plan_impulsive(&cw, &c0, &c1, &opts).unwrap();
    println!(
        "working set: {:.12e} in {} rounds on {} candidates; full: {:.12e}",
        ws.cost_primal, ws.rounds, ws.working_set, full.cost_primal
    );
    assert_rel(ws.cost_primal, full.cost_primal, 1e-6);
    assert!(ws.working_set < 1000 && full.working_set == 1000);
    assert!(ws.switching.iter().all(|&s| s <= 1.0 + 1e-8));
    assert!(ws.gap < 1e-6 && ws.plan.target_error() < 1e-7);
}

/// The B&S Keplerian example (Section IV.C): Table 1 chief and deputy, normalised spherical
/// modes, target c* = (0, 0, 0, 0, 3.61, 0) km, 100 candidate times on
/// [t0 + 1590.6 s, t0 + 12724.7 s].
mod keplerian {
    use super::*;
    use crate::common::{table1_chief, table1_delta};
    use relmo::astro::elements::oe_diff::deputy_lvlh_at_epoch;
    use relmo::astro::kepler::Elements;
    use relmo::astro::modes::kepler::SphericalModes;

    fn setup() -> (Elements, Normalized<SphericalModes>, Vec6, Vec6, Vec<f64>) {
        let (chief, delta) = (table1_chief(), table1_delta());
        let modes = Normalized::new(SphericalModes::new(&chief, MU, 0.0).unwrap()).unwrap();
        let x0 = deputy_lvlh_at_epoch(&TwoBody::new(MU), &chief, &delta).unwrap();
        let c0 = modes.constants(&x0, 0.0).unwrap();
        let target = Vec6::new(0.0, 0.0, 0.0, 0.0, 3.61, 0.0);
        (chief, modes, c0, target, grid(1590.6, 12724.7, 100).unwrap())
    }

    #[test]
    fn five_burns_for_2_7_mps() {
        // Paper: 5 maneuvers, 2.7 m/s (one printed decimal: |J - 2.7| <= 0.05 m/s).
        let (_, modes, c0, target, times) = setup();
        let sol = plan_impulsive(&modes, &c0, &target, &ImpulsiveOptions::on(times)).unwrap();
        let j = sol.plan.total_dv() * 1e3;
        println!("{}", sol.plan);
        println!(
            "J primal {:.9e} dual {:.9e} gap {:.1e}; active {:?}",
            sol.cost_primal,
            sol.cost_dual,
            sol.gap,
            sol.active.iter().map(|&k| sol.times[k]).collect::<Vec<_>>()
        );
        assert_eq!(sol.plan.count(), 5);
        assert!((j - 2.7).abs() <= 0.05, "total {j} m/s");
        assert!(sol.gap < 1e-6 && sol.plan.target_error() < 1e-7);
    }

    #[test]
    fn the_burns_in_two_body_dynamics_land_within_the_second_order_bound() {
        // Nonlinear two-body truth (DOP853, 1e-13) of the deputy with the 5 burns vs the
        // linear model x = Psi(t) c(t), one period past the last burn. The neglected terms are
        // second order, ~ rho^2 / r, and grow at most linearly in phase over the ~2.6 orbits
        // (along-track drift from the second-order energy error): bound (n tau) rho_max^2 / r_p.
        // Halving c0 and c* must divide the residual by ~4.
        let (chief, modes, c0, target, times) = setup();
        let t_end = 12724.7 + chief.period(MU);
        let model = LvlhTruth::new(
            TwoBody::new(MU),
            chief.to_state(MU),
            0.0,
            t_end,
            Options::with_tol(1e-13, 1e-13),
        )
        .unwrap();
        let samples = grid(0.0, t_end, 600).unwrap();
        let run = |k: f64| {
            let sol = plan_impulsive(
                &modes,
                &(c0 * k),
                &(target * k),
                &ImpulsiveOptions::on(times.clone()),
            )
            .unwrap();
            let a = sol.plan.apply(&modes, &model, 0.0, t_end, &samples).unwrap();
            let rho = a.linear.iter().map(|s| s.x.fixed_rows::<3>(0).norm()).fold(0.0, f64::max);
            (a.residual.fixed_rows::<3>(0).norm(), a.max_position_error, rho)
        };
        let (e1, emax, rho) = run(1.0);
        let (e2, _, _) = run(0.5);
        let rp = chief.a * (1.0 - chief.e);
        let bound = chief.mean_motion(MU) * t_end * rho * rho / rp;
        println!("final position residual {e1:.4e} km (max {emax:.4e}), rho_max {rho:.3} km, bound {bound:.4e}; half {e2:.4e}");
        assert!(emax < bound, "{emax} vs {bound}");
        assert!((3.5..4.5).contains(&(e1 / e2)), "ratio {}", e1 / e2);
    }

    #[test]
    fn the_end_point_two_burn_transfer_is_near_singular() {
        // REPRO.md: the printed 7.0 m/s is not reproducible; end-point burns sit near a
        // singular geometry (warning), and the best grid pair is far cheaper.
        let (_, modes, c0, target, times) = setup();
        let tb = two_burn(&modes, &c0, &target, 1590.6, 12724.7).unwrap();
        println!(
            "end points: {:.4} m/s, condition {:.3e}, sensitivity {:?}; warnings {:?}",
            tb.plan.total_dv() * 1e3,
            tb.condition,
            tb.sensitivity,
            tb.plan.warnings
        );
        assert!(!tb.plan.warnings.is_empty());
        let (_, best) = two_burn_scan(&modes, &c0, &target, &times).unwrap();
        let best = best.unwrap();
        assert!(best.total_dv < tb.plan.total_dv());
        assert!(tb.plan.target_error() < 1e-9);
    }
}
