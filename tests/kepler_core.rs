//! Domain core: Keplerian elements, two-body and J2 gravity, LVLH frames, element differences
//! and the linearised LVLH relative dynamics. Every tolerance states its reason.

use crate::common::{fig2_chief, table1_chief, table1_delta};
use relmo::astro::constants::EARTH;
use relmo::astro::dynamics::j2::J2Gravity;
use relmo::astro::dynamics::relative::plant_at;
use relmo::astro::dynamics::twobody::{self, TwoBody};
use relmo::astro::dynamics::Dynamics;
use relmo::astro::dynamics::GravityModel;
use relmo::astro::elements::oe_diff::{
    deputy_lvlh_at_epoch, j2_truth, kepler_truth, DeltaElements,
};
use relmo::astro::frames::lvlh::Lvlh;
use relmo::astro::kepler::{self, Elements};
use relmo::astro::{Error, Mat3, Vec3, Vec6};
use std::f64::consts::PI;

const MU: f64 = EARTH.mu;

fn deg(x: f64) -> f64 {
    x.to_radians()
}

/// The papers' chiefs (B&S Table 1 and Fig. 2) plus generic, near-circular and high-e orbits.
fn chiefs() -> Vec<Elements> {
    vec![
        table1_chief(),
        fig2_chief(),
        Elements::new(7000.0, 0.01, deg(98.0), deg(40.0), deg(10.0), deg(200.0)).unwrap(),
        Elements::new(26000.0, 0.7, deg(63.4), deg(300.0), deg(270.0), deg(350.0)).unwrap(),
        Elements::new(42164.0, 0.05, deg(170.0), deg(120.0), deg(45.0), deg(3.0)).unwrap(),
    ]
}

fn rel(a: &Vec6, b: &Vec6) -> f64 {
    (a - b).norm() / b.norm()
}

fn ang_diff(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(2.0 * PI);
    d.min(2.0 * PI - d)
}

// ---------------------------------------------------------------- elements

#[test]
fn elements_state_round_trip() {
    // Tolerance 1e-13 relative on the state and 1e-11 on angles: a few round-offs of the
    // rotation and of atan2 at |r| ~ 1e4 km.
    for el in chiefs() {
        let x = el.to_state(MU);
        let back = Elements::from_state(MU, &x).unwrap();
        assert!((back.a - el.a).abs() / el.a < 1e-13, "a {} vs {}", back.a, el.a);
        assert!((back.e - el.e).abs() < 1e-13);
        assert!((back.i - el.i).abs() < 1e-12);
        assert!(ang_diff(back.raan, el.raan) < 1e-11);
        assert!(ang_diff(back.argp, el.argp) < 1e-11);
        assert!(ang_diff(back.f, el.f) < 1e-11);
        let x2 = back.to_state(MU);
        assert!(rel(&x2, &x) < 1e-13, "state round trip {}", rel(&x2, &x));
    }
}

#[test]
fn circular_and_equatorial_conventions_reproduce_the_state() {
    // Singular element sets: the documented conventions must give back the same state (1e-13).
    let cases = [
        Elements::new(7000.0, 0.0, deg(30.0), deg(50.0), 0.0, deg(80.0)).unwrap(),
        Elements::new(7000.0, 0.1, 0.0, 0.0, deg(30.0), deg(80.0)).unwrap(),
        Elements::new(7000.0, 0.0, 0.0, 0.0, 0.0, deg(123.0)).unwrap(),
        Elements::new(7000.0, 0.1, PI, 0.0, deg(30.0), deg(80.0)).unwrap(),
    ];
    for el in cases {
        let x = el.to_state(MU);
        let back = Elements::from_state(MU, &x).unwrap();
        assert!(rel(&back.to_state(MU), &x) < 1e-13, "{el:?} -> {back:?}");
    }
    let circ = Elements::from_state(MU, &cases[0].to_state(MU)).unwrap();
    assert_eq!((circ.e, circ.argp), (0.0, 0.0));
    assert!(ang_diff(circ.f, deg(80.0)) < 1e-12, "circular: f is the argument of latitude");
    let eq = Elements::from_state(MU, &cases[1].to_state(MU)).unwrap();
    assert_eq!((eq.i, eq.raan), (0.0, 0.0));
}

#[test]
fn derived_quantities() {
    let el = table1_chief();
    // Period of a = 8600 km about the Earth: 2 pi sqrt(a^3/mu) = 7936.5... s (exact formula).
    let t = 2.0 * PI * (8600.0f64.powi(3) / MU).sqrt();
    assert!((el.period(MU) - t).abs() < 1e-9);
    assert!((el.semi_latus_rectum() - 8600.0 * 0.96).abs() < 1e-12);
    assert!((el.argument_of_latitude() - deg(360.001)).abs() < 1e-12);
    let x = el.to_state(MU);
    let r = Vec3::new(x[0], x[1], x[2]);
    let v = Vec3::new(x[3], x[4], x[5]);
    assert!((r.norm() - el.radius()).abs() < 1e-9);
    assert!((r.cross(&v).norm() - el.angular_momentum(MU)).abs() < 1e-9);
}

