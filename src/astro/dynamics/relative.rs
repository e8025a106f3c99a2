//! Linearised relative motion in the LVLH frame of a chief under any position-only gravity
//! model (two-body, J2), and the propagation of its state transition matrix along the chief.
//!
//! The plant (the general LVLH relative dynamics of B&S Ref. 20, linearised):
//! rho'' = C G C^T rho - 2 w x rho' - w' x rho - w x (w x rho), i.e.
//! A(t) = [[0, I], [-[w' x] - [w x]^2 + C G C^T, -2 [w x]]],
//! with G the inertial gravity gradient at the chief, C the inertial -> LVLH rotation and w, w'
//! the frame angular velocity and acceleration in LVLH components ([`Lvlh`]).

use crate::astro::dynamics::GravityModel;
use crate::astro::error::require_finite;
use crate::astro::frames::lvlh::Lvlh;
use crate::astro::integrate::{solve_stm, unpack_stm, Options, StmState, StmTrajectory};
use crate::astro::linalg::skew;
use crate::astro::{Mat3, Mat6, Result, Vec3, Vec6};

/// Tolerance (rtol = atol) of nonlinear truth runs: tighter than the default 1e-12 (the truth
/// is what linear models are held against).
pub const TRUTH_TOLERANCE: f64 = 1e-13;

/// The LVLH plant A from a chief frame and the inertial gravity gradient G at the chief:
/// A = [[0, I], [-[w' x] - [w x]^2 + C G C^T, -2 [w x]]].
pub fn plant_from_frame(frame: &Lvlh, gradient: &Mat3) -> Mat6 {
    let w = skew(&frame.omega);
    let wd = skew(&frame.omega_dot);
    let lower_left = frame.dcm * gradient * frame.dcm.transpose() - wd - w * w;
    let mut a = Mat6::zeros();
    a.fixed_view_mut::<3, 3>(0, 3).fill_with_identity();
    a.fixed_view_mut::<3, 3>(3, 0).copy_from(&lower_left);
    a.fixed_view_mut::<3, 3>(3, 3).copy_from(&(w * -2.0));
    a
}

/// The LVLH plant A(t) at a chief inertial state under `model` (see the module doc).
/// A degenerate chief (h = 0) gives non-finite entries.
pub fn plant_at<G: GravityModel + ?Sized>(model: &G, chief: &Vec6) -> Mat6 {
    let r = Vec3::new(chief[0], chief[1], chief[2]);
    let v = Vec3::new(chief[3], chief[4], chief[5]);
    let (a, g, j) = model.acceleration_gradient_jerk(&r, &v);
    plant_from_frame(&Lvlh::new_unchecked(&r, &v, &a, &j), &g)
}

/// Right-hand side of the 42-state system: chief (r, v) then Phi_lvlh column-major.
/// Allocation-free (static nalgebra types only).
pub fn lvlh_stm_rhs<G: GravityModel + ?Sized>(model: &G, x: &StmState, dx: &mut StmState) {
    let r = Vec3::new(x[0], x[1], x[2]);
    let v = Vec3::new(x[3], x[4], x[5]);
    let (a, g, j) = model.acceleration_gradient_jerk(&r, &v);
    let plant = plant_from_frame(&Lvlh::new_unchecked(&r, &v, &a, &j), &g);
    let dphi = plant * unpack_stm(x);
    dx[0] = v.x;
    dx[1] = v.y;
    dx[2] = v.z;
    dx[3] = a.x;
    dx[4] = a.y;
    dx[5] = a.z;
    dx.as_mut_slice()[6..].copy_from_slice(dphi.as_slice());
}

/// Propagate the chief under `model` together with the LVLH linear STM Phi_lvlh(t, t0)
/// (Phi' = A(t) Phi, Phi(t0) = I) from t0 to t1: the trajectory's state is the chief's
/// inertial state, its STM maps the LVLH relative state (rho, rho') from t0 to t.
pub fn propagate_lvlh_stm<G: GravityModel + ?Sized>(
    model: &G,
    t0: f64,
    chief0: &Vec6,
    t1: f64,
    opts: &Options,
) -> Result<StmTrajectory> {
    for k in 0..6 {
        require_finite("chief state", chief0[k])?;
    }
    require_finite("initial time", t0)?;
    require_finite("final time", t1)?;
    // Fail early with a clear error for a degenerate chief.
    Lvlh::from_chief(model, chief0)?;
    solve_stm(|_t, x, dx| lvlh_stm_rhs(model, x, dx), t0, chief0, t1, opts)
}
