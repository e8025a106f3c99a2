//! CR3BP periodic orbits, families and Floquet modes (B&S Sections II.C and V, REPRO.md):
//! member selection by period and by modal frequency, Table 2 / Table 4 initial states,
//! closure, P(T) = I, modes against the STM, Lambda against the monodromy, and the same
//! periodic-chief interface on a Keplerian chief.

use crate::common::{dros, earth_moon, l2_north_halos, table1_chief};
use relmo::astro::dynamics::twobody::TwoBody;
use relmo::astro::integrate::{propagate_stm, Options};
use relmo::astro::modes::floquet::{FloquetModes, FloquetOptions};
use relmo::astro::modes::{FundamentalSolutions, ModeKind};
use relmo::astro::monodromy::logm::{matrix_log, LyapunovFloquet};
use relmo::astro::monodromy::{monodromy, NumericalChief, PeriodicChief};
use relmo::astro::periodic::corrector::{correct, Constraint, CorrectorOptions, Unknowns};
use relmo::astro::periodic::families::{Family, FamilyOptions, Selector};
use relmo::astro::periodic::PeriodicOrbit;
use relmo::astro::{Error, Mat6, Vec6};
use std::sync::OnceLock;

/// The stable halo with omega1 = 1.2511 (REPRO.md: T = 9.5044 d).
fn stable_halo() -> &'static PeriodicOrbit {
    static O: OnceLock<PeriodicOrbit> = OnceLock::new();
    O.get_or_init(|| {
        l2_north_halos().select(&Selector::Frequency { value: 1.2511, index: 0 }, None).unwrap()
    })
}

/// The unstable halo with center omega = 0.1288 (REPRO.md: T = 14.6756 d).
fn unstable_halo() -> &'static PeriodicOrbit {
    static O: OnceLock<PeriodicOrbit> = OnceLock::new();
    O.get_or_init(|| {
        l2_north_halos().select(&Selector::Frequency { value: 0.1288, index: 0 }, None).unwrap()
    })
}

fn round(x: f64, digits: i32) -> f64 {
    let s = 10f64.powi(digits);
    (x * s).round() / s
}

#[test]
fn stable_halo_selected_by_omega1_has_the_printed_omega2_and_period() {
    let o = stable_halo();
    let m = FloquetModes::new(o, &FloquetOptions::default()).unwrap();
    let w = m.frequencies();
    assert_eq!(
        m.kinds(),
        [
            ModeKind::Periodic,
            ModeKind::Drift,
            ModeKind::Center,
            ModeKind::Center,
            ModeKind::Center,
            ModeKind::Center
        ]
    );
    // Printed to 4 decimals (omega) and 3 decimals (T in days).
    assert!((w[0] - 1.2511).abs() < 1e-9, "omega1 = {}", w[0]);
    assert_eq!(round(w[1], 4), 0.7604, "omega2 = {}", w[1]);
    assert_eq!(round(o.period_days(), 3), 9.504, "T = {} d", o.period_days());
    assert!(o.state0[2] > 0.0 && o.state0[0] > 1.0, "northern halo at apolune: {:?}", o.state0);
    // At exactly 9.504 d omega1 = 1.2516 (REPRO.md): the printed period is rounded.
    let exact =
        l2_north_halos().select(&Selector::Period(earth_moon().days_to_tu(9.504)), None).unwrap();
    let we = FloquetModes::new(&exact, &FloquetOptions::default()).unwrap().frequencies();
    assert_eq!(round(we[0], 4), 1.2516);
    // The state at exactly 9.504 d (`common::stable_l2_halo`, 15 digits), to the corrector's
    // tolerance.
    let x = Vec6::new(1.070065584137696, 0.0, 0.201560570477268, 0.0, -0.186035812031924, 0.0);
    assert!((exact.state0 - x).amax() < 1e-9, "{:?}", exact.state0 - x);
}