#[test]
fn bad_elements_give_specific_errors() {
    let msg = |r: Result<Elements, Error>| match r {
        Err(e) => e.to_string(),
        Ok(el) => panic!("accepted {el:?}"),
    };
    let m = msg(Elements::new(8600.0, 1.2, 0.1, 0.0, 0.0, 0.0));
    assert!(
        m.contains(
            "eccentricity e = 1.2 must satisfy 0 <= e < 1 (relmo handles closed orbits only)"
        ),
        "{m}"
    );
    assert!(msg(Elements::new(8600.0, 1.0, 0.1, 0.0, 0.0, 0.0)).contains("e = 1 must"));
    assert!(msg(Elements::new(8600.0, -0.1, 0.1, 0.0, 0.0, 0.0)).contains("e = -0.1 must"));
    assert!(msg(Elements::new(0.0, 0.1, 0.1, 0.0, 0.0, 0.0)).contains("a = 0 km must be positive"));
    assert!(msg(Elements::new(-5.0, 0.1, 0.1, 0.0, 0.0, 0.0)).contains("a = -5 km"));
    assert!(msg(Elements::new(8600.0, 0.1, 4.0, 0.0, 0.0, 0.0)).contains("inclination i = 4 rad"));
    assert!(msg(Elements::new(8600.0, 0.1, -0.1, 0.0, 0.0, 0.0)).contains("0 <= i <= pi"));
    let nan = msg(Elements::new(8600.0, 0.1, 0.1, f64::NAN, 0.0, 0.0));
    assert!(nan.contains("right ascension") && nan.contains("NaN is not a finite number"), "{nan}");
    assert!(msg(Elements::new(f64::INFINITY, 0.1, 0.1, 0.0, 0.0, 0.0)).contains("inf is not"));
    assert!(matches!(
        Elements::new(8600.0, 0.1, 0.1, 0.0, 0.0, f64::NAN),
        Err(Error::InvalidInput { name: "true anomaly", .. })
    ));
    // A hyperbolic state.
    let x = Vec6::new(7000.0, 0.0, 0.0, 0.0, 12.0, 0.0);
    let m = msg(Elements::from_state(MU, &x));
    assert!(m.contains("must satisfy 0 <= e < 1 (relmo handles closed orbits only)"), "{m}");
    // Rectilinear motion.
    let x = Vec6::new(7000.0, 0.0, 0.0, 1.0, 0.0, 0.0);
    assert!(matches!(Elements::from_state(MU, &x), Err(Error::Singular { .. })));
    // A deputy with negative eccentricity from element differences.
    let circ = Elements::new(7000.0, 0.0, 0.5, 0.0, 0.0, 0.0).unwrap();
    let d = DeltaElements { de: -1e-4, ..Default::default() };
    assert!(msg(d.deputy_of(&circ)).contains("e = -0.0001"));
    assert!(DeltaElements::new(0.0, f64::NAN, 0.0, 0.0, 0.0, 0.0).is_err());
}

#[test]
fn anomaly_conversions_and_kepler_solver() {
    // Kepler's equation residual to 1e-14 (round-off of E - e sin E with |E| <= ~20 rad) for
    // e up to 0.999, including near periapsis where 1 - e cos E is tiny.
    for &e in &[0.0, 0.1, 0.5, 0.9, 0.99, 0.999] {
        for k in -200..=200 {
            let m = k as f64 * 0.0917 + 1e-9 * k as f64;
            let ecc = kepler::solve_kepler(m, e).unwrap();
            let res = (ecc - e * ecc.sin() - m).abs();
            assert!(res < 1e-14 * (1.0 + m.abs()), "e {e} M {m} residual {res}");
            let f = kepler::eccentric_to_true(ecc, e);
            // Unwrapped: the revolution count is kept.
            assert!((kepler::true_to_eccentric(f, e) - ecc).abs() < 1e-11, "e {e} M {m}");
            assert!((kepler::true_to_mean(f, e) - m).abs() < 1e-11 * (1.0 + m.abs()));
            assert!((f - m).abs() < PI, "f and M stay on the same revolution");
        }
    }
    assert!(kepler::solve_kepler(1.0, 1.0).is_err());
    assert!(kepler::solve_kepler(f64::NAN, 0.5).is_err());
}

#[test]
fn analytic_propagation_over_one_period_returns() {
    // After exactly one period the state repeats (1e-12 relative: Kepler solve + rotations)
    // and f advanced by exactly 2 pi (unwrapped).
    for el in chiefs() {
        let t = el.period(MU);
        let p = el.propagate(MU, 3.0 * t).unwrap();
        assert!((p.f - el.f - 6.0 * PI).abs() < 1e-10, "{} vs {}", p.f, el.f);
        assert!(rel(&p.to_state(MU), &el.to_state(MU)) < 1e-12);
        let back = el.propagate(MU, 0.37 * t).unwrap().propagate(MU, -0.37 * t).unwrap();
        assert!((back.f - el.f).abs() < 1e-11);
    }
}

