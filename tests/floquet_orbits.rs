//! The real Floquet form on corrected CR3BP orbits, against a long STM propagation: the 9:2
//! NRHO (JPL catalogue state: a flip pair, P 2T-periodic), a DRO, Lyapunov orbits (one with a
//! saddle and a flip pair), halos of two systems (B&S's stable Earth-Moon halo, a published
//! unstable one, a Sun-Earth L1 halo); the B&S properties on each; the v2 that the former SVD
//! solve missed.

use relmo::astro::dynamics::cr3bp::Cr3bpModel;
use relmo::astro::integrate::{propagate_stm, Options};
use relmo::astro::modes::floquet::{Block, FloquetModes, FloquetOptions};
use relmo::astro::modes::{FundamentalSolutions, ModeKind, Normalized};
use relmo::astro::monodromy::spectrum::{Configuration, Pair, SIGMA};
use relmo::astro::periodic::corrector::{correct, Constraint, CorrectorOptions, Unknowns};
use relmo::astro::periodic::{EpochRule, OrbitKind, PeriodicOrbit};
use relmo::astro::{Mat6, Vec6};

/// (id, x0, z0, vy0, period TU) with JPL's mu 0.01215058560962404.
const NRHO_JPL_6550: (&str, f64, f64, f64, f64) = (
    "JPL L2S NRHO 6.550 d",
    1.0194950346315226,
    -0.18029589057453502,
    -0.09768627834860942,
    1.4777635110415546,
);
const DRO_29977: (&str, f64, f64, f64, f64) =
    ("JPL DRO peri 29977 km", 0.9109268205488843, 0.0, 0.48739292494611014, 1.0673527928177289);
const LYAP_L1_9: (&str, f64, f64, f64, f64) =
    ("JPL L1 lyapunov #9", 0.8007325761918545, 0.0, 0.35248700747556716, 3.297097386764505);
const LYAP_L2_13: (&str, f64, f64, f64, f64) =
    ("JPL L2 lyapunov #13", 0.9994950073945017, 0.0, 1.4487043957010053, 6.275370831496941);
const HALO_L2N_7: (&str, f64, f64, f64, f64) = (
    "JPL L2N halo #7",
    1.1693640722281695,
    0.0967601517779278,
    -0.19391736078339492,
    3.333623559285899,
);
/// Published stability index (JPL's, (|lambda_max| + 1/|lambda_max|) / 2) where given.
fn jpl_stability(id: &str) -> Option<f64> {
    match id {
        "JPL L1 lyapunov #9" => Some(425.868250560381),
        "JPL L2 lyapunov #13" => Some(51.8820187401216),
        "JPL L2N halo #7" => Some(297.067658194627),
        _ => None,
    }
}

fn jpl() -> Cr3bpModel {
    Cr3bpModel::by_name("earth-moon-jpl").unwrap()
}

/// relmo's corrector on the published state, period held fixed.
fn corrected(row: (&str, f64, f64, f64, f64)) -> PeriodicOrbit {
    let (id, x, z, vy, t) = row;
    let s = Vec6::new(x, 0.0, z, 0.0, vy, 0.0);
    PeriodicOrbit::correct_guess(jpl(), &s, t, &CorrectorOptions::default())
        .unwrap_or_else(|e| panic!("{id}: {e}"))
}

/// The stable L2 northern halo of B&S at exactly 9.504 d (relmo's tests/cr3bp_floquet.rs
/// state, earth-moon units).
fn bs_stable_halo() -> PeriodicOrbit {
    let em = Cr3bpModel::by_name("earth-moon").unwrap();
    let x = Vec6::new(1.070065584137696, 0.0, 0.201560570477268, 0.0, -0.186035812031924, 0.0);
    PeriodicOrbit::correct_guess(em, &x, em.days_to_tu(9.504), &CorrectorOptions::default())
        .unwrap()
}

