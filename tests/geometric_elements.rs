//! Elliott & Bosanac geometric relative elements and single-shooting transfers: round trips,
//! sign checks, element rates along linear quasi-periodic motion, Jacobians, Examples 1 and 2.

use crate::common::{dros, earth_moon, eb_example1, eb_example2, km, l2_south_halos};
use nalgebra::Complex;
use relmo::astro::control::shooting::{self, JacobianMethod, Quantity};
use relmo::astro::dynamics::cr3bp_relative::Cr3bpRelative;
use relmo::astro::elements::geometric::{Axis, ElementSet, GeometricElements, ModeChoice};
use relmo::astro::integrate::Options;
use relmo::astro::periodic::families::Selector;
use relmo::astro::periodic::PeriodicOrbit;
use relmo::astro::{Mat6, Vec6};

// ---------------------------------------------------------------------------------------------
// The example orbits from the periodic-orbit families (`common`, built once per binary).

/// The southern L2 halo of period `days` (epoch at apolune).
fn southern_halo(days: f64) -> PeriodicOrbit {
    l2_south_halos().select(&Selector::Period(earth_moon().days_to_tu(days)), None).unwrap()
}

/// The DRO of period `days` (epoch on the x axis between L1 and the Moon, ydot > 0).
fn dro(days: f64) -> PeriodicOrbit {
    dros().select(&Selector::Period(earth_moon().days_to_tu(days)), None).unwrap()
}

fn elements_of(orbit: &PeriodicOrbit, choice: ModeChoice) -> GeometricElements {
    GeometricElements::new(orbit, choice).unwrap()
}

/// The three example orbits of E&B with their element sets (NRHO 6.1 d, L2 southern halo
/// 14.47 d, DRO 4.77 d with its in-plane mode).
fn orbits() -> Vec<(&'static str, GeometricElements)> {
    vec![
        ("nrho", elements_of(&southern_halo(6.1), ModeChoice::Default)),
        ("halo", elements_of(&southern_halo(14.47), ModeChoice::Default)),
        ("dro", elements_of(&dro(4.77), ModeChoice::InPlane)),
    ]
}

#[test]
fn elements_and_states_round_trip() {
    // Tolerance 2e-12 relative: the maps are a 3x3 solve and a polar change of variables on
    // the same propagated eigenvector both ways, so only round-off remains (1.07e-12 at half
    // a period of the 6.1 d NRHO, where the round-off of the orbit's last digits shows).
    let mut worst = 0.0_f64;
    for (name, ge) in orbits() {
        let t_period = ge.period();
        for (k, frac) in [0.0, 0.13, 0.5, 0.77, 1.0, 1.6, -0.3].iter().enumerate() {
            let t = frac * t_period;
            let s = km(1.0);
            let q = Vec6::new(
                3.0 * s * (1.0 + k as f64),
                -7.0 * s,
                2.0 * s,
                1e-3 * s,
                -4e-3 * s,
                2e-3 * s * k as f64,
            );
            let el = ge.elements(&q, t).unwrap();
            let back = ge.state(&el, t).unwrap();
            let err = (back - q).norm() / q.norm();
            assert!(err < 2e-12, "{name} t = {t}: state round trip {err:e}");
            worst = worst.max(err);
            let el2 = ElementSet {
                h: 0.3 * s,
                eps: 12.0 * s,
                theta: -2.0 + k as f64,
                hdot: 1e-4 * s,
                epsdot: -2e-4 * s,
                thetadot: 0.03,
            };
            let q2 = ge.state(&el2, t).unwrap();
            let back2 = ge.elements(&q2, t).unwrap();
            let theta_err = (back2.theta - el2.theta + std::f64::consts::PI)
                .rem_euclid(2.0 * std::f64::consts::PI)
                - std::f64::consts::PI;
            let mut d = back2.to_vector() - el2.to_vector();
            d[2] = theta_err;
            let scale = Vec6::new(el2.eps, el2.eps, 1.0, el2.eps, el2.eps, 1.0);
            let rel = d.component_div(&scale).amax();
            assert!(rel < 1e-12, "{name} t = {t}: element round trip {rel:e}");
            worst = worst.max(rel);
            let w = ge.nonsingular(&q2, t).unwrap();
            let back3 = ge.state_from_nonsingular(&w, t).unwrap();
            assert!((back3 - q2).norm() / q2.norm() < 1e-12, "{name}: non-singular");
        }
    }
    println!("largest round-trip error {worst:e}");
}