// ---------------------------------------------------------------- gravity

fn fd_gradient(model: &dyn GravityModel, r: &Vec3, h: f64) -> Mat3 {
    let mut g = Mat3::zeros();
    for k in 0..3 {
        let mut dp = *r;
        let mut dm = *r;
        dp[k] += h;
        dm[k] -= h;
        let col = (model.acceleration(&dp) - model.acceleration(&dm)) / (2.0 * h);
        g.set_column(k, &col);
    }
    g
}

#[test]
fn gravity_gradients_match_finite_differences() {
    // Central differences with h = 1e-2 km at r ~ 7000-9000 km: truncation ~ (h/r)^2 ~ 1e-12
    // relative, round-off ~ eps |a| / (h |G|) ~ 1e-12; tolerance 1e-8 relative to |G|.
    let j2 = J2Gravity::earth();
    let tilted =
        J2Gravity::new(EARTH.mu, EARTH.radius, EARTH.j2, Vec3::new(0.3, -0.2, 1.0)).unwrap();
    let tb = TwoBody::earth();
    for el in chiefs() {
        let x = el.to_state(MU);
        let r = Vec3::new(x[0], x[1], x[2]);
        for model in [&j2 as &dyn GravityModel, &tilted, &tb] {
            let g = model.gradient(&r);
            let fd = fd_gradient(model, &r, 1e-2);
            let err = (g - fd).norm() / g.norm();
            assert!(err < 1e-8, "gradient error {err}");
            assert!((g - g.transpose()).norm() < 1e-15 * g.norm() * 10.0, "symmetric");
        }
        // The J2 part alone (printed Eq. 65) against differences of the J2 part of Eq. 64.
        let h = 1e-2;
        let mut fd = Mat3::zeros();
        for k in 0..3 {
            let (mut dp, mut dm) = (r, r);
            dp[k] += h;
            dm[k] -= h;
            fd.set_column(k, &((j2.j2_acceleration(&dp) - j2.j2_acceleration(&dm)) / (2.0 * h)));
        }
        let gj = j2.j2_gradient(&r);
        assert!((gj - fd).norm() / gj.norm() < 1e-8, "printed Eq. 65 (J2 part)");
        // Two-body part: traceless (Laplace), J2 part too.
        assert!(twobody::gravity_gradient(MU, &r).trace().abs() < 1e-20);
        assert!(gj.trace().abs() < 1e-12 * gj.norm());
    }
}

#[test]
fn j2_acceleration_known_value_and_jerk_matches_finite_differences() {
    // Over the pole (r = (0, 0, R)): a_J2 = -3 mu J2 / R^2 * (1 - 5 + 2)/2 z = +3 mu J2/R^2 z...
    // i.e. a_J2 = -(3/2) mu J2 / R^2 (-2) z = 3 mu J2 / R^2 z (exact closed form).
    let j2 = J2Gravity::earth();
    let r = Vec3::new(0.0, 0.0, EARTH.radius);
    let aj = j2.j2_acceleration(&r);
    let expect = 3.0 * MU * EARTH.j2 / (EARTH.radius * EARTH.radius);
    assert!((aj.z - expect).abs() < 1e-15 && aj.x == 0.0 && aj.y == 0.0);
    // Equator: a_J2 = -(3/2) mu J2 / R^2 x_hat.
    let r = Vec3::new(EARTH.radius, 0.0, 0.0);
    let aj = j2.j2_acceleration(&r);
    assert!((aj.x + 1.5 * MU * EARTH.j2 / EARTH.radius.powi(2)).abs() < 1e-15);

    // Jerk (derived Eq. 66) vs the central difference of Eq. 64 along the straight line
    // r +- s v (the jerk is the directional derivative along v): step s = 1e-3 s, truncation
    // ~ (s v / r)^2 ~ 1e-12, tolerance 1e-8 relative.
    for el in chiefs() {
        let x = el.to_state(MU);
        let r = Vec3::new(x[0], x[1], x[2]);
        let v = Vec3::new(x[3], x[4], x[5]);
        let s = 1e-3;
        let fd = (j2.acceleration(&(r + v * s)) - j2.acceleration(&(r - v * s))) / (2.0 * s);
        let jerk = j2.jerk(&r, &v);
        assert!(
            (jerk - fd).norm() / jerk.norm() < 1e-8,
            "jerk {}",
            (jerk - fd).norm() / jerk.norm()
        );
        let (a, g, jj) = j2.acceleration_gradient_jerk(&r, &v);
        assert_eq!((a, g, jj), (j2.acceleration(&r), j2.gradient(&r), jerk));
    }
}

