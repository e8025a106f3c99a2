//! The DOP853 integrator: accuracy against exact solutions and against the
//! `differential-equations` 0.7.0 DOP853, dense output, events, STM, and error paths.

use nalgebra::{DVector, SVector, Vector2, Vector4};
use relmo::astro::dynamics::Dynamics;
use relmo::astro::integrate::{
    propagate, propagate_stm, propagate_stm_with_events, propagate_with_events, solve,
    solve_with_events, Direction, Event, Options,
};
use relmo::astro::{Error, Mat6, Vec6};
use std::f64::consts::{FRAC_PI_2, PI, TAU};

// ---------------------------------------------------------------------------------------------
// Test problems
// ---------------------------------------------------------------------------------------------

/// x'' = -x as a first-order system: x(t) = (cos t, -sin t) from (1, 0).
fn oscillator(_t: f64, x: &Vector2<f64>, dx: &mut Vector2<f64>) {
    dx[0] = x[1];
    dx[1] = -x[0];
}

fn oscillator_exact(t: f64) -> Vector2<f64> {
    Vector2::new(t.cos(), -t.sin())
}

/// Two-body problem r'' = -mu r / |r|^3, written here so the integrator tests do not depend on
/// the dynamics module.
struct TwoBody {
    mu: f64,
}

impl Dynamics for TwoBody {
    fn derivative(&self, _t: f64, x: &Vec6) -> Vec6 {
        let r = x.fixed_rows::<3>(0);
        let r3 = r.norm().powi(3);
        let mut dx = Vec6::zeros();
        for i in 0..3 {
            dx[i] = x[i + 3];
            dx[i + 3] = -self.mu * x[i] / r3;
        }
        dx
    }
    fn jacobian(&self, _t: f64, x: &Vec6) -> Mat6 {
        let r = x.fixed_rows::<3>(0).into_owned();
        let rn = r.norm();
        let g = (r * r.transpose() * (3.0 / (rn * rn)) - nalgebra::Matrix3::identity())
            * (self.mu / rn.powi(3));
        let mut a = Mat6::zeros();
        a.fixed_view_mut::<3, 3>(0, 3).copy_from(&nalgebra::Matrix3::identity());
        a.fixed_view_mut::<3, 3>(3, 0).copy_from(&g);
        a
    }
}

/// Periapsis state of an orbit with a = 1, mu = 1 and eccentricity e, in the xy-plane with a
/// small inclination (so that all 6 components move), z-velocity included.
fn kepler_periapsis(e: f64) -> Vec6 {
    let rp = 1.0 - e;
    let vp = ((1.0 + e) / (1.0 - e)).sqrt();
    let inc: f64 = 0.3;
    Vec6::new(rp, 0.0, 0.0, 0.0, vp * inc.cos(), vp * inc.sin())
}

/// Circular restricted three-body problem (rotating frame, nondimensional).
struct Cr3bp {
    mu: f64,
}

impl Dynamics for Cr3bp {
    fn derivative(&self, _t: f64, s: &Vec6) -> Vec6 {
        let (x, y, z) = (s[0], s[1], s[2]);
        let mu = self.mu;
        let r1 = ((x + mu).powi(2) + y * y + z * z).sqrt();
        let r2 = ((x - 1.0 + mu).powi(2) + y * y + z * z).sqrt();
        let (a1, a2) = ((1.0 - mu) / r1.powi(3), mu / r2.powi(3));
        Vec6::new(
            s[3],
            s[4],
            s[5],
            x + 2.0 * s[4] - a1 * (x + mu) - a2 * (x - 1.0 + mu),
            y - 2.0 * s[3] - a1 * y - a2 * y,
            -a1 * z - a2 * z,
        )
    }
    fn jacobian(&self, _t: f64, s: &Vec6) -> Mat6 {
        let (x, y, z) = (s[0], s[1], s[2]);
        let mu = self.mu;
        let d1 = nalgebra::Vector3::new(x + mu, y, z);
        let d2 = nalgebra::Vector3::new(x - 1.0 + mu, y, z);
        let (r1, r2) = (d1.norm(), d2.norm());
        let i3 = nalgebra::Matrix3::<f64>::identity();
        let g1 = (d1 * d1.transpose() * (3.0 / (r1 * r1)) - i3) * ((1.0 - mu) / r1.powi(3));
        let g2 = (d2 * d2.transpose() * (3.0 / (r2 * r2)) - i3) * (mu / r2.powi(3));
        let mut uxx = g1 + g2;
        uxx[(0, 0)] += 1.0;
        uxx[(1, 1)] += 1.0;
        let mut a = Mat6::zeros();
        a.fixed_view_mut::<3, 3>(0, 3).copy_from(&i3);
        a.fixed_view_mut::<3, 3>(3, 0).copy_from(&uxx);
        a[(3, 4)] = 2.0;
        a[(4, 3)] = -2.0;
        a
    }
}

