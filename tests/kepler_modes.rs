//! Keplerian modes (B&S Sec. II.A, IV.A): every mode against the integrated STM, CW modes
//! against the CW equations, the e -> 0 limit, the Table 1 constants, the linearisation error
//! against the nonlinear deputy, and the script errors.

use crate::common::{assert_rel, elements, fig2_chief, table1_chief, table1_delta};
use relmo::astro::constants::EARTH;
use relmo::astro::dynamics::relative::propagate_lvlh_stm;
use relmo::astro::dynamics::twobody::TwoBody;
use relmo::astro::elements::oe_diff::{deputy_lvlh_at_epoch, kepler_truth, DeltaElements};
use relmo::astro::integrate::Options;
use relmo::astro::kepler::Elements;
use relmo::astro::modes::cartesian::CartesianModes;
use relmo::astro::modes::cw::CwModes;
use relmo::astro::modes::kepler::{KeplerRelative, SphericalModes};
use relmo::astro::modes::{FundamentalSolutions, Normalized};
use relmo::astro::{Mat6, Vec6};

const MU: f64 = EARTH.mu;

/// A generic orientation and anomaly.
fn generic() -> Elements {
    elements(9000.0, 0.3, 51.0, 40.0, 33.0, 140.0)
}

/// Relative error of column j of `a` against `b`, velocities scaled by 1/n (same units as
/// positions) so both halves count.
fn col_err(a: &Mat6, b: &Mat6, j: usize, n: f64) -> f64 {
    let scale = |m: &Mat6| {
        let mut v = m.column(j).into_owned();
        for k in 3..6 {
            v[k] /= n;
        }
        v
    };
    let (va, vb) = (scale(a), scale(b));
    (va - vb).norm() / vb.norm()
}

fn stm_residual(modes: &dyn FundamentalSolutions, chief: &Elements) -> f64 {
    let n = chief.mean_motion(MU);
    let t_end = 1.5 * modes.period();
    let stm = propagate_lvlh_stm(
        &TwoBody::new(MU),
        0.0,
        &chief.to_state(MU),
        t_end,
        &Options::with_tol(1e-13, 1e-13),
    )
    .unwrap();
    let psi0 = modes.psi(0.0).unwrap();
    let mut worst: f64 = 0.0;
    for k in 1..=60 {
        let t = t_end * k as f64 / 60.0;
        let psi = modes.psi(t).unwrap();
        let prop = stm.stm_at(t).unwrap() * psi0;
        for j in 0..6 {
            worst = worst.max(col_err(&psi, &prop, j, n));
        }
    }
    worst
}

#[test]
fn modes_satisfy_the_stm() {
    // Tolerance 1e-9 relative: the STM is integrated at 1e-13 over 1.5 orbits; the analytic
    // modes are exact up to round-off.
    for (name, chief) in
        [("table1", table1_chief()), ("fig2", fig2_chief()), ("generic", generic())]
    {
        let s = SphericalModes::new(&chief, MU, 0.0).unwrap();
        let c = CartesianModes::new(&chief, MU, 0.0).unwrap();
        let (rs, rc) = (stm_residual(&s, &chief), stm_residual(&c, &chief));
        println!("{name}: spherical {rs:.2e}, cartesian {rc:.2e}");
        assert!(rs < 1e-9 && rc < 1e-9, "{name}: {rs:e} {rc:e}");
    }
}

#[test]
fn omega_270_exactly_is_regular() {
    // The q1 = 0 singularity of the printed Eq. 20b/20g is not in our partials: omega = 270 deg
    // exactly satisfies the STM and differs from 270.001 deg by O(1.7e-5 rad) (tolerance 1e-4).
    let exact = elements(8600.0, 0.2, 25.0, 0.0, 270.0, 90.0);
    let s = SphericalModes::new(&exact, MU, 0.0).unwrap();
    assert!(stm_residual(&s, &exact) < 1e-9);
    let a = Normalized::new(s).unwrap();
    let b = Normalized::new(SphericalModes::new(&table1_chief(), MU, 0.0).unwrap()).unwrap();
    let n = exact.mean_motion(MU);
    for k in 0..20 {
        let t = a.period() * k as f64 / 20.0;
        let (pa, pb) = (a.psi(t).unwrap(), b.psi(t).unwrap());
        for j in 0..6 {
            let d = col_err(&pa, &pb, j, n);
            assert!(d < 1e-4, "mode {} at t = {t}: {d:e}", j + 1);
        }
    }
}