#[test]
fn dynamics_jacobian_matches_finite_differences() {
    // Jacobian of the 6-state derivative: tolerance 1e-8 (central differences, see above).
    let j2 = J2Gravity::earth();
    let x = table1_chief().to_state(MU);
    let jac = j2.jacobian(0.0, &x);
    for k in 0..6 {
        let h = if k < 3 { 1e-2 } else { 1e-5 };
        let (mut xp, mut xm) = (x, x);
        xp[k] += h;
        xm[k] -= h;
        let col = (j2.derivative(0.0, &xp) - j2.derivative(0.0, &xm)) / (2.0 * h);
        let c = jac.column(k);
        assert!((c - col).norm() <= 1e-8 * c.norm().max(1e-6), "column {k}");
    }
}

// ---------------------------------------------------------------- LVLH

#[test]
fn lvlh_round_trip_and_axes() {
    // Round trip to 1e-12 relative (rotations are orthonormal to round-off).
    let j2 = J2Gravity::earth();
    let chief = table1_chief();
    let xc = chief.to_state(MU);
    let frame = Lvlh::from_chief(&j2, &xc).unwrap();
    let c = frame.dcm;
    assert!((c * c.transpose() - Mat3::identity()).norm() < 1e-15);
    assert!((c.determinant() - 1.0).abs() < 1e-15);
    let xd = table1_delta().deputy_of(&chief).unwrap().to_state(MU);
    let rel_state = frame.to_lvlh(&xd);
    let back = frame.to_inertial(&rel_state);
    assert!((back - xd).norm() / xd.norm() < 1e-15 * 10.0);
    let arbitrary = Vec6::new(1.0, -2.0, 0.5, 1e-3, 2e-3, -1e-3);
    let rt = frame.to_lvlh(&frame.to_inertial(&arbitrary));
    assert!((rt - arbitrary).norm() / arbitrary.norm() < 1e-12, "{}", (rt - arbitrary).norm());
    // The linear map T reproduces to_lvlh exactly (it is linear) and inverts.
    let t = frame.relative_map();
    let lin = t * (xd - xc);
    assert!((lin - rel_state).norm() < 1e-12 * rel_state.norm());
    assert!((t * frame.relative_map_inverse() - relmo::astro::Mat6::identity()).norm() < 1e-14);
    // Keplerian chief: omega = (0, 0, h/r^2), omega_dot_n = -2 h r_dot / r^3.
    let k = Lvlh::from_chief(&TwoBody::earth(), &xc).unwrap();
    assert!(k.omega.x.abs() < 1e-20 && k.omega_dot.x.abs() < 1e-22);
    let h = chief.angular_momentum(MU);
    assert!((k.omega.z - h / chief.radius().powi(2)).abs() < 1e-16);
    // J2 chief: omega_r = r a_n / h ~ J2 (R/r)^2 n sin(i) cos(i) sin(u): tiny at the Table 1
    // epoch (u = 0.001 deg), order 1e-6 n elsewhere.
    assert!(frame.omega.x.abs() < 1e-10);
    let other = Lvlh::from_chief(&j2, &chiefs()[2].to_state(MU)).unwrap();
    assert!(other.omega.x.abs() > 1e-8, "J2 omega_r = {}", other.omega.x);
}

#[test]
fn keplerian_frame_rates_match_analytic_finite_differences() {
    // Frame along the analytic Kepler orbit; d C/dt = -[w x] C (w in LVLH components), checked
    // with a central difference of step 0.5 s (truncation (n dt)^2 ~ 1e-7 of w... relative to
    // |w| we ask 1e-7), and w_dot vs the central difference of w (1e-6 relative).
    let tb = TwoBody::earth();
    let chief = chiefs()[1];
    let dt = 0.5;
    for &t in &[0.0, 1000.0, 5000.0] {
        let frame = |tt: f64| {
            Lvlh::from_chief(&tb, &chief.propagate(MU, tt).unwrap().to_state(MU)).unwrap()
        };
        let (fm, f0, fp) = (frame(t - dt), frame(t), frame(t + dt));
        let cdot = (fp.dcm - fm.dcm) / (2.0 * dt);
        let wx = -cdot * f0.dcm.transpose();
        let w = Vec3::new(wx[(2, 1)], wx[(0, 2)], wx[(1, 0)]);
        assert!((w - f0.omega).norm() < 1e-7 * f0.omega.norm(), "t {t}: {w:?} vs {:?}", f0.omega);
        let wd = (fp.omega - fm.omega) / (2.0 * dt);
        assert!((wd - f0.omega_dot).norm() < 1e-6 * f0.omega_dot.norm(), "t {t}");
    }
}