/// Arenstorf orbit (Hairer, Nørsett & Wanner, Sec. II.0, Eq. 0.1): a periodic orbit of the
/// restricted three-body problem, period T = 17.0652165601579625588917206249.
const ARENSTORF_MU: f64 = 0.012277471;
#[allow(clippy::excessive_precision)] // digits as published
const ARENSTORF_T: f64 = 17.0652165601579625588917206249;
#[allow(clippy::excessive_precision)] // digits as published
const ARENSTORF_Y0: [f64; 4] = [0.994, 0.0, 0.0, -2.00158510637908252240537862224];

fn arenstorf(y: &[f64], dy: &mut [f64]) {
    let mu = ARENSTORF_MU;
    let mu1 = 1.0 - mu;
    let d1 = ((y[0] + mu).powi(2) + y[1] * y[1]).powf(1.5);
    let d2 = ((y[0] - mu1).powi(2) + y[1] * y[1]).powf(1.5);
    dy[0] = y[2];
    dy[1] = y[3];
    dy[2] = y[0] + 2.0 * y[3] - mu1 * (y[0] + mu) / d1 - mu * (y[0] - mu1) / d2;
    dy[3] = y[1] - 2.0 * y[2] - mu1 * y[1] / d1 - mu * y[1] / d2;
}

/// A deterministic uniform sequence in [0, 1) (64-bit LCG, Knuth's MMIX constants).
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn opts(tol: f64) -> Options {
    Options::with_tol(tol, tol)
}

// ---------------------------------------------------------------------------------------------
// Accuracy
// ---------------------------------------------------------------------------------------------

#[test]
fn oscillator_final_state_matches_cos_sin_over_ten_periods() {
    let t1 = 10.0 * TAU;
    let sol = solve(oscillator, 0.0, Vector2::new(1.0, 0.0), t1, &opts(1e-12)).unwrap();
    let err = (sol.final_state() - oscillator_exact(t1)).norm();
    let st = sol.stats();
    println!("oscillator 10 periods: error {err:.2e}, {st:?}");
    assert_eq!(sol.t1(), t1);
    assert_eq!(*sol.step_times().last().unwrap(), t1);
    // rtol = atol = 1e-12 over ~150 steps; the global error of DOP853 is a few 1e-12 here.
    assert!(err < 1e-10, "final error {err:e}");
    assert_eq!(st.n_eval, 2 + 11 * (st.n_accepted + st.n_rejected) + 4 * st.n_accepted);
}

#[test]
fn dense_output_is_seventh_order_accurate_inside_steps() {
    let t1 = 10.0 * TAU;
    let sol = solve(oscillator, 0.0, Vector2::new(1.0, 0.0), t1, &opts(1e-12)).unwrap();
    let mut rng = Lcg(7);
    let mut max_err: f64 = 0.0;
    for _ in 0..1000 {
        let t = rng.next() * t1;
        let err = (sol.state_at(t).unwrap() - oscillator_exact(t)).norm();
        max_err = max_err.max(err);
    }
    // Step ends agree with the stored states (s = 0 and s = 1 of the interpolant).
    let times = sol.step_times();
    for &t in &times {
        let err = (sol.state_at(t).unwrap() - oscillator_exact(t)).norm();
        max_err = max_err.max(err);
    }
    println!(
        "dense output: max error {max_err:.2e} at 1000 random times + {} step ends",
        times.len()
    );
    // The 7th-order interpolant is as accurate as the steps themselves at this tolerance.
    assert!(max_err < 1e-10, "dense output error {max_err:e}");
    // At a coarse tolerance the interpolant's own error shows: it must stay at the level of the
    // global error at the step ends (7th-order interpolant vs 8th-order steps, same size).
    let coarse = solve(oscillator, 0.0, Vector2::new(1.0, 0.0), t1, &opts(1e-6)).unwrap();
    let at_ends = coarse
        .step_times()
        .iter()
        .map(|&t| (coarse.state_at(t).unwrap() - oscillator_exact(t)).norm())
        .fold(0.0, f64::max);
    let mut inside: f64 = 0.0;
    for _ in 0..1000 {
        let t = rng.next() * t1;
        inside = inside.max((coarse.state_at(t).unwrap() - oscillator_exact(t)).norm());
    }
    println!(
        "dense output at tol 1e-6: max error {inside:.2e} inside steps, {at_ends:.2e} at step \
         ends, {} steps",
        coarse.stats().n_accepted
    );
    assert!(inside < 1.5 * at_ends, "interpolation adds error: {inside:e} vs {at_ends:e}");
}