#[test]
fn cw_modes_satisfy_the_cw_equations() {
    let n = 1.1e-3;
    let cw = CwModes::new(n, 0.0).unwrap();
    // Eq. 16 is the exact inverse of Psi(t0) = Eq. 15 at t0 (round-off).
    let p0 = cw.psi(0.0).unwrap();
    for j in 0..6 {
        let c = cw.constants_at_epoch(&p0.column(j).into_owned());
        assert!((c - Vec6::from_fn(|i, _| f64::from(u8::from(i == j)))).norm() < 1e-12);
    }
    // Position rows differentiate to the velocity rows, and the accelerations (central
    // differences of the velocity rows, step 0.05 s: truncation ~ (n h)^2 / 6 ~ 5e-10 relative)
    // satisfy x'' - 2n y' - 3n^2 x = 0, y'' + 2n x' = 0, z'' + n^2 z = 0.
    let h = 0.05;
    for k in 0..30 {
        let t = 300.0 * k as f64;
        let (m, p, q) = (cw.psi(t).unwrap(), cw.psi(t + h).unwrap(), cw.psi(t - h).unwrap());
        for j in 0..6 {
            let scale = m.column(j).norm().max(1.0);
            let acc: Vec<f64> = (3..6).map(|r| (p[(r, j)] - q[(r, j)]) / (2.0 * h)).collect();
            for r in 0..3 {
                let vel = (p[(r, j)] - q[(r, j)]) / (2.0 * h);
                assert!((vel - m[(r + 3, j)]).abs() < 1e-8 * scale);
            }
            let (x, z, xd, yd) = (m[(0, j)], m[(2, j)], m[(3, j)], m[(4, j)]);
            let e1 = acc[0] - 2.0 * n * yd - 3.0 * n * n * x;
            let e2 = acc[1] + 2.0 * n * xd;
            let e3 = acc[2] + n * n * z;
            for e in [e1, e2, e3] {
                assert!(e.abs() < 1e-9 * n * scale, "mode {} t {t}: {e:e}", j + 1);
            }
        }
    }
    // And they are the circular chief's exact linear motion: the integrated Keplerian LVLH STM
    // of an e = 0 chief maps psi(0) to psi(t) (1e-9 relative, as for the eccentric modes).
    let chief = elements(7000.0, 0.0, 40.0, 10.0, 0.0, 30.0);
    let cw = CwModes::new(chief.mean_motion(MU), 0.0).unwrap();
    let r = stm_residual(&cw, &chief);
    println!("CW vs circular Kepler STM: {r:.2e}");
    assert!(r < 1e-9);
    // The first-order form Psi' = A Psi with the CW plant A, at the mean motion of a 7000 km
    // orbit (central differences, step 1e-2 s: truncation ~1e-4 n^3 ~ 1e-14 in the entries,
    // round-off ~1e-14 / 1e-2), and Eq. 16 as printed against the library's inverse.
    let n = (MU / 7000f64.powi(3)).sqrt();
    let cw = CwModes::new(n, 0.0).unwrap();
    let mut a = Mat6::zeros();
    a.fixed_view_mut::<3, 3>(0, 3).fill_with_identity();
    a[(3, 0)] = 3.0 * n * n;
    a[(3, 4)] = 2.0 * n;
    a[(4, 3)] = -2.0 * n;
    a[(5, 2)] = -n * n;
    for &t in &[0.0, 1234.5, 7000.0] {
        let h = 1e-2;
        let d = (cw.psi(t + h).unwrap() - cw.psi(t - h).unwrap()) / (2.0 * h);
        let err = (d - a * cw.psi(t).unwrap()).abs().max();
        assert!(err < 1e-10, "Psi' - A Psi = {err:e} at t = {t}");
    }
    let x0 = Vec6::new(0.3, -1.2, 0.4, 1e-3, -2e-4, 5e-4);
    let c = cw.constants(&x0, 0.0).unwrap();
    let eq16 = Vec6::new(
        x0[1] - 2.0 / n * x0[3],
        -6.0 * n * x0[0] - 3.0 * x0[4],
        3.0 * n * x0[0] + 2.0 * x0[4],
        x0[3],
        x0[5] / 2.0,
        n / 2.0 * x0[2],
    );
    for k in 0..6 {
        assert_rel(c[k], eq16[k], 1e-12);
    }
}