struct Report {
    /// Psi vs Phi Psi0 per mode, worst over (0, n T] (relative to max(|psi(t)|, |psi(0)|)).
    pub per_mode: [f64; 6],
    /// The worst of err(t) / lambda_max^(t / T): the error per unit of amplification.
    pub eps_eff: f64,
    /// The reference's own error per mode: the same comparison between the long STM at
    /// `tol` and at 10 `tol` (an upper estimate of the error of the one at `tol`).
    pub ref_err: [f64; 6],
    /// Column-wise |(P(t + 2T) - P(t)) v_i| / |P(t) v_i| over t in [0, T] (direct
    /// propagation), per mode.
    pub p_2t: [f64; 6],
    /// The same for P(t + T) - P(t).
    pub p_t: [f64; 6],
}

/// Psi against Phi from one long propagation over n periods at the tolerance `tol`, and P
/// from the same propagation.
fn check(o: &PeriodicOrbit, m: &FloquetModes, n: usize, tol: f64) -> Report {
    let t1 = o.period;
    let io = Options::with_tol(tol, tol);
    let long =
        propagate_stm(&o.model.dynamics, 0.0, o.state0, (n as f64 + 0.01) * t1, &io).unwrap();
    let loose = Options::with_tol(10.0 * tol, 10.0 * tol);
    let long10 =
        propagate_stm(&o.model.dynamics, 0.0, o.state0, (n as f64 + 0.01) * t1, &loose).unwrap();
    let psi0 = m.psi(0.0).unwrap();
    let big = lambda_max(m);
    let mut per_mode = [0.0f64; 6];
    let mut ref_err = [0.0f64; 6];
    let mut eps_eff: f64 = 0.0;
    for k in 1..=24 * n {
        let t = t1 * k as f64 / 24.0;
        let direct = long.stm_at(t).unwrap() * psi0;
        let direct10 = long10.stm_at(t).unwrap() * psi0;
        let modal = m.psi(t).unwrap();
        for i in 0..6 {
            let scale = modal.column(i).norm().max(psi0.column(i).norm());
            let e = (modal.column(i) - direct.column(i)).norm() / scale;
            per_mode[i] = per_mode[i].max(e);
            ref_err[i] = ref_err[i].max((direct10.column(i) - direct.column(i)).norm() / scale);
            eps_eff = eps_eff.max(e / big.powf(t / t1));
        }
    }
    // P(t) V = Phi(t) V exp(-L t) (no V^-1: its condition number is not P's error),
    // relative to the larger of |P(t) v_i| and |Phi(t) v_i| (the drift column cancels its
    // linear growth: Phi(t) v2 - t Phi(t) v1).
    let pv = |t: f64| long.stm_at(t).unwrap() * m.basis * m.modal_exp(-t);
    let ph = |t: f64| long.stm_at(t).unwrap() * m.basis;
    let (mut p_2t, mut p_t) = ([0.0f64; 6], [0.0f64; 6]);
    if n >= 3 {
        for k in 0..=12 {
            let t = t1 * k as f64 / 12.0;
            let (a, b, c) = (pv(t), pv(t + t1), pv(t + 2.0 * t1));
            let g = ph(t + 2.0 * t1);
            for i in 0..6 {
                let s = a.column(i).norm().max(g.column(i).norm());
                p_2t[i] = p_2t[i].max((c.column(i) - a.column(i)).norm() / s);
                p_t[i] = p_t[i].max((b.column(i) - a.column(i)).norm() / s);
            }
        }
    }
    Report { per_mode, eps_eff, ref_err, p_2t, p_t }
}

fn max6(a: &[f64; 6]) -> f64 {
    a.iter().copied().fold(0.0, f64::max)
}

fn fmt6(a: &[f64; 6]) -> Vec<String> {
    a.iter().map(|e| format!("{e:.1e}")).collect()
}

fn names(m: &FloquetModes) -> Vec<&'static str> {
    m.names().to_vec()
}

