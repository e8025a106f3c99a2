//! CR3BP core: libration points, the rotating-frame dynamics and its STM, the Elliott & Bosanac
//! LVLH frame (Eq. 7-13) and relative dynamics (Eq. 15-19), checked on a stable northern L2
//! halo (T = 9.504 d, Earth-Moon) corrected by `periodic::corrector` (`common::stable_l2_halo`).

use crate::common::stable_l2_halo;
use nalgebra::SVector;
use relmo::astro::constants::{cr3bp_system, EARTH_MOON, SUN_EARTH};
use relmo::astro::dynamics::cr3bp::{Cr3bp, Cr3bpModel};
use relmo::astro::dynamics::cr3bp_relative::{Cr3bpRelative, Vec12};
use relmo::astro::dynamics::Dynamics;
use relmo::astro::frames::cr3bp_lvlh::Cr3bpLvlh;
use relmo::astro::integrate::{self, Options};
use relmo::astro::{Error, Mat3, Mat6, Vec3, Vec6};

const MU: f64 = EARTH_MOON.mu;

fn em() -> Cr3bp {
    Cr3bp::new(MU).unwrap()
}

// ---------------------------------------------------------------------------------------------
// Integration helpers (everything below goes through relmo's DOP853).

fn opts(tol: f64) -> Options {
    Options::with_tol(tol, tol)
}

/// Final state of x' = f(x) from t0 to t1.
fn flow<const N: usize>(
    f: impl Fn(f64, &SVector<f64, N>, &mut SVector<f64, N>),
    t0: f64,
    x0: SVector<f64, N>,
    t1: f64,
    tol: f64,
) -> SVector<f64, N> {
    if t1 == t0 {
        return x0;
    }
    let sol = integrate::solve(
        |t, x: &SVector<f64, N>, dx: &mut SVector<f64, N>| f(t, x, dx),
        t0,
        x0,
        t1,
        &opts(tol),
    )
    .unwrap();
    *sol.final_state()
}

fn cr3bp_rhs(c: &Cr3bp) -> impl Fn(f64, &Vec6, &mut Vec6) + '_ {
    move |t, x, dx| *dx = c.derivative(t, x)
}

/// Rotating-frame state and STM at t1 (relmo's propagate_stm).
fn stm_flow(c: &Cr3bp, x0: Vec6, t1: f64, tol: f64) -> (Vec6, Mat6) {
    let tr = integrate::propagate_stm(c, 0.0, x0, t1, &opts(tol)).unwrap();
    (tr.final_state(), tr.final_stm())
}

// ---------------------------------------------------------------------------------------------
// Libration points and the rotating-frame model

#[test]
fn libration_points_zero_the_pseudo_potential_gradient() {
    // Tolerance 1e-14: the Newton on the quintic stops at |dgamma| < 1e-15 and |dU/dx / dx| <= 9
    // near L1/L2 for Earth-Moon; the rest is round-off of O(1) terms.
    let mut worst: f64 = 0.0;
    for mu in [MU, SUN_EARTH.mu, 0.5, 1e-7] {
        let c = Cr3bp::new(mu).unwrap();
        for (k, l) in c.libration_points().unwrap().iter().enumerate() {
            let g = c.pseudo_potential_gradient(l).norm();
            worst = worst.max(g);
            assert!(g < 1e-14, "mu = {mu}: |grad U(L{})| = {g:e}", k + 1);
        }
    }
    println!("max |grad U(L_k)| over 4 mass ratios: {worst:e}");
    // Literature (Szebehely; Koon, Lo, Marsden & Ross), 6 printed decimals.
    let l = em().libration_points().unwrap();
    println!("Earth-Moon L1 {:.15}, L2 {:.15}, L3 {:.15}", l[0].x, l[1].x, l[2].x);
    assert!((l[0].x - 0.836915).abs() < 1e-6, "L1 x = {}", l[0].x);
    assert!((l[1].x - 1.155682).abs() < 1e-6, "L2 x = {}", l[1].x);
    assert!((l[2].x + 1.005063).abs() < 1e-6, "L3 x = {}", l[2].x);
    assert!((l[3] - Vec3::new(0.5 - MU, 0.75f64.sqrt(), 0.0)).norm() < 1e-15);
    assert_eq!(
        em().libration_point(6).unwrap_err().to_string(),
        "invalid libration point: L6: must be 1..=5"
    );
}