#[test]
fn unstable_halo_selected_by_its_center_frequency_has_one_saddle_pair() {
    let o = unstable_halo();
    let m = FloquetModes::new(o, &FloquetOptions::default()).unwrap();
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
    assert!((m.frequencies()[0] - 0.1288).abs() < 1e-9);
    assert_eq!(round(o.period_days(), 3), 14.676, "T = {} d", o.period_days());
    let (ls, lu) = (m.multipliers[4].re, m.multipliers[5].re);
    assert!(ls < 1.0 && lu > 1.0 && (ls * lu - 1.0).abs() < 1e-6, "saddle {ls} {lu}");
}

/// Half a unit of the last printed digit.
fn assert_printed(label: &str, got: &Vec6, printed: [(f64, i32); 6]) {
    for (i, (p, digits)) in printed.iter().enumerate() {
        let tol = 0.5 * 10f64.powi(-digits) + 1e-12;
        assert!(
            (got[i] - p).abs() <= tol,
            "{label}[{i}]: relmo {} vs printed {p} (tol {tol})",
            got[i]
        );
    }
}

#[test]
fn table2_and_table4_initial_states_at_the_printed_digits() {
    // Table 2: c0 = (0, 0, 0.2, 0.1, 0.08, 0) alpha (v1 = -f/|f| there; c1 = c2 = 0 so the
    // sign does not enter dx0).
    let m2 =
        FloquetModes::new(stable_halo(), &FloquetOptions { v1_sign: -1.0, ..Default::default() })
            .unwrap();
    let dx2 = m2.state(&Vec6::new(0.0, 0.0, 0.2, 0.1, 0.08, 0.0), 0.0).unwrap();
    assert_printed(
        "Table 2 dx0",
        &dx2,
        [(-0.01, 2), (0.309, 3), (-0.005, 3), (0.168, 3), (-0.002, 3), (0.362, 3)],
    );
    // Table 4: c0 = (0.2, 0, ...) alpha with v1 = +f/|f| (the default).
    let m4 = FloquetModes::new(unstable_halo(), &FloquetOptions::default()).unwrap();
    let dx4 = m4.state(&Vec6::new(0.2, 0.0, 0.0, 0.0, 0.0, 0.0), 0.0).unwrap();
    assert_printed(
        "Table 4 dx0",
        &dx4,
        [(0.0, 0), (-0.127, 3), (0.0, 0), (-0.117, 3), (0.0, 0), (-0.1, 1)],
    );
    // And back: the constants of dx0 are c0.
    let c = m2.constants(&dx2, 0.0).unwrap();
    assert!((c - Vec6::new(0.0, 0.0, 0.2, 0.1, 0.08, 0.0)).amax() < 1e-12);
}

#[test]
fn corrected_orbits_close_after_one_period() {
    // Corrector tolerance 1e-11 on the half-period crossing, integration 1e-12.
    for o in [stable_halo(), unstable_halo()] {
        assert!(o.closure < 1e-10, "closure {:e} (T = {} d)", o.closure, o.period_days());
    }
    let e = earth_moon();
    for (name, o) in [
        (
            "southern NRHO 6.1 d",
            l2_north_halos().mirrored().select(&Selector::Period(e.days_to_tu(6.1)), None).unwrap(),
        ),
        (
            "southern halo 14.45 d",
            l2_north_halos()
                .mirrored()
                .select(&Selector::Period(e.days_to_tu(14.45)), None)
                .unwrap(),
        ),
    ] {
        assert!(o.closure < 1e-10, "{name}: closure {:e}", o.closure);
        assert!(o.state0[2] < 0.0, "{name}: southern apolune {:?}", o.state0);
    }
}

#[test]
fn dro_of_4_8_days_starts_between_l1_and_the_moon() {
    let e = earth_moon();
    let o = dros().select(&Selector::Period(e.days_to_tu(4.8)), None).unwrap();
    let l1 = e.dynamics.collinear_point(1).unwrap().x;
    assert!(o.state0[0] > l1 && o.state0[0] < 1.0 - e.mu() && o.state0[4] > 0.0, "{:?}", o.state0);
    assert!(o.closure < 1e-10 && (o.period_days() - 4.8).abs() < 1e-9);
    let lyap = Family::lyapunov(e, 1, &FamilyOptions::default(), |_, _| {}).unwrap();
    assert!(lyap.members.len() > 50);
}