#[test]
fn backward_integration_returns_to_the_initial_state() {
    let x0 = Vector2::new(1.0, 0.0);
    let fwd = solve(oscillator, 0.0, x0, 20.0, &opts(1e-12)).unwrap();
    let back = solve(oscillator, 20.0, *fwd.final_state(), 0.0, &opts(1e-12)).unwrap();
    let err = (back.final_state() - x0).norm();
    println!("forward + backward 20 s: error {err:.2e}");
    assert_eq!(back.t0(), 20.0);
    assert_eq!(back.t1(), 0.0);
    // Two legs of tolerance 1e-12: ~1e-11 at most.
    assert!(err < 1e-10, "round trip error {err:e}");
    // The backward solution has dense output over [0, 20] in decreasing time.
    let times = back.step_times();
    assert!(times.windows(2).all(|w| w[1] < w[0]));
    for t in [19.5, 13.0, 7.25, 0.1] {
        let e = (back.state_at(t).unwrap() - oscillator_exact(t)).norm();
        assert!(e < 1e-10, "backward dense output at {t}: {e:e}");
    }
}

/// The Arenstorf orbit against `differential-equations` 0.7.0's DOP853 (same method, written
/// independently): both at rtol = atol = 1e-12 over one period.
#[test]
fn agrees_with_differential_equations_dop853_on_the_arenstorf_orbit() {
    use differential_equations::prelude as de;

    struct Arenstorf;
    impl de::ODE<f64, [f64; 4]> for Arenstorf {
        fn diff(&self, _t: f64, y: &[f64; 4], dy: &mut [f64; 4]) {
            arenstorf(y, dy);
        }
    }
    let reference = de::IVP::ode(&Arenstorf, 0.0, ARENSTORF_T, ARENSTORF_Y0)
        .method(de::ExplicitRungeKutta::dop853().rtol(1e-12).atol(1e-12))
        .solve()
        .unwrap();
    let (t_ref, y_ref) = reference.last().unwrap();
    assert_eq!(*t_ref, ARENSTORF_T);
    let y_ref = Vector4::from_column_slice(y_ref);

    let f = |_t: f64, y: &Vector4<f64>, dy: &mut Vector4<f64>| {
        arenstorf(y.as_slice(), dy.as_mut_slice())
    };
    let y0 = Vector4::from_column_slice(&ARENSTORF_Y0);
    let sol = solve(f, 0.0, y0, ARENSTORF_T, &opts(1e-12)).unwrap();
    let y = sol.final_state();

    let diff = (y - y_ref).norm() / y_ref.norm();
    let to_start = (y - y0).norm() / y0.norm();
    let to_start_ref = (y_ref - y0).norm() / y0.norm();
    let st = sol.stats();
    println!(
        "Arenstorf: relmo {} evals ({} accepted, {} rejected); differential-equations {} evals \
         ({} accepted, {} rejected)",
        st.n_eval,
        st.n_accepted,
        st.n_rejected,
        reference.evals.function,
        reference.steps.accepted,
        reference.steps.rejected
    );
    println!(
        "Arenstorf: relmo vs differential-equations {diff:.2e}; periodicity error relmo \
         {to_start:.2e}, differential-equations {to_start_ref:.2e}"
    );
    // Same method and tolerances: the two agree to the global error of either (~1e-10 on this
    // orbit with its close approaches to the Moon).
    assert!(diff < 1e-9, "relative difference {diff:e}");
    // The orbit closes after one period (initial conditions printed to 30 digits).
    assert!(to_start < 1e-8, "periodicity error {to_start:e}");
    // Same step-size control: comparable work (within 20 %).
    let ratio = st.n_eval as f64 / reference.evals.function as f64;
    assert!((0.8..1.2).contains(&ratio), "eval ratio {ratio}");
}