#[test]
fn variational_matrix_matches_finite_differences() {
    // Central differences, step 1e-6: truncation ~ 1e-12 * f''' and round-off ~ 1e-16 / 1e-6.
    let c = em();
    let x = Vec6::new(1.08, 0.02, 0.19, 0.01, -0.19, 0.03);
    let a = c.jacobian(0.0, &x);
    let h = 1e-6;
    let mut fd = Mat6::zeros();
    for j in 0..6 {
        let mut e = Vec6::zeros();
        e[j] = h;
        fd.set_column(
            j,
            &((c.derivative(0.0, &(x + e)) - c.derivative(0.0, &(x - e))) / (2.0 * h)),
        );
    }
    assert!((a - fd).norm() < 1e-8, "|A - FD| = {:e}", (a - fd).norm());
    // Hessian of U vs differences of its gradient, and the gradient vs differences of U.
    let r = Vec3::new(x[0], x[1], x[2]);
    for j in 0..3 {
        let mut e = Vec3::zeros();
        e[j] = h;
        let dg = (c.pseudo_potential_gradient(&(r + e)) - c.pseudo_potential_gradient(&(r - e)))
            / (2.0 * h);
        assert!((c.pseudo_potential_hessian(&r).column(j) - dg).norm() < 1e-8);
        let du = (c.pseudo_potential(&(r + e)) - c.pseudo_potential(&(r - e))) / (2.0 * h);
        assert!((c.pseudo_potential_gradient(&r)[j] - du).abs() < 1e-8);
    }
    // The right symplectic form of (x, y, z, xdot, ydot, zdot) makes A infinitesimally
    // symplectic: A^T J + J A = 0 (see `rotating_symplectic_form`).
    let j = rotating_symplectic_form();
    assert!((a.transpose() * j + j * a).norm() < 1e-12);
}

/// The symplectic form of the rotating-frame coordinates x = (r, v). The canonical momenta are
/// p = v + z-hat x r = (xdot - y, ydot + x, zdot), so (r, p) = K x with K = [[I, 0], [W, I]],
/// W = [z-hat x] = [[0, -1, 0], [1, 0, 0], [0, 0, 0]]. Phi_can = K Phi K^-1 preserves
/// J0 = [[0, I], [-I, 0]], hence Phi^T J Phi = J with
/// J = K^T J0 K = [[W - W^T, I], [-I, 0]] = [[2W, I], [-I, 0]].
fn rotating_symplectic_form() -> Mat6 {
    let mut j = Mat6::zeros();
    j.fixed_view_mut::<3, 3>(0, 3).copy_from(&Mat3::identity());
    j.fixed_view_mut::<3, 3>(3, 0).copy_from(&(-Mat3::identity()));
    j[(0, 1)] = -2.0;
    j[(1, 0)] = 2.0;
    j
}

#[test]
fn stable_halo_has_all_monodromy_eigenvalues_on_the_unit_circle() {
    let (x0, t) = stable_l2_halo();
    println!(
        "stable northern L2 halo: x0 = {:.15?}, T = {t:.15} TU = {:.6} d",
        x0.as_slice(),
        t * EARTH_MOON.tu / 86_400.0
    );
    assert!(x0[2] > 0.0 && x0[0] > 1.0, "northern halo at apolune expected, got {x0:?}");
    let (xf, m) = stm_flow(&em(), x0, t, 1e-13);
    // Periodic to the corrector's 1e-12 residual amplified by the half-period map.
    assert!((xf - x0).norm() < 1e-9, "|x(T) - x0| = {:e}", (xf - x0).norm());
    let ev = m.complex_eigenvalues();
    println!("monodromy eigenvalues: {ev:?}");
    // The trivial pair at 1 is a Jordan block: it splits by ~sqrt(eps * |M|), hence 1e-5.
    for l in ev.iter() {
        assert!((l.norm() - 1.0).abs() < 1e-5, "|lambda| = {} for {l}", l.norm());
    }
    // Two non-trivial (center) pairs: arg(lambda) / T = 1.2516 and 0.7604 (REPRO.md at 9.504 d).
    let mut w: Vec<f64> = ev.iter().filter(|l| l.im > 1e-3).map(|l| l.arg() / t).collect();
    w.sort_by(|a, b| b.partial_cmp(a).unwrap());
    println!("center frequencies arg(lambda)/T = {w:?}");
    assert_eq!(w.len(), 2);
    assert!((w[0] - 1.2516).abs() < 5e-4 && (w[1] - 0.7604).abs() < 5e-4, "{w:?}");
}