#[test]
fn deputy_state_at_epoch_is_the_truth_at_zero() {
    // The epoch state equals the Kepler truth at t = 0 (same formulas: round-off only).
    let chief = table1_chief();
    let d = table1_delta();
    let tb = TwoBody::earth();
    let x0 = deputy_lvlh_at_epoch(&tb, &chief, &d).unwrap();
    let truth = kepler_truth(MU, &chief, &d).unwrap();
    let xt = truth.relative_at(0.0).unwrap();
    assert!((x0 - xt).norm() < 1e-12, "{}", (x0 - xt).norm());
    // Sizes: delta f = 0.003 deg at r = 8256 km gives ~0.43 km along-track, di = 0.02 deg
    // at r gives ~2.9 km cross-track amplitude; the epoch sits at argument of latitude 0.001
    // deg, so z is small there and z' carries the inclination difference.
    assert!(x0.fixed_rows::<3>(0).norm() > 0.1 && x0.fixed_rows::<3>(0).norm() < 10.0);
    println!("Table 1 deputy LVLH state at epoch: {x0:?}");
    let plant = plant_at(&tb, &chief.to_state(MU));
    assert!(plant.iter().all(|v| v.is_finite()));
}

// ---------------------------------------------------------------- with the integrator

use relmo::astro::dynamics::relative::propagate_lvlh_stm;
use relmo::astro::dynamics::relative::TRUTH_TOLERANCE as TRUTH_TOL;
use relmo::astro::integrate::{propagate, propagate_stm, Options};
use relmo::astro::Mat6;

fn rv(x: &Vec6) -> (Vec3, Vec3) {
    (Vec3::new(x[0], x[1], x[2]), Vec3::new(x[3], x[4], x[5]))
}

/// Scale a 6x6 STM to nondimensional units (time 1/n): D Phi D^-1, D = diag(1, 1, 1, 1/n...).
fn scaled(phi: &Mat6, n: f64) -> Mat6 {
    let mut d = Mat6::identity();
    for k in 3..6 {
        d[(k, k)] = 1.0 / n;
    }
    let mut dinv = Mat6::identity();
    for k in 3..6 {
        dinv[(k, k)] = n;
    }
    d * phi * dinv
}

/// Two-body right-hand side for the reference DOP853 of the `differential-equations` crate.
struct RefTwoBody;
impl differential_equations::prelude::ODE<f64, [f64; 6]> for RefTwoBody {
    fn diff(&self, _t: f64, y: &[f64; 6], dy: &mut [f64; 6]) {
        let r = (y[0] * y[0] + y[1] * y[1] + y[2] * y[2]).sqrt();
        let k = -MU / (r * r * r);
        *dy = [y[3], y[4], y[5], k * y[0], k * y[1], k * y[2]];
    }
}

/// Position error after 10 orbits (relmo, reference DOP853) and relmo's worst dense-output error.
fn ten_orbit_errors(el: &Elements, tol: f64) -> (f64, f64, f64) {
    use differential_equations::prelude::*;
    let t1 = 10.0 * el.period(MU);
    let x0 = el.to_state(MU);
    let sol = propagate(&TwoBody::earth(), 0.0, x0, t1, &Options::with_tol(tol, tol)).unwrap();
    let mut worst: f64 = 0.0;
    for k in 0..=100 {
        let t = t1 * k as f64 / 100.0;
        let ana = el.propagate(MU, t).unwrap().to_state(MU);
        worst = worst.max((sol.state_at(t).unwrap() - ana).fixed_rows::<3>(0).norm());
    }
    let ana = el.propagate(MU, t1).unwrap().to_state(MU);
    let fin = (sol.final_state() - ana).fixed_rows::<3>(0).norm();
    let x0a: [f64; 6] = x0.into();
    let r = IVP::ode(&RefTwoBody, 0.0, t1, x0a)
        .method(ExplicitRungeKutta::dop853().rtol(tol).atol(tol))
        .solve()
        .unwrap();
    let yl = Vec6::from(*r.y.last().unwrap());
    (fin, (yl - ana).fixed_rows::<3>(0).norm(), worst)
}

#[test]
fn numerical_two_body_matches_keplers_equation() {
    // e = 0.7, 10 orbits vs Kepler's equation. At rtol = atol = 1e-12 DOP853's global error is
    // ~ 1e-4 km for a Molniya-size orbit (a = 26000 km): relmo's integrator must match the
    // independent DOP853 of the `differential-equations` crate (same algorithm) within 50 %,
    // and stay < 2e-4 km. The 1e-5 km bound holds at rtol = atol = 1e-13 for a = 12000 km.
    let molniya = Elements::new(26000.0, 0.7, deg(63.4), deg(30.0), deg(270.0), deg(10.0)).unwrap();
    let (fin, reference, worst) = ten_orbit_errors(&molniya, 1e-12);
    println!(
        "two-body a 26000 e 0.7, 10 orbits, rtol 1e-12: final position error {fin:.3e} km \
         (reference DOP853 {reference:.3e} km), worst dense {worst:.3e} km"
    );
    assert!(fin < 2e-4 && worst < 2e-4 && fin < 1.5 * reference);
    let fig2 = Elements::new(12000.0, 0.7, deg(25.0), 0.0, deg(270.001), deg(90.0)).unwrap();
    let (fin, reference, worst) = ten_orbit_errors(&fig2, 1e-13);
    println!(
        "two-body a 12000 e 0.7, 10 orbits, rtol 1e-13: final position error {fin:.3e} km \
         (reference DOP853 {reference:.3e} km), worst dense {worst:.3e} km"
    );
    assert!(fin < 1e-5 && worst < 1e-5);
}