#[test]
fn dvector_state_matches_svector_bit_for_bit() {
    let y0 = Vector4::from_column_slice(&ARENSTORF_Y0);
    let fs = |_t: f64, y: &Vector4<f64>, dy: &mut Vector4<f64>| {
        arenstorf(y.as_slice(), dy.as_mut_slice())
    };
    let fd = |_t: f64, y: &DVector<f64>, dy: &mut DVector<f64>| {
        arenstorf(y.as_slice(), dy.as_mut_slice())
    };
    let s = solve(fs, 0.0, y0, ARENSTORF_T, &opts(1e-10)).unwrap();
    let d = solve(fd, 0.0, DVector::from_column_slice(&ARENSTORF_Y0), ARENSTORF_T, &opts(1e-10))
        .unwrap();
    assert_eq!(s.stats(), d.stats());
    assert_eq!(s.step_times(), d.step_times());
    assert_eq!(s.final_state().as_slice(), d.final_state().as_slice());
    for t in [0.3, 5.0, 11.1, 17.0] {
        assert_eq!(s.state_at(t).unwrap().as_slice(), d.state_at(t).unwrap().as_slice());
    }
}

#[test]
fn large_static_states_work() {
    // 24 uncoupled oscillators with different frequencies in one SVector<f64, 48>.
    let f = |_t: f64, x: &SVector<f64, 48>, dx: &mut SVector<f64, 48>| {
        for i in 0..24 {
            let w = 1.0 + 0.1 * i as f64;
            dx[2 * i] = x[2 * i + 1];
            dx[2 * i + 1] = -w * w * x[2 * i];
        }
    };
    let mut x0 = SVector::<f64, 48>::zeros();
    for i in 0..24 {
        x0[2 * i] = 1.0;
    }
    let sol = solve(f, 0.0, x0, 10.0, &opts(1e-12)).unwrap();
    let mut max_err: f64 = 0.0;
    for i in 0..24 {
        let w = 1.0 + 0.1 * i as f64;
        max_err = max_err.max((sol.final_state()[2 * i] - (w * 10.0).cos()).abs());
    }
    println!("48-state oscillators: max error {max_err:.2e}");
    assert!(max_err < 1e-10);
}

// ---------------------------------------------------------------------------------------------
// STM
// ---------------------------------------------------------------------------------------------

/// Finite-difference step: the truncation error (~ delta^2) and the integration noise
/// (~ tol / delta at tol = 1e-13) balance near 1e-6 for this e = 0.7 orbit.
const FD_DELTA: f64 = 1e-6;

/// Central differences of the flow map x0 -> x(t1), one column per component of x0.
fn flow_jacobian_fd(model: &TwoBody, x0: &Vec6, t1: f64, delta: f64) -> Mat6 {
    let o = opts(1e-13);
    let mut phi = Mat6::zeros();
    for j in 0..6 {
        let mut xp = *x0;
        let mut xm = *x0;
        xp[j] += delta;
        xm[j] -= delta;
        let fp = *propagate(model, 0.0, xp, t1, &o).unwrap().final_state();
        let fm = *propagate(model, 0.0, xm, t1, &o).unwrap().final_state();
        phi.set_column(j, &((fp - fm) / (2.0 * delta)));
    }
    phi
}

#[test]
fn stm_matches_finite_differences_of_the_flow() {
    let model = TwoBody { mu: 1.0 };
    let x0 = kepler_periapsis(0.7);
    let t1 = 0.8 * TAU; // most of an orbit, through periapsis-apoapsis-back
    let traj = propagate_stm(&model, 0.0, x0, t1, &opts(1e-12)).unwrap();
    let phi = traj.final_stm();
    let fd = flow_jacobian_fd(&model, &x0, t1, FD_DELTA);
    let rel = (phi - fd).norm() / phi.norm();
    println!("STM vs central differences at t1: relative {rel:.2e}, |Phi| = {:.1}", phi.norm());
    // The FD error is its truncation, delta^2 |d3 flow| (7e-5 at delta = 1e-4, 7e-9 at 1e-6:
    // measured, it scales as delta^2), plus integration noise ~ tol / delta = 1e-7 |x|.
    assert!(rel < 1e-7, "STM vs FD {rel:e}");
    // The state part agrees with a plain propagation.
    let plain = propagate(&model, 0.0, x0, t1, &opts(1e-12)).unwrap();
    let dx = (traj.final_state() - plain.final_state()).norm();
    assert!(dx < 1e-10, "state with STM vs without {dx:e}");

    // Interior times through the dense output.
    for t in [0.37, 2.0, 4.4] {
        let phi_t = traj.stm_at(t).unwrap();
        let fd_t = flow_jacobian_fd(&model, &x0, t, FD_DELTA);
        let rel = (phi_t - fd_t).norm() / phi_t.norm();
        println!("STM vs central differences at t = {t}: relative {rel:.2e}");
        assert!(rel < 1e-7, "stm_at({t}) vs FD {rel:e}");
        let xs = traj.state_at(t).unwrap();
        let xp = plain.state_at(t).unwrap();
        assert!((xs - xp).norm() < 1e-10);
    }
}