/// max over t in [0, 1.5 T] of the column error of the spherical modes against the CW modes
/// mapped by the constant K = Psi_cw(0)^-1 Psi_s(0).
fn cw_span_error(e: f64) -> f64 {
    let chief = elements(7000.0, e, 40.0, 10.0, 20.0, 90.0);
    let s = SphericalModes::new(&chief, MU, 0.0).unwrap();
    let cw = CwModes::new(chief.mean_motion(MU), 0.0).unwrap();
    let k = cw.psi(0.0).unwrap().lu().solve(&s.psi(0.0).unwrap()).unwrap();
    let n = chief.mean_motion(MU);
    let mut worst: f64 = 0.0;
    for i in 0..=40 {
        let t = 1.5 * s.period() * i as f64 / 40.0;
        let (ps, pc) = (s.psi(t).unwrap(), cw.psi(t).unwrap() * k);
        for j in 0..6 {
            worst = worst.max(col_err(&pc, &ps, j, n));
        }
    }
    worst
}

#[test]
fn spherical_modes_span_the_cw_space_as_e_goes_to_0() {
    // The spherical modes stay in the span of the CW modes to O(e): the error falls tenfold
    // with e. Measured 2.92e-2 at e = 1e-3 and 2.92e-3 at e = 1e-4; the drift mode dominates
    // (its O(e) rate difference accumulates over n t = 3 pi in 1.5 orbits, ~29 e).
    let (e3, e4) = (cw_span_error(1e-3), cw_span_error(1e-4));
    println!("span error: e = 1e-3: {e3:.2e}, e = 1e-4: {e4:.2e}");
    assert!(e4 < 5e-3 && (e3 / e4 - 10.0).abs() < 1.0, "{e3:e} {e4:e}");
}

#[test]
fn the_jordan_form_of_eq17_holds_with_the_printed_v5() {
    // psi_6(theta) - (theta - theta0) psi_5(theta) is 2 pi-periodic in theta (unnormalised
    // modes with Eq. 23's v5 scale): compare t and t + T (1e-9 relative).
    let s = SphericalModes::new(&table1_chief(), MU, 0.0).unwrap();
    let km = KeplerRelative::new(&table1_chief(), MU, 0.0).unwrap();
    let (th0, period) = (km.argument_of_latitude(0.0).unwrap(), s.period());
    let per = |t: f64| {
        let p = s.psi(t).unwrap();
        let th = km.argument_of_latitude(t).unwrap();
        p.column(5) - p.column(4) * (th - th0)
    };
    for k in 0..10 {
        let t = period * k as f64 / 10.0;
        let (a, b) = (per(t), per(t + period));
        assert!((a - b).norm() < 1e-9 * a.norm(), "{}", (a - b).norm() / a.norm());
    }
}

#[test]
fn normalised_modes_reach_one_over_one_orbit() {
    // Eq. 26: each mode's largest position norm over [t0, t0 + T] is 1 (dense check on 4000
    // points: <= 1 + 1e-9, >= 1 - 1e-5 since the grid may miss the peak by (pi/4000)^2).
    for chief in [table1_chief(), fig2_chief(), generic()] {
        let m = Normalized::new(SphericalModes::new(&chief, MU, 0.0).unwrap()).unwrap();
        let mut best = [0.0f64; 6];
        for k in 0..=4000 {
            let p = m.psi(m.period() * k as f64 / 4000.0).unwrap();
            for (j, b) in best.iter_mut().enumerate() {
                *b = b.max(p.fixed_view::<3, 1>(0, j).norm());
            }
        }
        for b in best {
            assert!((1.0 - 1e-5..=1.0 + 1e-9).contains(&b), "{b}");
        }
    }
}