#[test]
fn energy_and_angular_momentum_are_conserved_over_100_orbits() {
    // 100 orbits of the Table 1 chief (rtol 1e-12): relative drift < 1e-10.
    let el = table1_chief();
    let x0 = el.to_state(MU);
    let t1 = 100.0 * el.period(MU);
    let sol = propagate(&TwoBody::earth(), 0.0, x0, t1, &Options::default()).unwrap();
    let energy = |x: &Vec6| {
        let (r, v) = rv(x);
        0.5 * v.norm_squared() - MU / r.norm()
    };
    let hvec = |x: &Vec6| {
        let (r, v) = rv(x);
        r.cross(&v)
    };
    let x1 = sol.final_state();
    let de = ((energy(x1) - energy(&x0)) / energy(&x0)).abs();
    let dh = (hvec(x1) - hvec(&x0)).norm() / hvec(&x0).norm();
    println!("100 orbits: relative energy drift {de:.3e}, angular momentum drift {dh:.3e}");
    assert!(de < 1e-10 && dh < 1e-10);
    // J2 conserves energy (static field) and the polar component of h (axial symmetry).
    let j2 = J2Gravity::earth();
    let sol = propagate(&j2, 0.0, x0, t1, &Options::default()).unwrap();
    let u = |x: &Vec6| {
        let (r, v) = rv(x);
        let rn = r.norm();
        let s = r.z / rn;
        0.5 * v.norm_squared() - MU / rn
            + MU * EARTH.j2 * EARTH.radius.powi(2) / (2.0 * rn.powi(3)) * (3.0 * s * s - 1.0)
    };
    let x1 = sol.final_state();
    let de = ((u(x1) - u(&x0)) / u(&x0)).abs();
    let dhz = (hvec(x1).z - hvec(&x0).z).abs() / hvec(&x0).norm();
    println!("J2, 100 orbits: relative energy drift {de:.3e}, h_z drift {dhz:.3e}");
    // The J2 energy drifts slightly more (measured 1.2e-10): bound 5e-10.
    assert!(de < 5e-10 && dhz < 1e-10);
}

const FD_DR: f64 = 0.05;
const FD_DV: f64 = 5e-5;

fn fd_flow_stm<D: Dynamics>(model: &D, x0: &Vec6, t1: f64, opts: &Options) -> Mat6 {
    let mut phi = Mat6::zeros();
    for k in 0..6 {
        let h = if k < 3 { FD_DR } else { FD_DV };
        let (mut xp, mut xm) = (*x0, *x0);
        xp[k] += h;
        xm[k] -= h;
        let fp = *propagate(model, 0.0, xp, t1, opts).unwrap().final_state();
        let fm = *propagate(model, 0.0, xm, t1, opts).unwrap().final_state();
        phi.set_column(k, &((fp - fm) / (2.0 * h)));
    }
    phi
}

#[test]
fn stm_matches_central_differences_of_the_flow() {
    // One orbit of the Table 1 chief. Steps 0.05 km / 5e-5 km/s: the truncation error of the
    // central difference scales as h^2 (measured 4.5e-7 at 10x larger steps, 4.5e-9 here) and
    // integration noise (rtol 1e-13) ~ 1e-13 |x| / h is below it: tolerance 1e-7 relative
    // (norm of the STM scaled to time unit 1/n).
    let el = table1_chief();
    let x0 = el.to_state(MU);
    let n = el.mean_motion(MU);
    let t1 = el.period(MU);
    let opts = Options::with_tol(1e-13, 1e-13);
    let tb = TwoBody::earth();
    let j2 = J2Gravity::earth();
    let e_tb = {
        let stm = propagate_stm(&tb, 0.0, x0, t1, &opts).unwrap().final_stm();
        let fd = fd_flow_stm(&tb, &x0, t1, &opts);
        (scaled(&stm, n) - scaled(&fd, n)).norm() / scaled(&stm, n).norm()
    };
    let e_j2 = {
        let stm = propagate_stm(&j2, 0.0, x0, t1, &opts).unwrap().final_stm();
        let fd = fd_flow_stm(&j2, &x0, t1, &opts);
        (scaled(&stm, n) - scaled(&fd, n)).norm() / scaled(&stm, n).norm()
    };
    println!("STM vs finite differences (one orbit): two-body {e_tb:.3e}, J2 {e_j2:.3e}");
    assert!(e_tb < 1e-7 && e_j2 < 1e-7);
}