#[test]
fn normalised_eigenvector_satisfies_the_sign_checks() {
    for (name, ge) in orbits() {
        let q = ge.eigenvector0();
        let re = q.map(|z| z.re);
        let im = q.map(|z| z.im);
        let rr = re.fixed_rows::<3>(0).into_owned();
        let ri = im.fixed_rows::<3>(0).into_owned();
        // Eq. 31: unit semi-major position axis; Eq. 27-30: principal axes (Re . Im = 0).
        assert!((rr.norm() - 1.0).abs() < 1e-14, "{name}: |r_r| = {}", rr.norm());
        assert!(re.dot(&im).abs() < 1e-12 * re.norm() * im.norm(), "{name}: not principal");
        assert!(re.norm() >= im.norm(), "{name}: Re is not the semi-major axis");
        // Eigenvector of the LVLH monodromy.
        let m = ge.monodromy().map(|x| Complex::new(x, 0.0));
        let res = (m * q - q * ge.mode().multiplier).norm();
        assert!(res < 1e-8, "{name}: eigen residual {res:e}");
        let n = rr.cross(&ri).normalize();
        let c = ge.sign_checks();
        // First check: n-hat . o_h >= 0 (decided by o_h for all three orbits).
        assert!(n.z > 0.0, "{name}: n . o_h = {}", n.z);
        assert_eq!(c.normal_axis, Axis::CrossTrack);
        // Second check: a . o_theta >= 0, or at round-off the radial component decides.
        match c.semi_major_axis {
            Axis::AlongTrack => assert!(rr.y > 0.0),
            Axis::Radial => {
                assert!(rr.y.abs() < 1e-9 && rr.x > 0.0, "{name}: {rr:?}")
            }
            _ => panic!("{name}: unexpected axis"),
        }
        if name == "nrho" {
            // REPRO.md: at the NRHO apolune a . o_theta is round-off (~1e-11).
            assert!(c.axis_dot_along_track.abs() < 1e-9);
            assert_eq!(c.semi_major_axis, Axis::Radial);
        }
    }
}

#[test]
fn rates_vanish_along_linear_quasi_periodic_motion() {
    // Linear relative dynamics q' = A(target) q (E&B Eq. 19) integrated with the target, from
    // (h 0, eps 10 km, theta 0.4) with zero rates, over two periods (see below for the halo): h and all rates stay at
    // zero and eps, theta constant. Budget 1e-9: h / eps, eps / eps0 - 1 and theta - theta0
    // absolute; the rates h-dot / eps, eps-dot / eps and theta-dot (1/TU) both absolute
    // (reported) and over the local rate scale |rho'| / |rho| (asserted): at the NRHO perilune
    // that scale is ~100 / TU and the integration error of Phi (rtol 1e-13) gives ~1e-9 / TU
    // absolute there.
    for (name, ge) in orbits() {
        let rel = *ge.relative();
        let eps = km(10.0);
        let el0 = ElementSet { eps, theta: 0.4, ..Default::default() };
        let q0 = ge.state(&el0, 0.0).unwrap();
        let target0 = ge.target_at(0.0).unwrap();
        type V12 = nalgebra::SVector<f64, 12>;
        let mut x0 = V12::zeros();
        x0.fixed_rows_mut::<6>(0).copy_from(&target0);
        x0.fixed_rows_mut::<6>(6).copy_from(&q0);
        // The 14.47 d halo is unstable (multiplier ~587): the ~1e-11 error of the computed
        // eigenvector grows along the unstable mode (1.2e-8 after one period, 4e-7 after 1.5):
        // half a period for it, two for the NRHO and the DRO.
        let revs = if name == "halo" { 0.5 } else { 2.0 };
        let t1 = revs * ge.period();
        let rhs = |_t: f64, x: &V12, dx: &mut V12| {
            let tg = x.fixed_rows::<6>(0).into_owned();
            let q = x.fixed_rows::<6>(6).into_owned();
            let a = rel.plant(&tg);
            dx.fixed_rows_mut::<6>(0)
                .copy_from(&relmo::astro::dynamics::Dynamics::derivative(&rel.cr3bp, 0.0, &tg));
            dx.fixed_rows_mut::<6>(6).copy_from(&(a * q));
        };
        let sol =
            relmo::astro::integrate::solve(rhs, 0.0, x0, t1, &Options::with_tol(1e-14, 1e-14))
                .unwrap();
        let (mut worst, mut worst_abs) = (0.0_f64, 0.0_f64);
        for k in 0..=400 {
            let t = t1 * k as f64 / 400.0;
            let q = sol.state_at(t).unwrap().fixed_rows::<6>(6).into_owned();
            let el = ge.elements(&q, t).unwrap();
            let scale = q.fixed_rows::<3>(3).norm() / q.fixed_rows::<3>(0).norm();
            let pos = [el.h / eps, el.eps / eps - 1.0, el.theta - 0.4];
            let rates = [el.hdot / eps, el.epsdot / eps, el.thetadot];
            for d in pos {
                worst = worst.max(d.abs());
                worst_abs = worst_abs.max(d.abs());
            }
            for d in rates {
                worst = worst.max(d.abs() / scale);
                worst_abs = worst_abs.max(d.abs());
            }
        }
        println!("{name}: largest deviation {worst:e} (rates absolute: {worst_abs:e})");
        assert!(worst < 1e-9, "{name}: element deviation {worst:e}");
    }
}