#[test]
fn jacobi_constant_is_conserved_over_one_period() {
    // 1e-12: DOP853 at rtol = atol = 1e-13 keeps C to a few 1e-13 over one stable period.
    let c = em();
    let (x0, t) = stable_l2_halo();
    let c0 = c.jacobi(&x0);
    let sol = integrate::propagate(&c, 0.0, x0, t, &opts(1e-13)).unwrap();
    let mut worst: f64 = 0.0;
    for k in 0..=200 {
        let x = sol.state_at(t * k as f64 / 200.0).unwrap();
        worst = worst.max((c.jacobi(&x) - c0).abs());
    }
    println!("Jacobi C = {c0:.15}, max |C(t) - C0| over one period = {worst:e}");
    assert!(worst < 1e-12);
}

#[test]
fn stm_is_symplectic_and_matches_central_differences() {
    let c = em();
    let (x0, t) = stable_l2_halo();
    let j = rotating_symplectic_form();
    let tr = integrate::propagate_stm(&c, 0.0, x0, t, &opts(1e-13)).unwrap();
    let mut worst: f64 = 0.0;
    for k in 1..=20 {
        let phi = tr.stm_at(t * k as f64 / 20.0).unwrap();
        worst = worst.max((phi.transpose() * j * phi - j).norm());
    }
    println!("max ||Phi^T J Phi - J|| over one period = {worst:e}");
    // 1e-9: integration error of Phi (|Phi| ~ 1e2-1e3) at tolerance 1e-13.
    assert!(worst < 1e-9);
    // The canonical form J0 is NOT preserved (the Coriolis term): a sanity check of the claim.
    let mut j0 = Mat6::zeros();
    j0.fixed_view_mut::<3, 3>(0, 3).copy_from(&Mat3::identity());
    j0.fixed_view_mut::<3, 3>(3, 0).copy_from(&(-Mat3::identity()));
    let m = tr.final_stm();
    assert!((m.transpose() * j0 * m - j0).norm() > 1e-3);

    // Central differences of the flow, step 1e-6 (truncation ~1e-12 |d3x/dx0^3|, integration
    // noise ~1e-14 / 1e-6): columns agree to 1e-7 relative.
    let h = 1e-6;
    let mut worst_rel: f64 = 0.0;
    for jcol in 0..6 {
        let mut e = Vec6::zeros();
        e[jcol] = h;
        let xp = flow(cr3bp_rhs(&c), 0.0, x0 + e, t, 1e-14);
        let xm = flow(cr3bp_rhs(&c), 0.0, x0 - e, t, 1e-14);
        let fd = (xp - xm) / (2.0 * h);
        let rel = (fd - m.column(jcol)).norm() / m.column(jcol).norm();
        worst_rel = worst_rel.max(rel);
    }
    println!("STM vs central differences over one period: max column relative error {worst_rel:e}");
    assert!(worst_rel < 1e-7);
}

// ---------------------------------------------------------------------------------------------
// The E&B LVLH frame