#[test]
fn j2_frame_rates_match_finite_differences_along_an_integrated_orbit() {
    // omega from dC/dt = -[w x] C with a central difference of dt = 1 s on the dense output of
    // a J2 orbit (rtol 1e-13): truncation (n dt)^2 / 6 ~ 1e-7 relative, interpolation noise
    // ~ 1e-13 / dt. Tolerances: 1e-6 of |omega|, and 1e-4 of max |omega_r| for the small J2
    // component alone (omega_r crosses zero twice per orbit). omega_dot against the central
    // difference of omega: 1e-5 of |omega_dot| and 1e-4 of max |omega_dot_r|.
    let j2 = J2Gravity::earth();
    for el in [table1_chief(), chiefs()[2]] {
        let x0 = el.to_state(MU);
        let t1 = el.period(MU);
        let sol = propagate(&j2, 0.0, x0, t1, &Options::with_tol(TRUTH_TOL, TRUTH_TOL)).unwrap();
        let frame = |t: f64| Lvlh::from_chief(&j2, &sol.state_at(t).unwrap()).unwrap();
        let dt = 1.0;
        let (mut e_w, mut e_wr, mut e_wd, mut e_wdr): (f64, f64, f64, f64) = (0.0, 0.0, 0.0, 0.0);
        let (mut max_wr, mut max_wdr): (f64, f64) = (0.0, 0.0);
        for k in 1..32 {
            let t = t1 * k as f64 / 32.0;
            let (fm, f0, fp) = (frame(t - dt), frame(t), frame(t + dt));
            let cdot = (fp.dcm - fm.dcm) / (2.0 * dt);
            let wx = -cdot * f0.dcm.transpose();
            let w = Vec3::new(wx[(2, 1)], wx[(0, 2)], wx[(1, 0)]);
            let wd = (fp.omega - fm.omega) / (2.0 * dt);
            e_w = e_w.max((w - f0.omega).norm() / f0.omega.norm());
            e_wr = e_wr.max((w.x - f0.omega.x).abs());
            e_wd = e_wd.max((wd - f0.omega_dot).norm() / f0.omega_dot.norm());
            e_wdr = e_wdr.max((wd.x - f0.omega_dot.x).abs());
            max_wr = max_wr.max(f0.omega.x.abs());
            max_wdr = max_wdr.max(f0.omega_dot.x.abs());
            assert!(w.y.abs() < 1e-6 * f0.omega.norm(), "omega_t = 0");
        }
        let (e_wr, e_wdr) = (e_wr / max_wr, e_wdr / max_wdr);
        println!(
            "J2 frame (a {}, i {:.0} deg): max |omega_r| {max_wr:.3e} rad/s; FD errors: omega {e_w:.2e}, \
             omega_r {e_wr:.2e}, omega_dot {e_wd:.2e}, omega_dot_r {e_wdr:.2e}",
            el.a,
            el.i.to_degrees()
        );
        assert!(e_w < 1e-6 && e_wr < 1e-4 && e_wd < 1e-5 && e_wdr < 1e-4);
    }
}

/// max over t of the scaled relative difference between the LVLH STM and T(t) Phi_in T(t0)^-1.
fn lvlh_vs_inertial<G: GravityModel + Dynamics>(model: &G, el: &Elements, orbits: f64) -> f64 {
    let x0 = el.to_state(MU);
    let n = el.mean_motion(MU);
    let t1 = orbits * el.period(MU);
    let opts = Options::with_tol(1e-13, 1e-13);
    let lvlh = propagate_lvlh_stm(model, 0.0, &x0, t1, &opts).unwrap();
    let inertial = propagate_stm(model, 0.0, x0, t1, &opts).unwrap();
    let t0inv = Lvlh::from_chief(model, &x0).unwrap().relative_map_inverse();
    let mut worst: f64 = 0.0;
    for k in 1..=20 {
        let t = t1 * k as f64 / 20.0;
        let xc = lvlh.state_at(t).unwrap();
        assert!(rel(&xc, &inertial.state_at(t).unwrap()) < 1e-11);
        let tt = Lvlh::from_chief(model, &xc).unwrap().relative_map();
        let mapped = tt * inertial.stm_at(t).unwrap() * t0inv;
        let phi = lvlh.stm_at(t).unwrap();
        worst = worst.max((scaled(&phi, n) - scaled(&mapped, n)).norm() / scaled(&phi, n).norm());
    }
    worst
}

