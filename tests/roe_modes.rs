//! The ROE modes (the default basis of a Keplerian chief): linearised dynamics (integrated
//! STM), meaning of the columns (finite differences of nonlinear deputies), the Eq. 26
//! normalisation, conditioning over e x f0, the CW limit, the constants of the issue's
//! deputies, and B&S Eq. 30 with J2 over a sun-synchronous day (ROE and CW reference modes).

use relmo::astro::constants::{DAY, EARTH};
use relmo::astro::dynamics::j2::J2Gravity;
use relmo::astro::dynamics::relative::{propagate_lvlh_stm, LvlhTruth};
use relmo::astro::dynamics::twobody::TwoBody;
use relmo::astro::elements::oe_diff::{deputy_lvlh_at_epoch, DeltaElements};
use relmo::astro::integrate::Options;
use relmo::astro::kepler::Elements;
use relmo::astro::modes::cartesian::CartesianModes;
use relmo::astro::modes::conditioning::{
    cancellation_factor, condition_number, scaled_condition_number, Conditioning,
};
use relmo::astro::modes::cw::CwModes;
use relmo::astro::modes::kepler::SphericalModes;
use relmo::astro::modes::osculating::history::{
    history, ConstantsHistory, HistorySpec, ModesFactory,
};
use relmo::astro::modes::osculating::Model;
use relmo::astro::modes::roe::RoeModes;
use relmo::astro::modes::{max_position_norms, FundamentalSolutions, Normalized};
use relmo::astro::{Mat6, Result, Vec6};
use std::f64::consts::PI;

const MU: f64 = EARTH.mu;

/// Elements from degrees.
fn el(a: f64, e: f64, i: f64, raan: f64, argp: f64, f: f64) -> Elements {
    Elements::new(a, e, i.to_radians(), raan.to_radians(), argp.to_radians(), f.to_radians())
        .unwrap()
}

/// Relative error of column j of `a` against `b`, velocities times 1/n (position units).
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