fn bs_properties(label: &str, m: &FloquetModes) {
    let t1 = m.period();
    let mono = m.monodromy();
    // psi_i(T) = M psi_i(0) for every mode (psi_2: B&S's drift, M v2 = v2 + T v1).
    // The product M v_i itself rounds at eps |M| |v_i| (|M| = 3e6 on an L2 Lyapunov orbit,
    // where a stable column has |M v_s| = 0.01 |v_s|).
    // And the monodromy's own accuracy e_M ~ |M v1 - v1| / |v1| (3e-10 at rtol 1e-12 on the
    // NRHO), which an eigenvalue at a separation s >= sigma from another carries as e_M / s.
    let pt = m.psi(t1).unwrap();
    let mv = mono * m.basis;
    let v1n = m.basis.column(0).norm();
    let m_acc = (mv.column(0) - m.basis.column(0)).norm() / v1n;
    for i in 0..6 {
        let e = (pt.column(i) - mv.column(i)).norm();
        let bound = 1e-10 * mv.column(i).norm()
            + (1e-13 * mono.amax() + 2.0 * m_acc / SIGMA) * m.basis.column(i).norm();
        assert!(e < bound, "{label}: psi_{}(T) vs M psi(0): {e:e} > {bound:e}", i + 1);
    }
    let v1 = m.basis.column(0);
    let e2 = (mv.column(1) - m.basis.column(1) - v1 * t1).norm() / (v1 * t1).norm();
    assert!(e2 < 1e-8, "{label}: M v2 = v2 + T v1: {e2:e}");
    // Constants at the epoch are V^-1 x; the round trip at several times, flips included.
    let x = Vec6::new(2.6e-6, -1.3e-6, 0.7e-6, 1.1e-6, -0.4e-6, 2.0e-6);
    let c0 = m.constants(&x, 0.0).unwrap();
    assert_eq!(c0, m.basis_inverse * x);
    // Psi(t) is invertible to working precision while lambda_max^(2 t / T) < 1e12.
    let big = lambda_max(m);
    for t in [0.0, 0.37 * t1, t1, 1.5 * t1, 2.9 * t1] {
        if big.powf(2.0 * t / t1) > 1e12 {
            continue;
        }
        let c = m.constants(&x, t).unwrap();
        let back = m.state(&c, t).unwrap();
        let e = (back - x).norm() / x.norm();
        assert!(e < 1e-10, "{label}: round trip at t = {t}: {e:e}");
    }
    // The same through B&S's Eq. 26 normalisation.
    let nm = Normalized::new(m.clone()).unwrap();
    let cn = nm.constants(&x, 0.4 * t1).unwrap();
    let e = (nm.state(&cn, 0.4 * t1).unwrap() - x).norm() / x.norm();
    assert!(e < 1e-10, "{label}: normalised round trip {e:e}");
}

fn run(label: &str, o: &PeriodicOrbit, n: usize, tol: f64) -> (FloquetModes, Report) {
    let opts = FloquetOptions { integration: Options::with_tol(tol, tol), ..Default::default() };
    let m = FloquetModes::new(o, &opts).unwrap_or_else(|e| panic!("{label}: {e}"));
    let r = check(o, &m, n, tol);
    eprintln!(
        "{label} (integration {tol:.0e}): T = {:.6} TU ({:.4} d), closure {:.1e}, nu {:?}\n  {:?}\n  names {:?}\n  multipliers {:?}\n  residual {:.1e} (per column {:?}), v2 residual {:.1e}, symplectic defect {:.1e}, cond(V) {:.1e}\n  psi vs Phi psi0 per mode over {n} T: {:?} (eps_eff {:.1e})\n  reference error (tol vs 10 tol)     {:?}\n  P(t+2T)-P(t) {:?}\n  P(t+T)-P(t)  {:?}",
        o.period,
        o.period_days(),
        o.closure,
        m.stability.map(|z| (z.re, z.im)),
        m.configuration,
        names(&m),
        m.eigenvalues(),
        m.residual,
        m.column_residuals.iter().map(|e| format!("{e:.0e}")).collect::<Vec<_>>(),
        m.v2_residual,
        m.symplectic_defect,
        {
            let sv = m.basis.singular_values();
            sv.max() / sv.min()
        },
        fmt6(&r.per_mode),
        r.eps_eff,
        fmt6(&r.ref_err),
        fmt6(&r.p_2t),
        fmt6(&r.p_t),
    );
    assert!(m.residual < 1e-9, "{label}: residual {:e}", m.residual);
    bs_properties(label, &m);
    (m, r)
}