#[test]
fn fig2_geometry() {
    // B&S Fig. 2 prose: mode 1 is a line in y (x = 0), mode 5 an offset circle whose radius over
    // centre distance is e, and mode 1 spans the same |y| bounds as the circle.
    let e = 0.4;
    let m = Normalized::new(SphericalModes::new(&fig2_chief(), MU, 0.0).unwrap()).unwrap();
    let (mut y1, mut y5, mut x1) = (vec![], vec![], 0.0f64);
    let mut pts5 = vec![];
    for k in 0..=2000 {
        let p = m.psi(m.period() * k as f64 / 2000.0).unwrap();
        x1 = x1.max(p[(0, 0)].abs());
        y1.push(p[(1, 0)].abs());
        y5.push(p[(1, 4)]);
        pts5.push((p[(0, 4)], p[(1, 4)]));
    }
    let range = |v: &[f64]| {
        (v.iter().copied().fold(f64::INFINITY, f64::min), v.iter().copied().fold(0.0, f64::max))
    };
    let (lo1, hi1) = range(&y1);
    let y5a: Vec<f64> = y5.iter().map(|y| y.abs()).collect();
    let (lo5, hi5) = range(&y5a);
    let (centre, radius) = (0.5 * (lo5 + hi5), 0.5 * (hi5 - lo5));
    println!(
        "mode 1 |y| in [{lo1}, {hi1}], circle |y| in [{lo5}, {hi5}], R/d = {}",
        radius / centre
    );
    assert!(x1 < 1e-12);
    // Sampled on 2000 points: the extremes are missed by up to ~1e-6 (tolerance 1e-5).
    assert!((radius / centre - e).abs() < 1e-5);
    assert!((lo1 - lo5).abs() < 1e-5 && (hi1 - hi5).abs() < 1e-5);
    // Every point of mode 5 lies on that circle (centre on the y axis).
    let c = if y5[0] < 0.0 { -centre } else { centre };
    for (x, y) in pts5 {
        // 1e-5: the centre and radius come from the sampled y range (grid of 2000 points).
        assert!(((x * x + (y - c) * (y - c)).sqrt() - radius).abs() < 1e-5);
    }
}

#[test]
fn table1_constants() {
    let chief = table1_chief();
    let modes = Normalized::new(SphericalModes::new(&chief, MU, 0.0).unwrap()).unwrap();
    let x0 = deputy_lvlh_at_epoch(&TwoBody::new(MU), &chief, &table1_delta()).unwrap();
    let c = modes.constants(&x0, 0.0).unwrap();
    // B&S Table 1, to the printed digits (half a unit of the last printed digit).
    let paper =
        [(4.3, 0.05), (0.0, 0.05), (7.07, 0.005), (3.60, 0.005), (3.61, 0.005), (-0.014, 0.0005)];
    println!("c = {:?}", c.as_slice());
    for (k, (p, tol)) in paper.iter().enumerate() {
        assert!((c[k] - p).abs() <= *tol, "c{} = {} vs {p}", k + 1, c[k]);
    }
    // c6 is nonzero only through the nonlinear state: the linear map of the element
    // differences (central differences of the exact map, step h = 1e-2 of the Table 1 delta:
    // the cubic remainder is ~1e-9 km) has c6 = 0 to round-off, while the other constants agree
    // with the nonlinear ones to second order (~1e-3 km).
    let d = table1_delta();
    let scaled = |h: f64| {
        DeltaElements::new(d.da * h, d.de * h, d.di * h, d.draan * h, d.dargp * h, d.df * h)
            .unwrap()
    };
    let h = 1e-2;
    let plus = deputy_lvlh_at_epoch(&TwoBody::new(MU), &chief, &scaled(h)).unwrap();
    let minus = deputy_lvlh_at_epoch(&TwoBody::new(MU), &chief, &scaled(-h)).unwrap();
    let lin = modes.constants(&((plus - minus) / (2.0 * h)), 0.0).unwrap();
    println!("linear c = {:?}", lin.as_slice());
    assert!(lin[5].abs() < 1e-6, "linear c6 = {}", lin[5]);
    assert!(c[5].abs() > 0.01);
    assert!((lin - c).fixed_rows::<5>(0).norm() < 0.05);
}