/// Worst column error of Psi(t) against Phi(t, t0) Psi(t0) over 1.5 orbits (60 samples), the
/// LVLH STM integrated at rtol = atol = 1e-13.
fn stm_residual(modes: &dyn FundamentalSolutions, chief: &Elements) -> f64 {
    let n = chief.mean_motion(MU);
    let t_end = 1.5 * modes.period();
    let opts = Options::with_tol(1e-13, 1e-13);
    let stm =
        propagate_lvlh_stm(&TwoBody::new(MU), 0.0, &chief.to_state(MU), t_end, &opts).unwrap();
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
fn modes_solve_the_integrated_stm() {
    // Psi(t) = Phi(t, t0) Psi(t0) over 1.5 orbits, Phi integrated at 1e-13 (two-body), for
    // four epochs and orientations incl. i = 0 and 180 deg. The analytic modes are exact up to
    // round-off, so the residual is the integrator's: below 1e-10 up to e = 0.5. At e = 0.95
    // the integrated STM itself is good to ~1e-8 only (relmo's Cartesian modes, checked the
    // same way, show the same residual), so there the analytic Phi(t, t0) = Psi(t) Psi(t0)^-1
    // is compared with the Cartesian modes' analytic one instead, to 5e-8: the inverses of
    // Psi(t0) (cond ~ 1e7 at periapsis) and the growth of Phi over 1.5 orbits carry round-off
    // of that size (measured 1.2e-8 from periapsis, 1e-11 from apoapsis). The
    // finite-difference test checks e = 0.95 without any inverse.
    let (mut worst, mut worst_analytic): (f64, f64) = (0.0, 0.0);
    for e in [0.0, 1e-6, 1e-3, 0.5, 0.95] {
        for f0 in [0.0, 90.0, 180.0, 237.0] {
            for (i, argp) in [(97.4, 0.0), (0.0, 30.0), (90.0, 270.0), (180.0, 123.0)] {
                let chief = el(6878.0 + 20000.0 * e, e, i, 40.0, argp, f0);
                let m = RoeModes::new(&chief, MU, 0.0).unwrap();
                let r = stm_residual(&m, &chief);
                if e < 0.9 {
                    worst = worst.max(r);
                    assert!(r < 1e-10, "e {e} f0 {f0} i {i}: {r:e}");
                    continue;
                }
                let c = CartesianModes::new(&chief, MU, 0.0).unwrap();
                let rc = stm_residual(&c, &chief);
                assert!(r < 1.5 * rc, "e {e} f0 {f0}: {r:e} vs {rc:e}");
                let n = chief.mean_motion(MU);
                let (ir, ic) = (
                    m.psi(0.0).unwrap().try_inverse().unwrap(),
                    c.psi(0.0).unwrap().try_inverse().unwrap(),
                );
                for s in 1..=30 {
                    let t = 1.5 * m.period() * s as f64 / 30.0;
                    let (pr, pc) = (m.psi(t).unwrap() * ir, c.psi(t).unwrap() * ic);
                    for j in 0..6 {
                        let d = col_err(&pr, &pc, j, n);
                        worst_analytic = worst_analytic.max(d);
                        assert!(d < 5e-8, "e {e} f0 {f0} t {t} column {j}: {d:e}");
                    }
                }
            }
        }
    }
    println!("worst STM residual of the ROE modes for e <= 0.5: {worst:.2e}; e = 0.95 analytic Phi vs Cartesian: {worst_analytic:.2e}");
}

/// The classical differences (da, de, di, draan, dargp, df) whose first-order ROE is `roe`.
fn classical_of_roe(m: &RoeModes, roe: &Vec6) -> DeltaElements {
    let mut r = Mat6::zeros();
    for k in 0..6 {
        let mut d = [0.0; 6];
        d[k] = 1.0;
        let delta = DeltaElements::new(d[0], d[1], d[2], d[3], d[4], d[5]).unwrap();
        r.set_column(k, &m.roe_of_differences(&delta));
    }
    let d = r.lu().solve(roe).unwrap();
    DeltaElements::new(d[0], d[1], d[2], d[3], d[4], d[5]).unwrap()
}

#[test]
fn columns_are_the_derivatives_of_nonlinear_deputies() {
    // Psi(t) e_k = d x_LVLH(t) / d(a alpha_k(t0)): central differences (step h in a alpha) of
    // deputies propagated exactly (Kepler) from chief + the classical differences of +-h e_k.
    // The classical set needs domega = h / (a e), so the truncation error is ~ (h / (a e))^2:
    // e = 0.01 with h = 1 m keeps it ~ 2e-10, round-off ~ 1e-16 a / h ~ 4e-10 (e -> 0 itself is
    // covered by the CW test, where no classical elements are needed). At e = 0.95 (a =
    // 127000 km, periapsis above the Earth) round-off (~ eps r / h, amplified near periapsis)
    // and truncation (large near periapsis) meet at h ~ 100 m, where the error measured
    // against h is smallest: 1.5e-7 worst (at the periapsis after one orbit), so 3e-7 there.
    for (chief, h, tol) in [
        (el(9000.0, 0.3, 51.0, 40.0, 33.0, 140.0), 0.01, 1e-8),
        (el(6878.0, 0.01, 97.4, 0.0, 0.0, 1.0), 1e-3, 1e-8),
        (el(127000.0, 0.95, 63.4, 0.0, 270.0, 3.0), 0.1, 3e-7),
    ] {
        let m = RoeModes::new(&chief, MU, 0.0).unwrap();
        let n = chief.mean_motion(MU);
        let mut worst: f64 = 0.0;
        for k in 0..6 {
            let mut step = Vec6::zeros();
            step[k] = h;
            let deputy = |d: &DeltaElements| d.deputy_of(&chief).unwrap();
            let plus =
                LvlhTruth::kepler(MU, 0.0, &chief, &deputy(&classical_of_roe(&m, &step))).unwrap();
            let minus =
                LvlhTruth::kepler(MU, 0.0, &chief, &deputy(&classical_of_roe(&m, &-step))).unwrap();
            for s in 0..=12 {
                let t = 1.5 * m.period() * s as f64 / 12.0;
                let fd = (plus.relative_at(t).unwrap() - minus.relative_at(t).unwrap()) / (2.0 * h);
                let mut fdm = Mat6::zeros();
                fdm.set_column(k, &fd);
                let err = col_err(&m.psi(t).unwrap(), &fdm, k, n);
                worst = worst.max(err);
                assert!(err < tol, "e {} mode {} t {t}: {err:e}", chief.e, k + 1);
            }
        }
        println!("e = {}: worst finite-difference error {worst:.2e}", chief.e);
    }
}

#[test]
fn fast_normalisation_is_eq26() {
    // The E-sampled maximum (every local maximum refined) against a brute-force maximum over
    // equally spaced times of exactly one orbit: never below it, within 2e-8 above. The brute
    // force's own error is ~ (u' dt)^2: 1e5 samples suffice up to e = 0.7, e = 0.95 (periapsis
    // rate 126 n) needs 1e6.
    let mut worst: f64 = 0.0;
    for e in [0.0, 1e-3, 0.2, 0.7, 0.95] {
        for f0 in [0.0, 45.0, 180.0, 300.0] {
            let chief = el(8600.0, e, 25.0, 0.0, 270.001, f0);
            let m = RoeModes::new(&chief, MU, 0.0).unwrap();
            let fast = m.max_position_norms();
            let samples = if e > 0.9 { 1_000_000 } else { 100_000 };
            let mut dense = Vec6::zeros();
            for k in 0..=samples {
                let p = m.psi(m.period() * k as f64 / samples as f64).unwrap();
                for i in 0..6 {
                    dense[i] = dense[i].max(p.fixed_view::<3, 1>(0, i).norm());
                }
            }
            let d = (fast - dense).component_div(&dense);
            worst = worst.max(d.abs().max());
            assert!(d.min() > -1e-14 && d.max() < 2e-8, "e {e} f0 {f0}: {:?}", d.as_slice());
            // And the normalised modes reach 1 over the orbit (relmo's own search).
            let nm = m.normalized().unwrap();
            let reach = max_position_norms(&nm, 4096).unwrap();
            assert!((reach - Vec6::repeat(1.0)).abs().max() < 1e-7, "{:?}", reach.as_slice());
        }
    }
    println!("fast Eq. 26 scale vs brute force: worst relative difference {worst:.2e}");
}

fn e_grid() -> Vec<f64> {
    let mut es = vec![0.0, 1e-12, 1e-9, 1e-6, 1e-4, 1e-3, 0.003, 0.01, 0.03];
    es.extend((1..=19).map(|k| 0.05 * k as f64));
    es
}

#[test]
fn constants_never_cancel_for_any_e_and_f0() {
    // The cancellation factor kappa (largest |c| / rms position of the relative orbit, unit-free
    // and independent of a) of the normalised ROE modes stays below 50 over e in [0, 0.95],
    // f0 on a 5 deg grid and three argp (measured worst 41 at e = 0.95, near apoapsis). The
    // spherical modes reach 1.7e3 at e = 0.001 (the 100 km constants of a 100 m deputy).
    let (mut worst, mut at) = (0.0, (0.0, 0.0));
    for argp in [0.0, 123.0, 270.001] {
        for &e in &e_grid() {
            for k in 0..72 {
                let f0 = 5.0 * k as f64;
                let chief = el(26600.0, e, 63.4, 0.0, argp, f0);
                let m = RoeModes::new(&chief, MU, 0.0).unwrap().normalized().unwrap();
                let kappa = cancellation_factor(&m, 256).unwrap();
                if kappa > worst {
                    (worst, at) = (kappa, (e, f0));
                }
            }
        }
    }
    println!("worst ROE cancellation factor {worst:.1} at e = {}, f0 = {} deg", at.0, at.1);
    assert!(worst < 50.0, "{worst} at {at:?}");
    let sph = el(26600.0, 0.001, 63.4, 0.0, 0.0, 90.0);
    let s = Normalized::new(SphericalModes::new(&sph, MU, 0.0).unwrap()).unwrap();
    let ks = cancellation_factor(&s, 256).unwrap();
    println!("spherical modes at e = 0.001, f0 = 90 deg: kappa = {ks:.3e}");
    assert!(ks > 1e3);
}

#[test]
fn normalised_psi0_condition_numbers() {
    // cond(Psi(t0)) in relmo's units (km, km/s) of the normalised ROE modes over e x f0 (5 deg)
    // x three argp, for LEO, a = 26600 km and GEO. It is below 1e6 wherever any Eq. 26 basis
    // is: for e <= 0.9 (LEO), 0.65 (26600 km), 0.45 (GEO). Beyond, near periapsis, the figure
    // is set by the units (it scales as 1/n: the CW modes alone have 3.8e5 at GEO) and by the
    // 39:1 radius ratio of e = 0.95, not by the basis: for every e its worst over the epochs
    // stays within 2x of the worst of relmo's best (Cartesian) basis, raw and with the
    // velocity rows over n (measured <= 1.67). The balanced unit-free figure that `modes()`
    // reports stays below 1e6 everywhere (`default_basis_is_well_conditioned_over_e_and_f0`).
    let limits = [(6878.0, 0.9001), (26600.0, 0.6501), (42164.0, 0.4501)];
    for (a, e_max) in limits {
        let mut worst = [(0.0, 0.0, 0.0); 2];
        let mut worst_ratio: f64 = 0.0;
        let mut ratio_at = 0.0;
        for &e in &e_grid() {
            // Worst over the epochs of (raw, unit-free) cond for ROE and Cartesian.
            let (mut roe_w, mut cart_w) = ([0.0f64; 2], [0.0f64; 2]);
            for argp in [0.0, 123.0, 270.001] {
                for k in 0..72 {
                    let f0 = 5.0 * k as f64;
                    let chief = el(a, e, 97.4, 0.0, argp, f0);
                    let m = RoeModes::new(&chief, MU, 0.0).unwrap().normalized().unwrap();
                    let n = m.inner.mean_motion();
                    let p0 = m.psi(0.0).unwrap();
                    let c = condition_number(&p0);
                    let slot = usize::from(e > e_max);
                    if c > worst[slot].0 {
                        worst[slot] = (c, e, f0);
                    }
                    if e >= 1e-6 {
                        let cart = Normalized::new(CartesianModes::new(&chief, MU, 0.0).unwrap())
                            .unwrap()
                            .psi(0.0)
                            .unwrap();
                        roe_w[0] = roe_w[0].max(c);
                        roe_w[1] = roe_w[1].max(scaled_condition_number(&p0, n));
                        cart_w[0] = cart_w[0].max(condition_number(&cart));
                        cart_w[1] = cart_w[1].max(scaled_condition_number(&cart, n));
                    }
                }
            }
            if e >= 1e-6 {
                let r = (roe_w[0] / cart_w[0]).max(roe_w[1] / cart_w[1]);
                if r > worst_ratio {
                    (worst_ratio, ratio_at) = (r, e);
                }
            }
        }
        println!(
            "a = {a}: worst cond {:.3e} (e {}, f0 {}) for e <= {e_max}; {:.3e} (e {}, f0 {}) above; worst-over-epochs ROE / Cartesian <= {worst_ratio:.2} (at e = {ratio_at})",
            worst[0].0, worst[0].1, worst[0].2, worst[1].0, worst[1].1, worst[1].2
        );
        assert!(worst[0].0 < 1e6, "a = {a}: {:?}", worst[0]);
        assert!(worst_ratio < 2.0, "a = {a}: {worst_ratio}");
    }
}

#[test]
fn at_e0_the_modes_are_the_cw_modes() {
    // e = 0: Psi_roe(t) = Psi_cw(t) K with one constant K (1e-12), and K pairs the modes:
    // da <-> drift (K = -3n/2), dlambda <-> along-track offset, (dex, dey) <-> the ellipse pair
    // rotated by u0, (dix, diy) <-> the out-of-plane pair rotated by u0.
    let (u0, a) = (0.7, 7000.0);
    let chief = Elements::new(a, 0.0, 0.9, 0.3, 0.0, u0).unwrap();
    let m = RoeModes::new(&chief, MU, 0.0).unwrap();
    let n = m.mean_motion();
    let cw = CwModes::new(n, 0.0).unwrap();
    let k = cw.psi(0.0).unwrap().lu().solve(&m.psi(0.0).unwrap()).unwrap();
    for s in 0..=30 {
        let t = 1.5 * m.period() * s as f64 / 30.0;
        let (pr, pc) = (m.psi(t).unwrap(), cw.psi(t).unwrap() * k);
        for j in 0..6 {
            assert!(col_err(&pc, &pr, j, n) < 1e-12, "t {t} mode {j}");
        }
    }
    let (s, c) = u0.sin_cos();
    #[rustfmt::skip]
    let expected = Mat6::new(
        0.0,              1.0, 0.0,    0.0,     0.0,         0.0,
        -1.5 * n,         0.0, 0.0,    0.0,     0.0,         0.0,
        0.0,              0.0, n * c,  n * s,   0.0,         0.0,
        0.0,              0.0, n * s,  -n * c,  0.0,         0.0,
        0.0,              0.0, 0.0,    0.0,     0.5 * n * c, 0.5 * n * s,
        0.0,              0.0, 0.0,    0.0,     0.5 * n * s, -0.5 * n * c,
    );
    assert!((k - expected).abs().max() < 1e-12, "K = {k}");
}

#[test]
fn the_modes_tend_to_the_cw_modes_continuously() {
    // The normalised Psi(t) at small e differs from the e = 0 one by O(e): the ratio
    // |dPsi| / e settles to a constant as e falls (tested over one orbit).
    let base = |e: f64| {
        let chief = el(6878.0, e, 97.4, 0.0, 40.0, 0.0);
        RoeModes::new(&chief, MU, 0.0).unwrap().normalized().unwrap()
    };
    let m0 = base(0.0);
    let n = m0.inner.mean_motion();
    let diff = |e: f64| {
        let m = base(e);
        (0..=20)
            .map(|s| {
                let t = m0.period() * s as f64 / 20.0;
                let (a, b) = (m.psi(t).unwrap(), m0.psi(t).unwrap());
                (0..6).map(|j| col_err(&a, &b, j, n)).fold(0.0, f64::max)
            })
            .fold(0.0, f64::max)
    };
    let ratios: Vec<f64> = [1e-2, 1e-4, 1e-6, 1e-8].iter().map(|&e| diff(e) / e).collect();
    println!("|Psi(e) - Psi(0)| / e at e = 1e-2, 1e-4, 1e-6, 1e-8: {ratios:.3?}");
    for w in ratios.windows(2).skip(1) {
        assert!((w[0] / w[1] - 1.0).abs() < 0.05, "{ratios:?}");
    }
    assert!(ratios[3] < 20.0);
}

#[test]
fn the_da_mode_drifts_along_the_dlambda_mode() {
    // Psi(t + T) = Psi(t) except the da column, which moves by -3 pi times the dlambda column
    // (the Jordan chain of B&S Eq. 17 with these modes).
    let chief = el(8600.0, 0.2, 25.0, 0.0, 270.001, 90.0);
    let m = RoeModes::new(&chief, MU, 0.0).unwrap();
    let period = m.period();
    for s in 0..10 {
        let t = period * s as f64 / 10.0;
        let (a, b) = (m.psi(t).unwrap(), m.psi(t + period).unwrap());
        let mut expect = a;
        let shift = a.column(1) * (-3.0 * PI);
        expect.column_mut(0).zip_apply(&shift, |x, d| *x += d);
        assert!((b - expect).abs().max() < 1e-12 * a.abs().max());
    }
}

#[test]
fn hundred_metre_da_deputy_at_e_0_001_and_f0_0() {
    // The deputy: a = 6878 km, e = 0.001, i = 97.4 deg, f0 = 0 (the spherical modes
    // refuse this epoch), da = 100 m. The unnormalised constants are a alpha: (100 m, 0, ...);
    // the normalised drift constant is the drift over one orbit (|psi_da| max = ~3 pi), the
    // other constants vanish (second order). The spherical set at f0 = 90 deg gives +-100 km.
    let chief = el(6878.0, 0.001, 97.4, 0.0, 0.0, 0.0);
    let delta = DeltaElements::new(0.1, 0.0, 0.0, 0.0, 0.0, 0.0).unwrap();
    let x0 = deputy_lvlh_at_epoch(&TwoBody::new(MU), &chief, &delta).unwrap();
    let m = RoeModes::new(&chief, MU, 0.0).unwrap();
    let raw = m.constants(&x0, 0.0).unwrap();
    let nm = m.clone().normalized().unwrap();
    let c = nm.constants(&x0, 0.0).unwrap();
    println!("ROE a*alpha (km): {raw:?}\nnormalised c (km): {c:?}\nscale {:?}", nm.scale);
    // Second-order terms are ~ da^2 / a = 1.5e-6 km.
    assert!((raw[0] - 0.1).abs() < 5e-6 && raw.rows(1, 5).abs().max() < 5e-6, "{raw}");
    // |c_da| = 0.1 km x max_t |psi_da| / a: the drift over one orbit, 0.1 x sqrt(1 + (3 pi)^2)
    // within O(e).
    let drift = 0.1 * (1.0 + 9.0 * PI * PI).sqrt();
    assert!((c[0] - drift).abs() < 0.01 * drift, "{c}");
    assert!(c.rows(1, 5).abs().max() < 1e-5, "{c}");
    assert!(SphericalModes::new(&chief, MU, 0.0).is_err());
    let moved = el(6878.0, 0.001, 97.4, 0.0, 0.0, 90.0);
    let xs = deputy_lvlh_at_epoch(&TwoBody::new(MU), &moved, &delta).unwrap();
    let sph = Normalized::new(SphericalModes::new(&moved, MU, 0.0).unwrap()).unwrap();
    let cs = sph.constants(&xs, 0.0).unwrap();
    let cr = RoeModes::new(&moved, MU, 0.0).unwrap().normalized().unwrap().constants(&xs, 0.0);
    println!("f0 = 90 deg: spherical c = {cs:?}\n              ROE c = {:?}", cr.unwrap());
    assert!(cs.abs().max() > 50.0, "the spherical comparison no longer shows the cancellation");
}

#[test]
fn table1_deputy_constants_are_its_roe() {
    // B&S Table 1: the exact nonlinear deputy's ROE constants equal a alpha of its element
    // differences to first order: the error is second order (it falls ~100x when the
    // differences are 10x smaller).
    let chief = el(8600.0, 0.2, 25.0, 0.0, 270.001, 90.0);
    let m = RoeModes::new(&chief, MU, 0.0).unwrap();
    let err = |s: f64| {
        let delta = DeltaElements::new(
            0.0,
            0.0002 * s,
            0.02f64.to_radians() * s,
            0.0,
            0.0,
            0.003f64.to_radians() * s,
        )
        .unwrap();
        let x0 = deputy_lvlh_at_epoch(&TwoBody::new(MU), &chief, &delta).unwrap();
        let c = m.constants(&x0, 0.0).unwrap();
        let roe = m.roe_of_differences(&delta);
        if s == 1.0 {
            let nc = m.clone().normalized().unwrap().constants(&x0, 0.0).unwrap();
            println!(
                "Table 1 deputy: a*alpha linear {roe:?}\n  constants {c:?}\n  normalised {nc:?}"
            );
        }
        (c - roe).norm() / roe.norm()
    };
    let (e1, e01) = (err(1.0), err(0.1));
    println!("relative first-order error: {e1:.3e} (x1), {e01:.3e} (x0.1)");
    // Relative error linear in the scale = absolute error quadratic: first order is exact.
    assert!(e1 < 1e-3 && (e1 / e01 - 10.0).abs() < 0.5, "{e1:e} {e01:e}");
}

#[test]
fn quasi_nonsingular_map_matches_damicos_definition() {
    // D'Amico: dlambda = dM + domega + cos i dOmega, de = d(e cos w, e sin w), di = (di,
    // sin i dOmega). Our map from the geometric ROE reproduces it; at i = 0 with e > 0 it is
    // refused, at e = 0 it is the identity (the two sets coincide).
    let chief = el(9000.0, 0.3, 51.0, 40.0, 33.0, 140.0);
    let m = RoeModes::new(&chief, MU, 0.0).unwrap();
    let delta = DeltaElements::new(0.01, 1e-4, 2e-4, 3e-4, -2e-4, 1e-4).unwrap();
    let (e, w, i) = (chief.e, chief.argp, chief.i);
    let eta = (1.0 - e * e).sqrt();
    let kappa = 1.0 + e * chief.f.cos();
    let dm = eta.powi(3) / (kappa * kappa) * delta.df
        - eta * chief.f.sin() * (2.0 + e * chief.f.cos()) / (kappa * kappa) * delta.de;
    let a = chief.a;
    let damico = Vec6::new(
        delta.da,
        a * (dm + delta.dargp + i.cos() * delta.draan),
        a * (delta.de * w.cos() - e * w.sin() * delta.dargp),
        a * (delta.de * w.sin() + e * w.cos() * delta.dargp),
        a * delta.di,
        a * i.sin() * delta.draan,
    );
    let ours = m.to_quasi_nonsingular().unwrap() * m.roe_of_differences(&delta);
    assert!((ours - damico).norm() < 1e-15 * a, "{ours} vs {damico}");
    let equatorial = RoeModes::new(&el(9000.0, 0.3, 0.0, 0.0, 33.0, 140.0), MU, 0.0).unwrap();
    assert!(equatorial.to_quasi_nonsingular().is_err());
    let circular = RoeModes::new(&el(9000.0, 0.0, 0.0, 0.0, 0.0, 140.0), MU, 0.0).unwrap();
    assert_eq!(circular.to_quasi_nonsingular().unwrap(), Mat6::identity());
}

#[test]
fn the_modes_do_not_depend_on_i_or_raan() {
    // Two-body LVLH motion is orientation-free: i = 0, 1e-9, 97.4 deg, 180 deg give the same
    // Psi(t) (the pair (dix, diy) is defined about the raan direction at i = 0).
    let at = |i: f64, raan: f64| {
        RoeModes::new(&el(7500.0, 0.4, i, raan, 200.0, 10.0), MU, 0.0).unwrap().psi(1234.5).unwrap()
    };
    let reference = at(97.4, 0.0);
    for (i, raan) in [(0.0, 0.0), (1e-7, 10.0), (90.0, 200.0), (180.0, 5.0)] {
        assert!((at(i, raan) - reference).abs().max() < 1e-12 * reference.abs().max());
    }
}

fn roe_factory(el: &Elements, t0: f64) -> Result<Box<dyn FundamentalSolutions>> {
    Ok(Box::new(RoeModes::new(el, MU, t0)?.normalized()?))
}
fn cartesian_factory(el: &Elements, t0: f64) -> Result<Box<dyn FundamentalSolutions>> {
    Ok(Box::new(Normalized::new(CartesianModes::new(el, MU, t0)?)?))
}
fn spherical_factory(el: &Elements, t0: f64) -> Result<Box<dyn FundamentalSolutions>> {
    Ok(Box::new(Normalized::new(SphericalModes::new(el, MU, t0)?)?))
}
/// CW modes of the chief's mean motion: valid as the reference modes only for an e = 0 chief.
fn cw_factory(el: &Elements, t0: f64) -> Result<Box<dyn FundamentalSolutions>> {
    Ok(Box::new(Normalized::new(CwModes::new(el.mean_motion(MU), t0)?)?))
}

/// The 1 km formation: the CW-style guess (y 1 km, z 0.5 km, xdot 0.5 n km) with the
/// drift constant removed in the ROE modes, as an LVLH state.
fn formation(chief: &Elements) -> Vec6 {
    let m = RoeModes::new(chief, MU, 0.0).unwrap().normalized().unwrap();
    let n = chief.mean_motion(MU);
    let mut c = m.constants(&Vec6::new(0.0, 1.0, 0.5, 0.5 * n, 0.0, 0.0), 0.0).unwrap();
    c[0] = 0.0;
    m.state(&c, 0.0).unwrap()
}

fn day_history(
    chief: &Elements,
    x0: &Vec6,
    factory: &ModesFactory,
    model: Model,
    reinit_every: Option<f64>,
) -> ConstantsHistory {
    let period = chief.period(MU);
    let reinit = match reinit_every {
        Some(k) => {
            (1..).map(|j| j as f64 * k * period).take_while(|t| *t < DAY * (1.0 - 1e-9)).collect()
        }
        None => Vec::new(),
    };
    let tol = if model == Model::Truth { 1e-13 } else { 1e-12 };
    let spec =
        HistorySpec { model, t_end: DAY, points: 1500, reinit, opts: Options::with_tol(tol, tol) };
    history(&J2Gravity::earth(), chief, 0.0, x0, factory, &spec).unwrap()
}

fn max_distance(h: &ConstantsHistory) -> f64 {
    h.states.iter().map(|x| x.fixed_rows::<3>(0).norm()).fold(0.0, f64::max)
}

#[test]
fn sso_day_with_j2_keeps_the_roe_constants_at_the_formation_size() {
    // a = 6878 km, e = 0.001, i = 97.4 deg, f0 = 0 (the default epoch the spherical modes
    // refuse). Over one day with J2 the ROE constants change by less than the relative distance
    // (~1.2 km), in Eq. 30 and in the nonlinear truth, with and without re-initialisation
    // every 3 orbits. The spherical modes (at f0 = 90 deg, where they exist) walk to ~100 km.
    let chief = el(6878.0, 0.001, 97.4, 100.0, 30.0, 0.0);
    let x0 = formation(&chief);
    let mut report = Vec::new();
    for (label, factory, reinit) in [
        ("ROE", &roe_factory as &ModesFactory, None),
        ("ROE reinit 3 orbits", &roe_factory, Some(3.0)),
        ("Cartesian", &cartesian_factory, None),
    ] {
        for model in [Model::Linear, Model::Truth] {
            let h = day_history(&chief, &x0, factory, model, reinit);
            let dc = h.max_abs_change();
            let dist = max_distance(&h);
            report.push(format!(
                "{label:>20} {:>7}: max |dc| = {:.3?} km, max |rho| = {dist:.3} km",
                model.name(),
                dc.as_slice()
            ));
            if label.starts_with("ROE") {
                assert!(dc.max() < dist, "{label} {}: {dc} vs {dist}", model.name());
            }
        }
    }
    let moved = el(6878.0, 0.001, 97.4, 100.0, 30.0, 90.0);
    let xs = formation(&moved);
    let hs = day_history(&moved, &xs, &spherical_factory, Model::Linear, None);
    let hr = day_history(&moved, &xs, &roe_factory, Model::Linear, None);
    report.push(format!(
        "spherical f0 = 90 deg linear: max |dc| = {:.3?} km",
        hs.max_abs_change().as_slice()
    ));
    report.push(format!(
        "      ROE f0 = 90 deg linear: max |dc| = {:.3?} km, max |rho| = {:.3} km",
        hr.max_abs_change().as_slice(),
        max_distance(&hr)
    ));
    println!("{}", report.join("\n"));
    assert!(hs.max_abs_change().max() > 30.0 * hr.max_abs_change().max());
    assert!(SphericalModes::new(&chief, MU, 0.0).is_err());
}

#[test]
fn circular_chief_with_j2_works_with_cw_and_roe_modes() {
    // e = 0 with J2: the CW modes solve the circular reference plant exactly, so Eq. 30 with
    // them is consistent (relmo's script layer refuses this today). The ROE modes at e = 0 are
    // the CW modes up to a constant K, so the two histories must satisfy c_cw = K c_roe at
    // every sample (1e-8 of |c|; the truth model maps the same x, the linear model integrates
    // the same equations in two bases). With re-initialisation (osculating e ~ 1e-3 after J2)
    // only the ROE modes remain exact, and they stay bounded.
    let chief = el(6878.0, 0.0, 97.4, 100.0, 0.0, 0.0);
    let x0 = formation(&chief);
    let roe = RoeModes::new(&chief, MU, 0.0).unwrap().normalized().unwrap();
    let cw = Normalized::new(CwModes::new(chief.mean_motion(MU), 0.0).unwrap()).unwrap();
    let k: Mat6 = cw.psi(0.0).unwrap().lu().solve(&roe.psi(0.0).unwrap()).unwrap();
    for model in [Model::Linear, Model::Truth] {
        let hc = day_history(&chief, &x0, &cw_factory, model, None);
        let hr = day_history(&chief, &x0, &roe_factory, model, None);
        let mut worst: f64 = 0.0;
        for (cc, cr) in hc.constants.iter().zip(&hr.constants) {
            worst = worst.max((cc - k * cr).norm() / cc.norm());
        }
        let hre = day_history(&chief, &x0, &roe_factory, model, Some(3.0));
        println!(
            "{:>6}: CW max |dc| = {:.3?} km; ROE max |dc| = {:.3?} km; c_cw vs K c_roe {worst:.1e}; ROE reinit max |dc| = {:.3?} km; max |rho| {:.3} km",
            model.name(),
            hc.max_abs_change().as_slice(),
            hr.max_abs_change().as_slice(),
            hre.max_abs_change().as_slice(),
            max_distance(&hc)
        );
        assert!(worst < 1e-8, "{worst:e}");
        assert!(hc.max_abs_change().max() < max_distance(&hc));
        assert!(hre.max_abs_change().max() < max_distance(&hre));
    }
}

#[test]
fn default_basis_is_well_conditioned_over_e_and_f0() {
    // The bound cond(Psi(t0)) < 1e6, read unit-free (`Modes.cond_scaled`: the time
    // unit that balances position and velocity rows; the km, km/s figure is ~60 / n even for
    // the CW modes), for the default (ROE, Eq. 26) basis on e in [0, 0.95] x f0 on a 10 deg
    // grid x three argp, LEO to GEO: below 1e6 everywhere (measured 3.3e5 at e = 0.95 at
    // periapsis, the same for every a). With the velocity rows over n instead, the figure passed
    // 1e6 near periapsis for e > 0.9 (8.0e5 at e = 0.9): the local rate there is 125 n. The
    // cancellation factor (`Modes.cancellation`) stays below the warning everywhere.
    let mut worst = (0.0, 0.0, 0.0);
    for a in [6878.0, 26600.0, 42164.0] {
        for &e in &e_grid() {
            for argp in [30.0, 123.0, 270.001] {
                for k in 0..36 {
                    let f0 = 10.0 * k as f64;
                    let chief = el(a, e, 97.4, 0.0, argp, f0);
                    let m = RoeModes::new(&chief, MU, 0.0).unwrap().normalized().unwrap();
                    let c = Conditioning::of(&m).unwrap();
                    assert!(!c.ill_suited(), "a {a} e {e} f0 {f0}: {c:?}");
                    assert!(c.cond_scaled < 1e6, "a {a} e {e} f0 {f0}: {c:?}");
                    if c.cond_scaled > worst.0 {
                        worst = (c.cond_scaled, e, f0);
                    }
                }
            }
        }
    }
    println!("worst unit-free cond: {:.3e} at e = {}, f0 = {}", worst.0, worst.1, worst.2);
    // The figure is not flat: near-circular chiefs are far better conditioned than e = 0.95.
    assert!(worst.0 > 1e5 && worst.1 > 0.9, "{worst:?}");
    // The spherical modes at the chief warn (and would be reported by modes()).
    let sph = el(6878.0, 0.001, 97.4, 0.0, 0.0, 90.0);
    let s = Normalized::new(SphericalModes::new(&sph, MU, 0.0).unwrap()).unwrap();
    assert!(Conditioning::of(&s).unwrap().ill_suited());
}