#[test]
fn zero_eps_is_an_error_pointing_to_the_nonsingular_set() {
    let ge = elements_of(&dro(4.77), ModeChoice::InPlane);
    let err = ge.elements(&Vec6::zeros(), 0.3).unwrap_err().to_string();
    assert!(err.contains("non-singular"), "{err}");
    let w = ge.nonsingular(&Vec6::zeros(), 0.3).unwrap();
    assert_eq!(w.to_vector(), Vec6::zeros());
}

#[test]
fn analytic_and_finite_difference_jacobians_agree() {
    // Central differences with a 1e-4 relative step: truncation ~1e-8 of the weakly nonlinear
    // constraints. Smaller steps are limited by round-off: Eq. 16 differences two O(1)
    // gravity terms, so q carries ~1e-16 LU of absolute noise whatever its size (with 1e-6
    // the agreement is ~1e-6). Budget 1e-6 relative (Frobenius).
    let h = southern_halo(14.47);
    let ge = elements_of(&h, ModeChoice::Default);
    let p = eb_example1(h.period);
    for v in [p.guess.clone(), vec![1e-5, -1e-4, 0.02]] {
        let (a, fd) = shooting::jacobians(&ge, &p, &v, 1e-4).unwrap();
        let rel = (&a - &fd).norm() / a.norm();
        println!("ex1 jacobian rel diff {rel:e}");
        assert!(rel < 1e-6, "ex1: {rel:e}\n{a}\n{fd}");
    }
    let d = dro(4.77);
    let ge = elements_of(&d, ModeChoice::InPlane);
    let p = eb_example2(d.period);
    let (a, fd) = shooting::jacobians(&ge, &p, &[1e-6, 2e-4, -3e-5], 1e-4).unwrap();
    let rel = (&a - &fd).norm() / a.norm();
    println!("ex2 jacobian rel diff {rel:e}");
    assert!(rel < 1e-6, "ex2: {rel:e}\n{a}\n{fd}");
}

fn mps(x: f64) -> f64 {
    x * earth_moon().vu() * 1000.0
}

/// Round to the printed digits (m/s, 3 decimals).
fn printed(x: f64) -> f64 {
    (mps(x) * 1000.0).round() / 1000.0
}

#[test]
fn example1_halo_reconfiguration_costs_0_289_mps() {
    // REPRO.md: periods 14.45-14.49 d give all three printed numbers (here 14.49 d gives a total
    // of 0.28841, printed 0.288: the range is 14.45-14.48 d); 14.40 d gives 0.141.
    for days in [14.45, 14.47, 14.48] {
        let h = southern_halo(days);
        let ge = elements_of(&h, ModeChoice::Default);
        for jm in [JacobianMethod::default(), JacobianMethod::Stm] {
            let mut p = eb_example1(h.period);
            p.jacobian = jm;
            let tr = shooting::shoot(&ge, &p).unwrap();
            let (d1, d2) = (tr.plan.burns[0].dv.norm(), tr.plan.burns[1].dv.norm());
            println!(
                "ex1 {days} d {jm:?}: {} + {} = {} m/s, {} updates",
                mps(d1),
                mps(d2),
                mps(tr.total_dv),
                tr.iterations
            );
            assert_eq!(printed(d1), 0.140, "{days} d");
            assert_eq!(printed(d2), 0.149, "{days} d");
            assert_eq!(printed(tr.total_dv), 0.289, "{days} d");
            assert!(tr.history.last().unwrap().norm < 1e-11);
            // Arrival constraints met; after the second burn on the equilibrium set.
            let el = ge.elements(&tr.final_state, p.t0 + p.tof).unwrap();
            assert!((el.eps - km(5.0)).abs() < 1e-11 && el.h.abs() < 1e-11);
            assert!(el.hdot.abs() < 1e-15 && el.epsdot.abs() < 1e-15 && el.thetadot.abs() < 1e-12);
        }
    }
}