/// The largest multiplier modulus of a set of modes.
fn lambda_max(m: &FloquetModes) -> f64 {
    m.modes.iter().map(|x| x.multiplier.norm()).fold(1.0, f64::max)
}

/// Bound on the Psi vs Phi error of an unstable set of modes over n periods: the decaying
/// columns pick up the integration error (~1e-12 relative per period) along the unstable
/// direction, amplified by lambda_max^k over k periods (relative to max(|psi(t)|, |psi(0)|)).
fn unstable_bound(o: &PeriodicOrbit, m: &FloquetModes, n: usize) -> f64 {
    // eps: the integration (1e-12 per period at most, measured 1e-14) plus the orbit's own
    // closure, which seeds the divergence of the long reference trajectory.
    1e-9 + (1e-12 + 10.0 * o.closure) * lambda_max(m).powi(n as i32)
}

/// Tight integration for the 1e-9 checks: at rtol = atol = 1e-12 the NRHO's one-period STM is
/// itself only good to 3e-10 (its 3,000 km perilune) and a 4-period STM to 4e-9, so the
/// reference would dominate; at 1e-14 both are at 1e-14 (examples/diagnose.rs).
pub const TIGHT: f64 = 1e-14;

#[test]
fn nrho_9_2_has_a_flip_pair_and_2t_periodic_p() {
    let o = corrected(NRHO_JPL_6550);
    assert!(o.closure < 1e-10, "closure {:e}", o.closure);
    let (m, r) = run(NRHO_JPL_6550.0, &o, 4, TIGHT);
    assert!(
        matches!(m.configuration, Configuration::Pairs([Pair::Flip { .. }, Pair::Center { .. }])),
        "{:?}",
        m.configuration
    );
    assert_eq!(
        names(&m),
        [
            "trivial (periodic)",
            "drift",
            "center 1 (cos)",
            "center 1 (sin)",
            "stable (flip)",
            "unstable (flip)"
        ]
    );
    assert_eq!(
        m.kinds(),
        [
            ModeKind::Periodic,
            ModeKind::Drift,
            ModeKind::Center,
            ModeKind::Center,
            ModeKind::Stable,
            ModeKind::Unstable
        ]
    );
    // The -0.5 of the issue (-0.457 at its 6.56 d) and its reciprocal.
    let (ls, lu) = (m.multipliers[4].re, m.multipliers[5].re);
    assert!(ls < 0.0 && lu < -1.0 && (ls * lu - 1.0).abs() < 1e-9, "{ls} {lu}");
    assert!(m.modes[4].flip && m.modes[5].flip && !m.modes[2].flip);
    assert_eq!(m.frequencies().len(), 1);
    assert_eq!(m.p_period(), 2.0 * o.period);
    // Every mode to 1e-9 relative over four periods (the flip pair's |lambda_u| ~ 2 is mild).
    for (i, e) in r.per_mode.iter().enumerate() {
        assert!(*e < 1e-9, "mode {} psi vs Phi {e:e}", i + 1);
    }
    assert!(max6(&r.p_2t) < 1e-9, "P(t + 2T) - P(t) = {:?}", r.p_2t);
    // Not T-periodic on the flip modes (their columns change sign), T-periodic on the rest.
    assert!(r.p_t[4] > 0.1 && r.p_t[5] > 0.1, "{:?}", r.p_t);
    assert!(r.p_t[..4].iter().all(|e| *e < 1e-9), "{:?}", r.p_t);
    // At the default integration (1e-12) the same checks hold to the STM's accuracy (its
    // one-period STM is only good to 3e-10 at the 3,000 km perilune).
    let (_, rd) = run(NRHO_JPL_6550.0, &o, 4, 1e-12);
    assert!(max6(&rd.per_mode) < 1e-7 && max6(&rd.p_2t) < 1e-7, "{:?} {:?}", rd.per_mode, rd.p_2t);
    // The wrapped P: I at t0 + 2T, V K V^-1 != I at t0 + T.
    assert!((m.p(2.0 * o.period).unwrap() - Mat6::identity()).amax() < 1e-9);
    let q = m.basis * Mat6::from_diagonal(&m.signs) * m.basis_inverse;
    assert!((m.p(o.period).unwrap() - q).amax() < 1e-9 * q.amax());
    assert!((q - Mat6::identity()).amax() > 0.1);
}