#[test]
fn stm_is_volume_preserving() {
    // Liouville: the two-body flow is divergence free (Hamiltonian), so det Phi = 1.
    let model = TwoBody { mu: 1.0 };
    let traj = propagate_stm(&model, 0.0, kepler_periapsis(0.7), 2.0 * TAU, &opts(1e-12)).unwrap();
    let mut worst: f64 = 0.0;
    for t in [1.0, 3.3, 7.0, 2.0 * TAU] {
        worst = worst.max((traj.stm_at(t).unwrap().determinant() - 1.0).abs());
    }
    println!("|det Phi - 1| over two orbits (e = 0.7): {worst:.2e}");
    assert!(worst < 1e-10, "det Phi - 1 = {worst:e}");
}

#[test]
fn nrho_period_with_stm_closes() {
    // Earth-Moon L2 southern NRHO (differential-equations example 07), one period. Speed is
    // measured by the criterion benchmark `benches/core.rs`, not here.
    let model = Cr3bp { mu: 0.012150585609624 };
    let x0 = Vec6::new(1.021881345465263, 0.0, -0.182, 0.0, -0.102950816739606, 0.0);
    let period = 1.509263667286943;
    let traj = propagate_stm(&model, 0.0, x0, period, &opts(1e-12)).unwrap();
    let closure = (traj.final_state() - x0).norm();
    let st = traj.solution.stats();
    println!(
        "NRHO period with STM: {} evals, {} accepted; |x(T) - x0| = {closure:.1e}",
        st.n_eval, st.n_accepted
    );
    // The printed initial state is periodic to its printed digits only.
    assert!(closure < 1e-6);
}

// ---------------------------------------------------------------------------------------------
// Events
// ---------------------------------------------------------------------------------------------

/// g = x of the oscillator x = cos t.
fn position(_t: f64, x: &Vector2<f64>) -> f64 {
    x[0]
}

#[test]
fn first_falling_crossing_of_cos_is_at_half_pi() {
    let x0 = Vector2::new(1.0, 0.0);
    let (sol, hits) = solve_with_events(
        oscillator,
        0.0,
        x0,
        10.0,
        Event { g: position, direction: Direction::Falling, stop_after: None },
        &opts(1e-12),
    )
    .unwrap();
    assert_eq!(hits.len(), 2);
    let err = (hits[0].t - FRAC_PI_2).abs();
    let err2 = (hits[1].t - 2.5 * PI).abs();
    println!("falling crossings: t - pi/2 = {err:.1e}, t - 5 pi/2 = {err2:.1e}");
    // The event time is as accurate as the solution (|g'| = 1): the global error, ~2e-13 at
    // pi/2 and ~1.4e-12 at 5 pi/2 (it grows along the orbit) at this tolerance.
    assert!(err < 1e-12 && err2 < 5e-12, "{err:e} {err2:e}");
    // The root on the interpolant itself is found to round-off: g(event state) ~ 1e-16.
    for h in &hits {
        assert!(h.state[0].abs() < 1e-15, "g at the event {:e}", h.state[0]);
    }
    assert!((hits[0].state - Vector2::new(0.0, -1.0)).norm() < 1e-12);
    // Without stop_after the solve runs to t1.
    assert_eq!(sol.t1(), 10.0);
}