#[test]
fn floquet_transformation_is_identity_after_one_period() {
    for o in [stable_halo(), unstable_halo()] {
        let m = FloquetModes::new(o, &FloquetOptions::default()).unwrap();
        // P(T) = M exp(-Lambda T): exact up to the eigenvector accuracy.
        let pt = m.stm(o.period).unwrap() * (-m.lambda() * o.period).exp();
        let err = (pt - Mat6::identity()).amax();
        assert!(err < 1e-8, "P(T) - I = {err:e}");
        // The P(t) used by the modes, at t0, T and 7T (wrapped), is I.
        for t in [0.0, o.period, 7.0 * o.period] {
            assert!((m.p(t).unwrap() - Mat6::identity()).amax() < 1e-8);
        }
        // Lambda from the Jordan form equals the principal matrix log of M / T.
        let log = matrix_log(&m.monodromy()).unwrap() / o.period;
        let rel = (log - m.lambda()).amax() / m.lambda().amax();
        assert!(rel < 1e-6, "Lambda vs ln(M)/T: {rel:e}");
        // (M - I) v2 = T v1 (B&S Eq. 35 with the T).
        assert!(m.v2_residual < 1e-8, "v2 residual {:e}", m.v2_residual);
    }
}

/// max_i |psi_i(t) - Phi(t, 0) psi_i(0)| / max(|psi_i(t)|, |psi_i(0)|), over t in (0, n T].
fn stm_residual(o: &PeriodicOrbit, n: f64) -> f64 {
    let m = FloquetModes::new(o, &FloquetOptions::default()).unwrap();
    let long =
        propagate_stm(&o.model.dynamics, 0.0, o.state0, n * o.period, &Options::default()).unwrap();
    let psi0 = m.psi(0.0).unwrap();
    let mut worst: f64 = 0.0;
    for k in 1..=48 {
        let t = n * o.period * k as f64 / 48.0;
        let direct = long.stm_at(t).unwrap() * psi0;
        let modal = m.psi(t).unwrap();
        for i in 0..6 {
            let scale = modal.column(i).norm().max(psi0.column(i).norm());
            worst = worst.max((modal.column(i) - direct.column(i)).norm() / scale);
        }
    }
    worst
}

#[test]
fn modes_satisfy_the_stm() {
    // Stable halo: 1e-8 relative over three periods (integration at 1e-12, eigenvectors ~1e-13).
    let s = stm_residual(stable_halo(), 3.0);
    assert!(s < 1e-8, "stable halo: {s:e}");
    // Unstable halo (lambda_u ~ 876): within the first period psi = Phi V holds to 1e-8; over
    // k periods the saddle amplifies the error eps of the computed multipliers and
    // eigenvectors (~1e-13) into the decaying mode like eps lambda_u^k: bound 1e-3 at k = 3
    // (observed ~1e-4).
    let u1 = stm_residual(unstable_halo(), 1.0);
    assert!(u1 < 1e-8, "unstable halo, one period: {u1:e}");
    let u = stm_residual(unstable_halo(), 3.0);
    assert!(u < 1e-3, "unstable halo, three periods: {u:e}");
    eprintln!(
        "psi vs Phi psi0: stable (3 T) {s:.2e}, unstable (T) {u1:.2e}, unstable (3 T) {u:.2e}"
    );
}

#[test]
fn psi_serves_240_orbits_from_one_period() {
    // psi(tau) = P(tau mod T) eta(tau): at tau = 240 T + s the center modes are bounded and
    // equal Phi(s, 0) V exp(L 240 T) (the modal evolution over whole periods).
    let o = stable_halo();
    let m = FloquetModes::new(o, &FloquetOptions::default()).unwrap();
    let s = 0.37 * o.period;
    let t = 240.0 * o.period + s;
    let a = m.psi(t).unwrap();
    let b = m.stm(s).unwrap() * m.basis * m.modal_exp(240.0 * o.period);
    assert!((a - b).amax() < 1e-9 * b.amax());
    assert!(a.column(2).norm() < 10.0 * m.basis.column(2).norm().max(1.0));
}