#[test]
fn dro_has_two_centers_and_t_periodic_p() {
    let o = corrected(DRO_29977);
    let (m, r) = run(DRO_29977.0, &o, 4, TIGHT);
    assert!(matches!(
        m.configuration,
        Configuration::Pairs([Pair::Center { .. }, Pair::Center { .. }])
    ));
    assert!(max6(&r.per_mode) < 1e-9, "{:?}", r.per_mode);
    assert!(max6(&r.p_t) < 1e-9 && max6(&r.p_2t) < 1e-9, "{:?} {:?}", r.p_t, r.p_2t);
    assert_eq!(m.p_period(), o.period);
}

#[test]
fn lyapunov_orbits_two_saddles_and_saddle_with_flip() {
    for row in [LYAP_L1_9, LYAP_L2_13] {
        let o = corrected(row);
        let (m, r) = run(row.0, &o, 3, TIGHT);
        let nu_max = m.stability[0].re.abs();
        let jpl = jpl_stability(row.0).unwrap();
        assert!((nu_max - jpl).abs() < 1e-6 * jpl, "{}: nu {nu_max} vs JPL {jpl}", row.0);
        let bound = unstable_bound(&o, &m, 3);
        for (i, e) in r.per_mode.iter().enumerate() {
            assert!(*e < bound, "{}: mode {} {e:e} > {bound:e}", row.0, i + 1);
        }
        // P over two periods on the columns that do not decay (a decaying column of
        // Phi(t) V exp(-L t) picks up the error along the unstable direction twice:
        // eps lambda^(2 t / T), beyond any check at lambda ~ 100 - 850).
        for i in 0..6 {
            if m.modes[i].kind != ModeKind::Stable {
                assert!(r.p_2t[i] < bound, "{}: P column {} {:e}", row.0, i + 1, r.p_2t[i]);
            }
        }
        if row.0 == LYAP_L2_13.0 {
            assert!(
                matches!(
                    m.configuration,
                    Configuration::Pairs([Pair::Saddle { .. }, Pair::Flip { .. }])
                ),
                "{:?}",
                m.configuration
            );
            assert_eq!(
                names(&m)[2..],
                ["stable 1", "unstable 1", "stable 2 (flip)", "unstable 2 (flip)"]
            );
            assert_eq!(m.p_period(), 2.0 * o.period);
        } else {
            assert_eq!(names(&m)[2..], ["stable 1", "unstable 1", "stable 2", "unstable 2"]);
            assert_eq!(m.p_period(), o.period);
        }
    }
}