/// Rotation from rotating to inertial components at time t (phi = t, phi(0) = 0, E&B Eq. 5).
fn rot_to_inertial(t: f64) -> Mat3 {
    let (s, c) = t.sin_cos();
    Mat3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

/// Fourth-order central difference of an inertial-component vector function along the
/// trajectory: (-u(2h) + 8u(h) - 8u(-h) + u(-2h)) / 12h.
fn d_dt(u: impl Fn(f64) -> Vec3, t: f64, h: f64) -> Vec3 {
    (-u(t + 2.0 * h) + 8.0 * u(t + h) - 8.0 * u(t - h) + u(t - 2.0 * h)) / (12.0 * h)
}

/// A quantity read off the frame.
type Getter = Box<dyn Fn(&Cr3bpLvlh) -> Vec3>;

#[test]
fn lvlh_kinematics_match_finite_differences_along_the_halo() {
    // Every E&B formula of Eq. 3 and 7-13 against differences of the previous one along the
    // integrated halo, in inertial components: v = d r_2t/dt, a (Eq. 3) = dv/dt, jerk (Eq. 12)
    // = da/dt, h-dot = dh/dt, omega (Eq. 10) from d o_k/dt = omega x o_k, omega-dot (Eq. 11)
    // = d omega/dt. Differences of 4th order with h = 2.5e-4 TU (truncation ~h^4 u^(5): 2.6e-8
    // near perilune at h = 1e-3, hence the smaller step; states from separate flows at
    // tolerance 1e-14, noise ~1e-14 / h).
    let c = em();
    let (x0, t) = stable_l2_halo();
    let h = 2.5e-4;
    let mut worst = [0.0f64; 8];
    let mut printed_eq11_err: f64 = 0.0;
    for k in 0..16 {
        let tk = t * (k as f64 + 0.5) / 16.0;
        let xk = flow(cr3bp_rhs(&c), 0.0, x0, tk, 1e-14);
        let frame_at = |s: f64| -> (Cr3bpLvlh, Mat3) {
            let x = flow(cr3bp_rhs(&c), tk, xk, s, 1e-14);
            (Cr3bpLvlh::new(&c, &x).unwrap(), rot_to_inertial(s))
        };
        let f0 = Cr3bpLvlh::new(&c, &xk).unwrap();
        let n0 = rot_to_inertial(tk);
        let checks: [(Getter, Vec3); 8] = [
            (Box::new(|f| f.r), f0.v),
            (Box::new(|f| f.v), f0.a),
            (Box::new(|f| f.a), f0.jerk),
            (Box::new(|f| f.h), f0.hdot),
            (Box::new(|f| f.o_r), f0.omega.cross(&f0.o_r)),
            (Box::new(|f| f.o_theta), f0.omega.cross(&f0.o_theta)),
            (Box::new(|f| f.o_h), f0.omega.cross(&f0.o_h)),
            (Box::new(|f| f.omega), f0.omega_dot),
        ];
        // The printed Eq. 11 (a . o_h where the jerk belongs) against the same differences.
        let printed_eq11 = f0.hdot / f0.r.norm_squared()
            - 2.0 * f0.r.dot(&f0.v) * f0.h / f0.r.norm_squared().powi(2)
            + (f0.v / f0.h.norm() - f0.r * f0.h.dot(&f0.hdot) / f0.h.norm().powi(3))
                * f0.a.dot(&f0.o_h)
            + f0.r / f0.h.norm() * (f0.a.dot(&f0.o_h) + f0.a.dot(&f0.omega.cross(&f0.o_h)));
        printed_eq11_err = printed_eq11_err.max((printed_eq11 - f0.omega_dot).norm());
        for (i, (get, analytic)) in checks.iter().enumerate() {
            let fd = d_dt(
                |s| {
                    let (f, n) = frame_at(s);
                    n * get(&f)
                },
                tk,
                h,
            );
            let err = (fd - n0 * analytic).norm() / analytic.norm().max(1.0);
            worst[i] = worst[i].max(err);
        }
    }
    println!("FD check [v, a(Eq.3), jerk(Eq.12), hdot, o_r, o_theta, o_h (Eq.10), omega_dot (Eq.11)]: {worst:?}");
    for (i, w) in worst.iter().enumerate() {
        assert!(*w < 1e-8, "check {i}: {w:e}");
    }
    // The printed forms fail the same differences: Eq. 10 with h-dot / r^2 in place of h / r^2,
    // Eq. 11 with a . o_h in place of jerk . o_h.
    let f = Cr3bpLvlh::new(&c, &x0).unwrap();
    let printed_eq10 = f.hdot / f.r.norm_squared() + f.r / f.h.norm() * f.a.dot(&f.o_h);
    println!("printed Eq. 10 off by {:e}, printed Eq. 11 off by up to {printed_eq11_err:e} (|omega| = {:e})", (printed_eq10 - f.omega).norm(), f.omega.norm());
    assert!((printed_eq10 - f.omega).norm() > 1e-2);
    assert!(printed_eq11_err > 1e-2);
}

#[test]
fn chaser_state_round_trips_through_the_lvlh_state() {
    // Round trip to 1e-12 (relative to the state, round-off of two 3x3 rotations).
    let c = em();
    let (x0, t) = stable_l2_halo();
    let mut worst: f64 = 0.0;
    for k in 0..8 {
        let xt = flow(cr3bp_rhs(&c), 0.0, x0, t * k as f64 / 8.0, 1e-12);
        let f = Cr3bpLvlh::new(&c, &xt).unwrap();
        let xc = xt + Vec6::new(1e-4, -5e-5, 8e-5, 2e-4, 1e-4, -3e-4);
        let q = f.relative_state(&xc);
        worst = worst.max((f.chaser_state(&q) - xc).norm());
        // The linear maps agree with the affine ones and invert each other.
        assert!((f.rotating_to_lvlh() * (xc - xt) - q).norm() < 1e-15);
        assert!((f.lvlh_to_rotating() * f.rotating_to_lvlh() - Mat6::identity()).norm() < 1e-13);
        // The LVLH axes are orthonormal and o_r points away from P2.
        assert!((f.rotation() * f.rotation().transpose() - Mat3::identity()).norm() < 1e-14);
    }
    assert!(worst < 1e-12, "{worst:e}");
}

// ---------------------------------------------------------------------------------------------
// E&B relative dynamics

#[test]
fn nonlinear_relative_eom_matches_two_propagated_spacecraft() {
    // Chaser ~50 km from the target (position offset ~1.3e-4 LU) with ~1.4 cm/s relative velocity;
    // truth = target and chaser propagated separately in the CR3BP (tolerance 1e-14) and mapped
    // into the LVLH frame; the E&B 12-state system integrated at 1e-14 as well.
    let c = em();
    let rel = Cr3bpRelative::new(MU).unwrap();
    let (x0, t) = stable_l2_halo();
    let lu = EARTH_MOON.lu;
    let xc0 = x0 + Vec6::new(30.0 / lu, -25.0 / lu, 30.0 / lu, 1e-5, -5e-6, 8e-6);
    let f0 = Cr3bpLvlh::new(&c, &x0).unwrap();
    let q0 = f0.relative_state(&xc0);
    let tr = rel.propagate(0.0, x0, q0, t, &opts(1e-14)).unwrap();
    let mut worst_pos: f64 = 0.0;
    let mut worst_vel: f64 = 0.0;
    let mut max_rho: f64 = 0.0;
    let n = 40;
    let (mut xt, mut xc) = (x0, xc0);
    for k in 1..=n {
        let (ta, tb) = (t * (k - 1) as f64 / n as f64, t * k as f64 / n as f64);
        xt = flow(cr3bp_rhs(&c), ta, xt, tb, 1e-14);
        xc = flow(cr3bp_rhs(&c), ta, xc, tb, 1e-14);
        let f = Cr3bpLvlh::new(&c, &xt).unwrap();
        let q_truth = f.relative_state(&xc);
        let q = tr.relative_at(tb).unwrap();
        worst_pos = worst_pos.max((q - q_truth).fixed_rows::<3>(0).norm() * lu);
        worst_vel = worst_vel.max((q - q_truth).fixed_rows::<3>(3).norm() * lu / EARTH_MOON.tu);
        max_rho = max_rho.max(q.fixed_rows::<3>(0).norm() * lu);
        assert!((tr.target_at(tb).unwrap() - xt).norm() < 1e-10);
    }
    println!("relative EOM vs differenced truth over one period: max |drho| = {worst_pos:e} km, max |drho'| = {worst_vel:e} km/s (max |rho| = {max_rho:.1} km)");
    // Budget 1e-6 km: the differencing error of two states of size 1 LU (384400 km) at
    // tolerance 1e-14 (4e-9 km per unit error) accumulated over one period.
    assert!(worst_pos < 1e-6, "{worst_pos:e} km");
    assert!(max_rho > 10.0 && max_rho < 1000.0);
}

#[test]
fn plant_matches_finite_differences_of_the_relative_rhs() {
    // E&B Eq. 19: A = dq'/dq at q = 0, central differences with step 1e-7 (the RHS is smooth in
    // q; truncation 1e-14 |q'''|, round-off ~1e-16 / 1e-7 of O(1) terms).
    let c = em();
    let rel = Cr3bpRelative::new(MU).unwrap();
    let (x0, t) = stable_l2_halo();
    let mut worst: f64 = 0.0;
    for k in 0..8 {
        let xt = flow(cr3bp_rhs(&c), 0.0, x0, t * k as f64 / 8.0, 1e-12);
        let a = rel.plant(&xt);
        assert!(rel.relative_derivative(&xt, &Vec6::zeros()).norm() == 0.0);
        let h = 1e-7;
        let mut fd = Mat6::zeros();
        for j in 0..6 {
            let mut e = Vec6::zeros();
            e[j] = h;
            fd.set_column(
                j,
                &((rel.relative_derivative(&xt, &e) - rel.relative_derivative(&xt, &(-e)))
                    / (2.0 * h)),
            );
        }
        worst = worst.max((a - fd).norm() / a.norm());
    }
    println!("plant vs FD of the relative RHS: max relative error {worst:e}");
    assert!(worst < 1e-7);
}

#[test]
fn linear_relative_stm_matches_the_rotating_stm_mapped_to_lvlh() {
    // Two independent computations: E&B Eq. 18 with the plant of Eq. 19 (42 states), and the
    // rotating-frame STM mapped with the exact linear map T(t): Phi_q = T(t) Phi_rot T(0)^-1.
    let c = em();
    let rel = Cr3bpRelative::new(MU).unwrap();
    let (x0, t) = stable_l2_halo();
    let lin = rel.propagate_stm(0.0, x0, t, &opts(1e-13)).unwrap();
    let rot = integrate::propagate_stm(&c, 0.0, x0, t, &opts(1e-13)).unwrap();
    let t0_inv = Cr3bpLvlh::new(&c, &x0).unwrap().lvlh_to_rotating();
    let mut worst: f64 = 0.0;
    for k in 1..=20 {
        let tk = t * k as f64 / 20.0;
        let xt = rot.state_at(tk).unwrap();
        let mapped =
            Cr3bpLvlh::new(&c, &xt).unwrap().rotating_to_lvlh() * rot.stm_at(tk).unwrap() * t0_inv;
        let phi = lin.stm_at(tk).unwrap();
        worst = worst.max((phi - mapped).norm() / phi.norm());
        assert!((lin.state_at(tk).unwrap() - xt).norm() < 1e-10);
    }
    println!("relative STM (Eq. 18-19) vs mapped rotating STM: max relative difference {worst:e}");
    // 1e-9: both integrated at 1e-13; the mapping is exact.
    assert!(worst < 1e-9);
    // The monodromy of q has the same eigenvalues (similar matrices at a periodic target).
    let m = lin.final_stm();
    let det = m.determinant();
    assert!((det - 1.0).abs() < 1e-8, "det M = {det}");
}

#[test]
fn relative_rhs_stacks_the_target_and_eq_15_and_is_autonomous() {
    // The 12-state RHS is the 6-state target RHS stacked over Eq. 15-16 (used with `solve`).
    let c = em();
    let rel = Cr3bpRelative::new(MU).unwrap();
    let (x0, _) = stable_l2_halo();
    let q = Vec6::new(1e-4, 2e-5, -3e-5, 1e-4, 0.0, 2e-4);
    let mut x = Vec12::zeros();
    x.fixed_rows_mut::<6>(0).copy_from(&x0);
    x.fixed_rows_mut::<6>(6).copy_from(&q);
    let (mut d1, mut d2) = (Vec12::zeros(), Vec12::zeros());
    rel.rhs(0.0, &x, &mut d1);
    rel.rhs(7.0, &x, &mut d2);
    assert_eq!(d1, d2);
    assert_eq!(d1.fixed_rows::<6>(0).into_owned(), c.derivative(0.0, &x0));
    assert_eq!(d1.fixed_rows::<6>(6).into_owned(), rel.relative_derivative(&x0, &q));
}

// ---------------------------------------------------------------------------------------------
// Systems, units and errors

#[test]
fn systems_convert_units_and_reject_bad_parameters() {
    let em = Cr3bpModel::by_name("Earth-Moon").unwrap();
    assert_eq!(em.system, cr3bp_system("earth-moon").unwrap());
    assert!((em.tu_to_days(1.0) - 4.34248).abs() < 5e-6, "1 TU = {} d", em.tu_to_days(1.0));
    assert!((em.days_to_tu(em.tu_to_days(2.1886)) - 2.1886).abs() < 1e-15);
    assert!((em.lu_to_km(em.km_to_lu(1234.5)) - 1234.5).abs() < 1e-12);
    assert!((em.tu_to_s(em.s_to_tu(86_400.0)) - 86_400.0).abs() < 1e-9);
    assert!((em.vu() - 384_400.0 / 375_190.25).abs() < 1e-15);
    assert!((em.vu_to_kms(em.kms_to_vu(1.0)) - 1.0).abs() < 1e-15);
    let x = Vec6::new(1.08, 0.0, 0.2, 0.0, -0.19, 0.0);
    let xd = em.state_to_km(&x);
    assert!((xd[0] - 1.08 * 384_400.0).abs() < 1e-9 && (xd[4] + 0.19 * em.vu()).abs() < 1e-15);
    assert!((em.state_from_km(&xd) - x).norm() < 1e-15);
    assert_eq!(em.derivative(0.0, &x), em.dynamics.derivative(0.0, &x));

    let err = Cr3bpModel::by_name("earth-mars").unwrap_err().to_string();
    assert!(
        err.contains("earth-mars")
            && err.contains("earth-moon")
            && err.contains("sun-earth")
            && err.contains("jupiter-europa"),
        "{err}"
    );
    for mu in [0.0, -0.1, 0.6, f64::NAN, f64::INFINITY] {
        let e = Cr3bp::new(mu).unwrap_err();
        assert!(matches!(e, Error::InvalidInput { name: "mass ratio mu", .. }), "{e}");
        assert!(Cr3bpModel::custom(mu, 384_400.0, 375_190.25).is_err());
        assert!(Cr3bpRelative::new(mu).is_err());
    }
    assert_eq!(
        Cr3bp::new(0.6).unwrap_err().to_string(),
        "invalid mass ratio mu: mu = 0.6 must satisfy 0 < mu <= 0.5"
    );
    assert!(Cr3bp::new(0.5).is_ok());
    assert_eq!(
        Cr3bpModel::custom(0.01, 0.0, 1.0).unwrap_err().to_string(),
        "invalid length unit lu (km): 0 must be > 0"
    );
    assert_eq!(
        Cr3bpModel::custom(0.01, 1.0, -2.0).unwrap_err().to_string(),
        "invalid time unit tu (s): -2 must be > 0"
    );
    assert!(Cr3bpModel::custom(0.01, f64::NAN, 1.0).is_err());
    let m = Cr3bpModel::custom(0.01, 1000.0, 10.0).unwrap();
    assert_eq!(m.system.name, "custom");
    assert!((m.vu() - 100.0).abs() < 1e-12);

    // The LVLH frame is undefined at P2 and for motion radial to P2.
    let c = Cr3bp::new(MU).unwrap();
    let at_p2 = Vec6::new(1.0 - MU, 0.0, 0.0, 0.0, 0.1, 0.0);
    assert!(matches!(Cr3bpLvlh::new(&c, &at_p2), Err(Error::Singular { .. })));
    // Radial inertial motion: v_rot = -z x r_2t + k r_2t gives h_2t = 0.
    let r = Vec3::new(0.1, 0.05, 0.02);
    let v = -Vec3::z().cross(&r) + 0.3 * r;
    let radial = Vec6::new(1.0 - MU + r.x, r.y, r.z, v.x, v.y, v.z);
    assert!(matches!(Cr3bpLvlh::new(&c, &radial), Err(Error::Singular { .. })));
    assert!(Cr3bpLvlh::new(&c, &Vec6::repeat(f64::NAN)).is_err());
}