#[test]
fn keplerian_chief_shares_the_periodic_chief_interface() {
    // Table 1 chief of B&S in the two-body model (inertial frame), propagated numerically.
    let two = TwoBody::earth();
    let el = table1_chief();
    let period = el.period(two.mu);
    let chief = NumericalChief { model: two, x0: el.to_state(two.mu), t0: 0.0, period };
    let mono = monodromy(&chief, &Options::default()).unwrap();
    let m = mono.matrix;
    // M - I is nilpotent (rank one: -f grad(T)^T), so ln(M) = M - I exactly.
    let n = m - Mat6::identity();
    assert!(
        (n * n).amax() < 1e-6 * n.amax() * n.amax().max(1.0),
        "(M - I)^2 = {:e}",
        (n * n).amax()
    );
    let lf = LyapunovFloquet::from_log(mono).unwrap();
    let rel = (lf.lambda - n / period).amax() / (n / period).amax();
    assert!(rel < 1e-7, "ln(M)/T vs (M - I)/T: {rel:e}");
    // P(t) is T-periodic: Phi(t + T) exp(-Lambda (t + T)) = Phi(t) exp(-Lambda t) on a
    // two-period propagation.
    let two_periods =
        propagate_stm(&two, 0.0, chief.state0(), 2.0 * period, &Options::default()).unwrap();
    for k in 0..8 {
        let t = period * k as f64 / 8.0;
        let p1 = two_periods.stm_at(t).unwrap() * (-lf.lambda * t).exp();
        let p2 = two_periods.stm_at(t + period).unwrap() * (-lf.lambda * (t + period)).exp();
        // Relative to the STM's largest entry (dr/dv ~ T): the integration error scale.
        let scale = two_periods.stm_at(t + period).unwrap().amax();
        assert!((p1 - p2).amax() < 1e-9 * scale, "t = {t}: {:e} of {scale:e}", (p1 - p2).amax());
        assert!((lf.p(t + period).unwrap() - p1).amax() < 1e-9 * scale);
    }
    // The CR3BP modes refuse it with a pointer to the log route.
    let e = FloquetModes::new(&chief, &FloquetOptions::default()).unwrap_err();
    assert!(e.to_string().contains("from_log"), "{e}");
}

#[test]
fn non_convergence_names_iterations_and_residual() {
    let e = earth_moon();
    let guess = Unknowns::new(1.07, 0.21, -0.17, 1.1);
    let opts = CorrectorOptions { max_iterations: 2, ..Default::default() };
    let err = correct(&e.dynamics, guess, false, &Constraint::Period(2.1886), &opts).unwrap_err();
    assert!(matches!(err, Error::NoConvergence { iterations: 2, .. }), "{err:?}");
    let text = err.to_string();
    assert!(text.contains("did not converge in 2 iterations, residual"), "{text}");
}

#[test]
fn a_request_outside_the_family_states_the_range() {
    let err = l2_north_halos()
        .select(&Selector::Period(earth_moon().days_to_tu(20.0)), None)
        .unwrap_err()
        .to_string();
    assert!(err.contains("spans periods") && err.contains(" d)"), "{err}");
}

#[test]
fn a_guess_is_corrected_as_given() {
    let x = Vec6::new(1.0701, 0.0, 0.2016, 0.0, -0.18604, 0.0);
    let o = PeriodicOrbit::correct_guess(earth_moon(), &x, 2.1886, &CorrectorOptions::default())
        .unwrap();
    assert!((o.period - 2.1886).abs() < 1e-12 && o.closure < 1e-10);
    assert!((o.state0 - x).amax() < 1e-3);
    let bad = Vec6::new(1.0701, 0.01, 0.2016, 0.0, -0.18604, 0.0);
    assert!(PeriodicOrbit::correct_guess(earth_moon(), &bad, 2.1886, &CorrectorOptions::default())
        .is_err());
}