#[test]
fn halos_of_two_systems() {
    // B&S's stable Earth-Moon L2 halo: two centers, T-periodic P, no invariant block.
    let o = bs_stable_halo();
    let (m, r) = run("B&S stable halo 9.504 d", &o, 4, TIGHT);
    assert!(max6(&r.per_mode) < 1e-9 && max6(&r.p_t) < 1e-9, "{:?} {:?}", r.per_mode, r.p_t);
    assert_eq!(m.p_period(), o.period);
    assert!(m.blocks.iter().all(|b| !matches!(b, Block::Invariant { .. })));
    // A published unstable Earth-Moon L2 halo: center and saddle, JPL's stability index.
    let o = corrected(HALO_L2N_7);
    let (m, r) = run(HALO_L2N_7.0, &o, 3, TIGHT);
    assert_eq!(names(&m)[2..], ["center 1 (cos)", "center 1 (sin)", "stable", "unstable"]);
    let jpl = jpl_stability(HALO_L2N_7.0).unwrap();
    assert!((m.stability[0].re - jpl).abs() < 1e-6 * jpl);
    let bound = unstable_bound(&o, &m, 3);
    assert!(r.per_mode.iter().all(|e| *e < bound), "{:?} > {bound:e}", r.per_mode);
    for i in 0..6 {
        if m.modes[i].kind != ModeKind::Stable {
            assert!(r.p_2t[i] < bound, "P column {} {:e}", i + 1, r.p_2t[i]);
        }
    }
    // A Sun-Earth L1 halo (z0 = 1e-3 AU, ~150,000 km), from the corrector with z0 held.
    let se = Cr3bpModel::by_name("sun-earth").unwrap();
    let guess = Unknowns::new(0.9886, 1e-3, 0.0089, 1.53);
    let co = CorrectorOptions::default();
    let c = correct(&se.dynamics, guess, false, &Constraint::Z0(1e-3), &co).unwrap();
    let o = PeriodicOrbit::from_correction(
        se,
        OrbitKind::Halo,
        &c,
        EpochRule::AsGiven,
        &co.integration,
    )
    .unwrap();
    let l1 = se.dynamics.collinear_point(1).unwrap().x;
    assert!(o.state0[0] < l1 && o.state0[2] != 0.0 && o.closure < 1e-9, "{:?}", o.state0);
    let (m, r) = run("Sun-Earth L1 halo", &o, 3, TIGHT);
    let bound = unstable_bound(&o, &m, 3);
    assert!(r.per_mode.iter().all(|e| *e < bound), "{:?} > {bound:e}", r.per_mode);
    assert!(m.modes.iter().all(|x| x.kind != ModeKind::Degenerate), "{:?}", m.configuration);
}

#[test]
fn v2_without_the_svd_on_the_dro_where_it_was_missed() {
    // nalgebra 0.35's SVD recomposes M - I of the 7.81 d Earth-Moon DRO to 2e-3
    // (dimforge/nalgebra#1172): the former truncated-SVD v2 missed (M - I) v2 = T v1 by
    // 2.8e-5 here. The bordered solve meets it to the monodromy's accuracy.
    use relmo::astro::periodic::families::{Family, FamilyOptions, Selector};
    let em = Cr3bpModel::by_name("earth-moon").unwrap();
    let fam = Family::dro(em, &FamilyOptions::default(), |_, _| {}).unwrap();
    let t = em.days_to_tu(7.8131);
    // The member re-corrected at exactly this period.
    let orbit = fam.select(&Selector::Period(t), None).unwrap();
    assert!((orbit.period - t).abs() < 1e-9, "{}", em.tu_to_days(orbit.period));
    let m = FloquetModes::new(&orbit, &FloquetOptions::default()).unwrap();
    assert!(m.v2_residual < 1e-10, "{:e}", m.v2_residual);
    // psi_2(T) = M psi_2(0) to the same level.
    let e = (m.psi(orbit.period).unwrap().column(1) - m.monodromy() * m.basis.column(1)).norm();
    assert!(e < 1e-10, "{e:e}");
}