#[test]
fn psi_c_matches_the_nonlinear_deputy_to_second_order() {
    // x(t) = Psi(t) c from the Table 1 deputy against both orbits propagated exactly (Kepler's
    // equation) over one orbit. The error is the second-order term: quadratic in the
    // separation. Measured: 14.4 m at most over the orbit for a largest separation of 6.5 km
    // (about rho^2 / (3 r_p)); halving the delta elements quarters it (ratio 4.000). Bound
    // asserted: 16 m, and the ratio 4 +- 0.2.
    let chief = table1_chief();
    let modes = Normalized::new(SphericalModes::new(&chief, MU, 0.0).unwrap()).unwrap();
    let err = |h: f64| {
        let d = table1_delta();
        let d =
            DeltaElements::new(d.da * h, d.de * h, d.di * h, d.draan * h, d.dargp * h, d.df * h)
                .unwrap();
        let truth = kepler_truth(MU, &chief, &d).unwrap();
        let c = modes.constants(&truth.relative_at(0.0).unwrap(), 0.0).unwrap();
        let (mut worst, mut sep) = (0.0f64, 0.0f64);
        for k in 0..=500 {
            let t = modes.period() * k as f64 / 500.0;
            let x = truth.relative_at(t).unwrap();
            let lin = modes.state(&c, t).unwrap();
            worst = worst.max((x - lin).fixed_rows::<3>(0).norm());
            sep = sep.max(x.fixed_rows::<3>(0).norm());
        }
        (worst, sep)
    };
    let (e1, s1) = err(1.0);
    let (e2, _) = err(0.5);
    println!(
        "second-order error: {:.2} m over one orbit at {s1:.2} km separation; ratio {:.3}",
        e1 * 1e3,
        e1 / e2
    );
    assert!(e1 < 0.016, "{e1}");
    assert!((e1 / e2 - 4.0).abs() < 0.2);
}

fn script_error(code: &str) -> relmo::script::ScriptError {
    match relmo::script::Relmo::new(relmo::script::Settings::default()).eval(
        "<t>",
        &mut rhai::Scope::new(),
        code,
    ) {
        Ok(v) => panic!("{code} gave {v:?}"),
        Err(e) => e,
    }
}

#[test]
fn bad_modes_input_gives_positioned_actionable_errors() {
    let cases = [
        // e sin f0 = 0: names the fix (move the epoch, epsilon, cartesian).
        ("let c = kepler(#{ a: 8600, e: 0.2, i: deg(25), f: 0 });\nc.modes(\"spherical\")", "epsilon"),
        ("let c = kepler(#{ a: 8600, e: 0.0, i: deg(25) });\nc.modes(\"spherical\")", "modes(\"cw\")"),
        ("let c = kepler(#{ a: 8600, e: 0.2, i: deg(25), f: 1 });\nc.modes(\"sph\")", "known: roe, spherical, cartesian, cw"),
        ("let c = kepler(#{ a: 8600, e: 0.2, i: deg(25), f: 1 });\nc.modes(\"cw\")", "circular chief"),
        ("let c = kepler(#{ a: 8600, e: 0.2, i: deg(25), f: 1 });\nc.modes(\"spherical\", #{ eps: 1 })", "unknown option `eps`"),
    ];
    for (code, needle) in cases {
        let e = script_error(code);
        assert_eq!(e.line, Some(2), "{e}");
        assert!(e.column.is_some(), "{e}");
        assert!(e.message.contains(needle), "{needle} not in: {e}");
    }
    // The epsilon option gives the nearby chief's modes instead of the error.
    let ok = relmo::script::Relmo::new(relmo::script::Settings::default()).eval(
        "<t>",
        &mut rhai::Scope::new(),
        "let c = kepler(#{ a: 8600, e: 0.2, i: deg(25), f: 0 }); c.modes(\"spherical\", #{ epsilon: 1e-6 }).period",
    );
    assert!(ok.is_ok());
}