#[test]
fn stop_after_truncates_the_solution_at_the_event() {
    let x0 = Vector2::new(1.0, 0.0);
    let o = opts(1e-12);
    let (sol, hits) = solve_with_events(
        oscillator,
        0.0,
        x0,
        10.0,
        Event { g: position, direction: Direction::Falling, stop_after: Some(1) },
        &o,
    )
    .unwrap();
    assert_eq!(hits.len(), 1);
    let te = hits[0].t;
    assert_eq!(sol.t1(), te);
    assert_eq!(*sol.step_times().last().unwrap(), te);
    assert_eq!(*sol.final_state(), hits[0].state);
    assert!(sol.final_state()[0].abs() < 1e-12);
    // The span now ends at the event: beyond it is out of span, before it is dense output.
    assert!(matches!(sol.state_at(te + 1e-3), Err(Error::OutOfSpan { .. })));
    let t = te - 1e-3;
    assert!((sol.state_at(t).unwrap() - oscillator_exact(t)).norm() < 1e-12);
    assert_eq!(sol.state_at(te).unwrap(), hits[0].state);

    // The second crossing of either kind is the rising one at 3 pi / 2.
    let (sol, hits) = solve_with_events(
        oscillator,
        0.0,
        x0,
        10.0,
        Event { g: position, direction: Direction::Either, stop_after: Some(2) },
        &o,
    )
    .unwrap();
    assert_eq!(hits.len(), 2);
    // Global error ~1e-12 at t = 4.7 (tolerance 1e-12).
    assert!((sol.t1() - 1.5 * PI).abs() < 5e-12);
    assert!((sol.final_state() - Vector2::new(0.0, 1.0)).norm() < 5e-12);
    // Some(0) is meaningless.
    let r = solve_with_events(
        oscillator,
        0.0,
        x0,
        10.0,
        Event { g: position, direction: Direction::Either, stop_after: Some(0) },
        &o,
    );
    assert!(matches!(r, Err(Error::InvalidInput { .. })));
}

#[test]
fn direction_filters_the_crossings() {
    let x0 = Vector2::new(1.0, 0.0);
    let o = opts(1e-12);
    let t1 = 4.0 * PI + 0.1;
    let times = |d| {
        let (_, hits) = solve_with_events(
            oscillator,
            0.0,
            x0,
            t1,
            Event { g: position, direction: d, stop_after: None },
            &o,
        )
        .unwrap();
        hits.iter().map(|h| h.t).collect::<Vec<_>>()
    };
    let close = |a: Vec<f64>, b: &[f64]| {
        // The global error at tolerance 1e-12 reaches ~2e-12 by t = 4 pi.
        a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() < 5e-12)
    };
    assert!(close(times(Direction::Falling), &[0.5 * PI, 2.5 * PI]));
    assert!(close(times(Direction::Rising), &[1.5 * PI, 3.5 * PI]));
    assert!(close(times(Direction::Either), &[0.5 * PI, 1.5 * PI, 2.5 * PI, 3.5 * PI]));
}

#[test]
fn a_zero_at_t0_is_not_a_crossing() {
    // g = xdot = -sin t is exactly zero at t0 = 0; its first crossing is at pi (rising).
    let velocity = |_t: f64, x: &Vector2<f64>| x[1];
    let x0 = Vector2::new(1.0, 0.0);
    let (_, hits) = solve_with_events(
        oscillator,
        0.0,
        x0,
        4.0,
        Event { g: velocity, direction: Direction::Either, stop_after: None },
        &opts(1e-12),
    )
    .unwrap();
    assert_eq!(hits.len(), 1);
    assert!((hits[0].t - PI).abs() < 1e-12, "{}", hits[0].t);
}

#[test]
fn events_work_backward_in_time() {
    // From t0 = 0 back to -4: x = cos t falls through zero at t = -pi/2 (the direction is the
    // sign change along the integration).
    let x0 = Vector2::new(1.0, 0.0);
    let o = opts(1e-12);
    let (sol, hits) = solve_with_events(
        oscillator,
        0.0,
        x0,
        -4.0,
        Event { g: position, direction: Direction::Falling, stop_after: Some(1) },
        &o,
    )
    .unwrap();
    assert!((hits[0].t + FRAC_PI_2).abs() < 1e-12, "{}", hits[0].t);
    assert_eq!(sol.t1(), hits[0].t);
    assert!((sol.state_at(-1.0).unwrap() - oscillator_exact(-1.0)).norm() < 1e-12);
    assert!(sol.state_at(-2.0).is_err());
    let (_, rising) = solve_with_events(
        oscillator,
        0.0,
        x0,
        -4.0,
        Event { g: position, direction: Direction::Rising, stop_after: None },
        &o,
    )
    .unwrap();
    assert!(rising.is_empty());
}