#[test]
fn lvlh_stm_equals_the_mapped_inertial_stm() {
    // Two independent integrations (42 states in LVLH with the plant A(t); 42 inertial states
    // with the variational equations), rtol 1e-13, two orbits: agree to 1e-10 (scaled norm).
    let tb = TwoBody::earth();
    let j2 = J2Gravity::earth();
    let mut report = vec![];
    for el in [table1_chief(), chiefs()[1], chiefs()[2]] {
        let e_k = lvlh_vs_inertial(&tb, &el, 2.0);
        let e_j = lvlh_vs_inertial(&j2, &el, 2.0);
        report.push((el.a, el.e, e_k, e_j));
        assert!(
            e_k < 1e-10 && e_j < 1e-10,
            "a {} e {}: Kepler {e_k:.2e}, J2 {e_j:.2e}",
            el.a,
            el.e
        );
    }
    println!("Phi_lvlh vs T Phi_in T0^-1 (a, e, Kepler, J2): {report:?}");
}

#[test]
fn linearised_stm_agrees_with_nonlinear_truth_to_second_order() {
    // Table 1 deputy over one orbit: the nonlinear truth (analytic Kepler; J2 integrated at
    // rtol 1e-13) vs Phi_lvlh x0. The error is second order in the separation: halving the
    // element differences divides it by ~4 (asserted within 3.6 .. 4.4), and it stays below
    // (|rho| / r)|rho| times a modest factor.
    let chief = table1_chief();
    let t1 = chief.period(MU);
    let opts = Options::with_tol(TRUTH_TOL, TRUTH_TOL);
    let x0c = chief.to_state(MU);
    let tb = TwoBody::earth();
    let j2 = J2Gravity::earth();
    let stm_k = propagate_lvlh_stm(&tb, 0.0, &x0c, t1, &opts).unwrap();
    let stm_j = propagate_lvlh_stm(&j2, 0.0, &x0c, t1, &opts).unwrap();
    let scale = |d: &DeltaElements, s: f64| DeltaElements {
        da: d.da * s,
        de: d.de * s,
        di: d.di * s,
        draan: d.draan * s,
        dargp: d.dargp * s,
        df: d.df * s,
    };
    let worst_err = |d: &DeltaElements, j2_model: bool| -> (f64, f64) {
        let (truth, x0, stm) = if j2_model {
            (
                j2_truth(j2, &chief, d, t1, &opts).unwrap(),
                deputy_lvlh_at_epoch(&j2, &chief, d).unwrap(),
                &stm_j,
            )
        } else {
            (
                kepler_truth(MU, &chief, d).unwrap(),
                deputy_lvlh_at_epoch(&tb, &chief, d).unwrap(),
                &stm_k,
            )
        };
        let (mut worst, mut size): (f64, f64) = (0.0, 0.0);
        for k in 0..=40 {
            let t = t1 * k as f64 / 40.0;
            let xt = truth.relative_at(t).unwrap();
            let xl = stm.stm_at(t).unwrap() * x0;
            worst = worst.max((xt - xl).fixed_rows::<3>(0).norm());
            size = size.max(xt.fixed_rows::<3>(0).norm());
        }
        (worst, size)
    };
    let d = table1_delta();
    for j2_model in [false, true] {
        let (e1, s1) = worst_err(&d, j2_model);
        let (e2, _) = worst_err(&scale(&d, 0.5), j2_model);
        let ratio = e1 / e2;
        println!(
            "{}: max |rho| {s1:.3} km, linearisation error {e1:.3e} km (half deltas {e2:.3e} km, ratio {ratio:.3})",
            if j2_model { "J2" } else { "Kepler" }
        );
        assert!((3.6..4.4).contains(&ratio), "second order: ratio {ratio}");
        assert!(e1 < 50.0 * s1 * s1 / chief.a, "error {e1} vs {}", s1 * s1 / chief.a);
    }
}

#[test]
fn kepler_and_j2_truths_agree_at_the_epoch_and_the_chief_follows_kepler() {
    // Integrated two-body chief of the LVLH STM vs Kepler's equation after one orbit: 1e-6 km
    // (rtol 1e-13 global error); J2 truth at t = 0 equals the J2 epoch state (round-off).
    let chief = table1_chief();
    let t1 = chief.period(MU);
    let opts = Options::with_tol(TRUTH_TOL, TRUTH_TOL);
    let stm = propagate_lvlh_stm(&TwoBody::earth(), 0.0, &chief.to_state(MU), t1, &opts).unwrap();
    let ana = chief.propagate(MU, 0.3 * t1).unwrap().to_state(MU);
    assert!((stm.state_at(0.3 * t1).unwrap() - ana).fixed_rows::<3>(0).norm() < 1e-6);
    let j2 = J2Gravity::earth();
    let d = table1_delta();
    let truth = j2_truth(j2, &chief, &d, t1, &opts).unwrap();
    let x0 = deputy_lvlh_at_epoch(&j2, &chief, &d).unwrap();
    assert!((truth.relative_at(0.0).unwrap() - x0).norm() < 1e-12);
    assert!(truth.frame_at(0.5 * t1).is_ok());
}