#[test]
fn example2_dro_deployment_costs_0_190_mps() {
    // REPRO.md: 4.765-4.775 d give the printed numbers (4.80 d gives 0.188 total).
    for days in [4.765, 4.77, 4.775] {
        let d = dro(days);
        let ge = elements_of(&d, ModeChoice::InPlane);
        for jm in [JacobianMethod::default(), JacobianMethod::Stm] {
            let mut p = eb_example2(d.period);
            p.jacobian = jm;
            let tr = shooting::shoot(&ge, &p).unwrap();
            let (d1, d2) = (tr.plan.burns[0].dv.norm(), tr.plan.burns[1].dv.norm());
            println!(
                "ex2 {days} d {jm:?}: {} + {} = {} m/s, {} updates",
                mps(d1),
                mps(d2),
                mps(tr.total_dv),
                tr.iterations
            );
            assert_eq!(printed(d1), 0.126, "{days} d");
            assert_eq!(printed(d2), 0.064, "{days} d");
            assert_eq!(printed(tr.total_dv), 0.190, "{days} d");
        }
    }
}

#[test]
fn non_convergence_reports_the_history() {
    let h = southern_halo(14.47);
    let ge = elements_of(&h, ModeChoice::Default);
    let th = h.period;
    let mut p = eb_example1(th);
    p.max_iterations = 1;
    let err = shooting::shoot(&ge, &p).unwrap_err();
    assert_eq!(err.history.len(), 2);
    let text = err.to_string();
    assert!(text.contains("did not converge") && text.contains("history"), "{text}");
    // Free position elements are rejected.
    let mut p = eb_example1(th);
    p.free[0] = Quantity::H;
    let text = shooting::shoot(&ge, &p).unwrap_err().to_string();
    assert!(text.contains("position element"), "{text}");
}

#[test]
fn relative_jacobian_matches_finite_differences() {
    let h = southern_halo(14.47).state0;
    let rel = Cr3bpRelative::new(earth_moon().mu()).unwrap();
    let q = Vec6::new(km(20.0), km(-5.0), km(3.0), 1e-4, 2e-4, -1e-4);
    let a = rel.jacobian(&h, &q);
    let mut fd = Mat6::zeros();
    for j in 0..6 {
        let step = 1e-9;
        let mut qp = q;
        let mut qm = q;
        qp[j] += step;
        qm[j] -= step;
        let col =
            (rel.relative_derivative(&h, &qp) - rel.relative_derivative(&h, &qm)) / (2.0 * step);
        fd.set_column(j, &col);
    }
    let rel_err = (a - fd).norm() / a.norm();
    assert!(rel_err < 1e-7, "{rel_err:e}");
}

#[test]
fn mode_choice_and_errors() {
    // The DRO has two oscillatory modes; the out-of-plane one has a degenerate center plane
    // (r_r and r_i both along o_h): a clear error.
    let d = dro(4.77);
    let ge = elements_of(&d, ModeChoice::Default);
    assert_eq!(ge.modes().len(), 2);
    assert!(ge.mode().is_in_plane());
    let err = GeometricElements::new(&d, ModeChoice::OutOfPlane).unwrap_err().to_string();
    assert!(err.contains("collinear"), "{err}");
    // The 14.47 d halo has one oscillatory mode (and an unstable pair).
    let h = southern_halo(14.47);
    let ge = elements_of(&h, ModeChoice::Default);
    assert_eq!(ge.modes().len(), 1);
    let m = ge.mode().multiplier;
    assert!((m.norm() - 1.0).abs() < 1e-9);
    // An orbit without an oscillatory mode: the unstable halo near the bifurcation (14.8 d)
    // has only real non-trivial multipliers? If not, a custom check with a bare monodromy.
    let rel = Cr3bpRelative::new(earth_moon().mu()).unwrap();
    let stm =
        GeometricElements::one_period(&rel, &h.state0, h.period, &Options::default()).unwrap();
    let pairs = vec![(Complex::new(2.0, 0.0), relmo::astro::linalg::CVec6::zeros())];
    let err = GeometricElements::from_eigenpairs(rel, h.period, stm, &pairs, ModeChoice::Default)
        .unwrap_err()
        .to_string();
    assert!(err.contains("no oscillatory mode"), "{err}");
}