#[test]
fn stm_with_events_stops_at_the_half_period() {
    // From periapsis (on y = 0, ydot > 0) the first y = 0 crossing is apoapsis at T/2 = pi.
    let model = TwoBody { mu: 1.0 };
    let e = 0.7;
    let x0 = kepler_periapsis(e);
    let o = opts(1e-12);
    let y = |_t: f64, x: &Vec6| x[1];
    let (traj, hits) = propagate_stm_with_events(
        &model,
        0.0,
        x0,
        5.0,
        Event { g: y, direction: Direction::Falling, stop_after: Some(1) },
        &o,
    )
    .unwrap();
    assert_eq!(hits.len(), 1);
    let te = hits[0].t;
    println!("half period: t - pi = {:.1e}", te - PI);
    // The event time inherits the solution accuracy, ~1e-12 at this tolerance.
    assert!((te - PI).abs() < 1e-11, "{te}");
    assert_eq!(traj.solution.t1(), te);
    assert_eq!(traj.final_state(), hits[0].state);
    assert!((traj.final_state()[0] + (1.0 + e)).abs() < 1e-11);
    // Phi at the event equals an STM run to the event time.
    let direct = propagate_stm(&model, 0.0, x0, te, &o).unwrap();
    let rel = (traj.final_stm() - direct.final_stm()).norm() / direct.final_stm().norm();
    assert!(rel < 1e-10, "STM at event vs direct {rel:e}");

    let (sol, hits6) = propagate_with_events(
        &model,
        0.0,
        x0,
        5.0,
        Event { g: y, direction: Direction::Falling, stop_after: Some(1) },
        &o,
    )
    .unwrap();
    println!("6-state half period: t - pi = {:.1e}", hits6[0].t - PI);
    // The 6-state solve takes longer steps (no STM components in the error norm): its position
    // error ~5e-12 over |ydot| = 0.4 at apoapsis gives 1.4e-11 in the event time.
    assert!((hits6[0].t - PI).abs() < 3e-11);
    assert_eq!(sol.t1(), hits6[0].t);
}

// ---------------------------------------------------------------------------------------------
// Errors and edge cases
// ---------------------------------------------------------------------------------------------

#[test]
fn max_steps_exceeded_is_an_integration_error() {
    let o = Options { max_steps: 10, ..opts(1e-12) };
    let err = solve(oscillator, 0.0, Vector2::new(1.0, 0.0), 100.0, &o).unwrap_err();
    println!("{err}");
    assert!(matches!(err, Error::Integration { .. }), "{err:?}");
}

#[test]
fn non_finite_right_hand_side_is_an_integration_error() {
    // NaN from t = 1 on.
    let f = |t: f64, x: &Vector2<f64>, dx: &mut Vector2<f64>| {
        oscillator(t, x, dx);
        if t > 1.0 {
            dx[0] = f64::NAN;
        }
    };
    let err = solve(f, 0.0, Vector2::new(1.0, 0.0), 5.0, &opts(1e-12)).unwrap_err();
    println!("{err}");
    match err {
        Error::Integration { t, .. } => assert!((t - 1.0).abs() < 1e-6, "stopped at {t}"),
        e => panic!("{e:?}"),
    }
    // NaN at the very start.
    let g = |_t: f64, _x: &Vector2<f64>, dx: &mut Vector2<f64>| dx[0] = f64::NAN;
    let err = solve(g, 0.0, Vector2::new(1.0, 0.0), 5.0, &opts(1e-12)).unwrap_err();
    assert!(matches!(err, Error::Integration { t, .. } if t == 0.0), "{err:?}");
}

#[test]
fn state_at_outside_the_span_is_out_of_span() {
    let sol = solve(oscillator, 0.0, Vector2::new(1.0, 0.0), 3.0, &opts(1e-12)).unwrap();
    for t in [-0.1, 3.0001, f64::NAN] {
        let err = sol.state_at(t).unwrap_err();
        assert!(matches!(err, Error::OutOfSpan { t0, t1, .. } if t0 == 0.0 && t1 == 3.0));
    }
    // A few ulps of round-off at the ends are accepted.
    let x = sol.state_at(3.0 * (1.0 + 4.0 * f64::EPSILON)).unwrap();
    assert_eq!(x, *sol.final_state());
    assert!(sol.state_at(-1e-300).is_ok());
    // Backward span.
    let back = solve(oscillator, 3.0, Vector2::new(1.0, 0.0), 1.0, &opts(1e-12)).unwrap();
    assert!(back.state_at(2.0).is_ok());
    assert!(matches!(back.state_at(0.5), Err(Error::OutOfSpan { .. })));
    assert!(matches!(back.state_at(3.5), Err(Error::OutOfSpan { .. })));
}

#[test]
fn bad_input_is_rejected_and_an_empty_span_is_trivial() {
    let x0 = Vector2::new(1.0, 0.0);
    let invalid = |r: relmo::astro::Result<_>| matches!(r, Err(Error::InvalidInput { .. }));
    assert!(invalid(solve(oscillator, 0.0, x0, 1.0, &opts(0.0)).map(|_| ())));
    assert!(invalid(solve(oscillator, 0.0, x0, 1.0, &opts(-1e-9)).map(|_| ())));
    assert!(invalid(solve(oscillator, 0.0, x0, 1.0, &opts(f64::NAN)).map(|_| ())));
    assert!(invalid(solve(oscillator, f64::NAN, x0, 1.0, &opts(1e-9)).map(|_| ())));
    assert!(invalid(solve(oscillator, 0.0, x0, f64::INFINITY, &opts(1e-9)).map(|_| ())));
    let nan_state = Vector2::new(f64::NAN, 0.0);
    assert!(invalid(solve(oscillator, 0.0, nan_state, 1.0, &opts(1e-9)).map(|_| ())));
    let o = Options { h_max: Some(0.0), ..opts(1e-9) };
    assert!(invalid(solve(oscillator, 0.0, x0, 1.0, &o).map(|_| ())));
    let empty = |_t: f64, _x: &DVector<f64>, _dx: &mut DVector<f64>| {};
    assert!(invalid(solve(empty, 0.0, DVector::zeros(0), 1.0, &opts(1e-9)).map(|_| ())));

    let mut calls = 0;
    let counting = |t: f64, x: &Vector2<f64>, dx: &mut Vector2<f64>| {
        calls += 1;
        oscillator(t, x, dx)
    };
    let sol = solve(counting, 2.0, x0, 2.0, &opts(1e-12)).unwrap();
    assert_eq!(calls, 0);
    assert_eq!((sol.t0(), sol.t1()), (2.0, 2.0));
    assert_eq!(*sol.final_state(), x0);
    assert_eq!(sol.state_at(2.0).unwrap(), x0);
    assert_eq!(sol.step_times(), vec![2.0]);
    assert!(matches!(sol.state_at(2.1), Err(Error::OutOfSpan { .. })));
}

#[test]
fn a_right_hand_side_changing_the_dimension_is_an_error_not_a_panic() {
    let shrink = |_t: f64, _x: &DVector<f64>, dx: &mut DVector<f64>| *dx = DVector::zeros(1);
    let r = solve(shrink, 0.0, DVector::from_element(2, 1.0), 1.0, &opts(1e-9));
    assert!(matches!(r, Err(Error::InvalidInput { .. })), "{r:?}");
    let mut calls = 0;
    let later = |t: f64, x: &DVector<f64>, dx: &mut DVector<f64>| {
        calls += 1;
        *dx = if calls > 30 { DVector::zeros(3) } else { -x };
        let _ = t;
    };
    let r = solve(later, 0.0, DVector::from_element(2, 1.0), 1.0, &opts(1e-9));
    assert!(matches!(r, Err(Error::InvalidInput { .. })), "{r:?}");
}

#[test]
fn h_max_and_h_initial_are_honoured() {
    let o = Options { h_max: Some(0.05), h_initial: Some(1e-3), ..opts(1e-8) };
    let sol = solve(oscillator, 0.0, Vector2::new(1.0, 0.0), 2.0, &o).unwrap();
    let times = sol.step_times();
    assert!((times[1] - 1e-3).abs() < 1e-18, "first step {}", times[1]);
    assert!(times.windows(2).all(|w| w[1] - w[0] <= 0.05 * (1.0 + 1e-12)));
    assert_eq!(*times.last().unwrap(), 2.0);
}
