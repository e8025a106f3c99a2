//! Relative motion of a chaser about a CR3BP target in the E&B LVLH frame (Elliott & Bosanac
//! Eq. 14-20): the nonlinear relative EOM integrated with the target (12 states), the
//! linearised plant A(target) of Eq. 19, the linear relative STM along the target, and the
//! Jacobian and STM of the nonlinear relative motion along the chaser (for shooting, Eq.
//! 52-57).
//!
//! State layouts: 12-state = (target rotating-frame state x_t, q = (rho, rho')), q in LVLH
//! components with rho' the derivative seen in the LVLH frame ([`Cr3bpLvlh`]);
//! the STM trajectory (x_t, Phi column-major, [`StmTrajectory`]) with Phi(t, t0) the STM of q.
//!
//! Reading of the OCR text (verified numerically, tests/cr3bp_core.rs): Eq. 17 prints
//! q = [rho; rho], meaning q = [rho; rho'] (the LVLH-frame derivative); Eq. 18 prints
//! [Phi] = [A][Phi], meaning Phi' = A Phi; Eq. 19's "q_t = 0" means q = 0 (the target itself).
//! Eq. 14-16 hold as printed.

use crate::astro::dynamics::cr3bp::Cr3bp;
use crate::astro::dynamics::Dynamics;
use crate::astro::frames::cr3bp_lvlh::Cr3bpLvlh;
use crate::astro::integrate::{
    solve, solve_stm, unpack_state, unpack_stm, Options, Solution, StmState, StmTrajectory,
};
use crate::astro::linalg::skew;
use crate::astro::{Mat3, Mat6, Result, Vec3, Vec6};
use nalgebra::SVector;

/// 12-state: target rotating-frame state, then the LVLH relative state q.
pub type Vec12 = SVector<f64, 12>;
/// 48-state: target (6), q (6), d q / d q0 column-major (36).
type Vec48 = SVector<f64, 48>;

/// The E&B relative dynamics about a target governed by the CR3BP with mass ratio `mu`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cr3bpRelative {
    /// The target's (and chaser's) dynamics.
    pub cr3bp: Cr3bp,
}

impl Cr3bpRelative {
    /// Relative dynamics for mass ratio `mu` (validated as in [`Cr3bp::new`]).
    pub fn new(mu: f64) -> Result<Self> {
        Ok(Cr3bpRelative { cr3bp: Cr3bp::new(mu)? })
    }

    /// E&B Eq. 15-16: q' = (rho', rho'') for the target state `target` (rotating frame) and
    /// LVLH relative state `q`, with rho'' = rho-ddot - omega-dot x rho - 2 omega x rho' -
    /// omega x (omega x rho) and rho-ddot the difference of the Eq. 3 accelerations (equal to
    /// the difference of the barycentric Eq. 1 accelerations: the P2 terms cancel).
    /// Does not allocate.
    pub fn relative_derivative(&self, target: &Vec6, q: &Vec6) -> Vec6 {
        let f = Cr3bpLvlh::from_target_unchecked(&self.cr3bp, target);
        Self::relative_derivative_in(&self.cr3bp, &f, target, q)
    }

    fn relative_derivative_in(cr3bp: &Cr3bp, f: &Cr3bpLvlh, target: &Vec6, q: &Vec6) -> Vec6 {
        let c = f.rotation();
        let ct = c.transpose();
        let rho = ct * Vec3::new(q[0], q[1], q[2]);
        let rho_p = ct * Vec3::new(q[3], q[4], q[5]);
        let rt = Vec3::new(target[0], target[1], target[2]);
        // E&B Eq. 16.
        let rho_ddot = cr3bp.gravity(&(rt + rho)) - cr3bp.gravity(&rt);
        let w = f.omega;
        // E&B Eq. 15.
        let rho_pp =
            rho_ddot - f.omega_dot.cross(&rho) - 2.0 * w.cross(&rho_p) - w.cross(&w.cross(&rho));
        let a = c * rho_pp;
        Vec6::new(q[3], q[4], q[5], a.x, a.y, a.z)
    }

    /// The 12-state right-hand side (target, then q) for [`solve`]: autonomous, allocation-free.
    pub fn rhs(&self, _t: f64, x: &Vec12, dx: &mut Vec12) {
        let target = x.fixed_rows::<6>(0).into_owned();
        let q = x.fixed_rows::<6>(6).into_owned();
        let f = Cr3bpLvlh::from_target_unchecked(&self.cr3bp, &target);
        dx.fixed_rows_mut::<6>(0).copy_from(&self.cr3bp.derivative(0.0, &target));
        dx.fixed_rows_mut::<6>(6).copy_from(&Self::relative_derivative_in(
            &self.cr3bp,
            &f,
            &target,
            &q,
        ));
    }

    /// E&B Eq. 19: the plant A = dq'/dq at q = 0 for the target state `target`, in LVLH
    /// components: [[0, I], [C (G - [omega-dot x] - [omega x]^2) C^T, -2 C [omega x] C^T]] with
    /// G the gravity gradient at the target and C the rotating-to-LVLH rotation.
    pub fn plant(&self, target: &Vec6) -> Mat6 {
        let f = Cr3bpLvlh::from_target_unchecked(&self.cr3bp, target);
        Self::plant_in(&self.cr3bp, &f, target)
    }

    fn plant_in(cr3bp: &Cr3bp, f: &Cr3bpLvlh, target: &Vec6) -> Mat6 {
        let c = f.rotation();
        let rt = Vec3::new(target[0], target[1], target[2]);
        let w = skew(&f.omega);
        let a21: Mat3 =
            c * (cr3bp.gravity_gradient(&rt) - skew(&f.omega_dot) - w * w) * c.transpose();
        let a22: Mat3 = -2.0 * c * w * c.transpose();
        let mut a = Mat6::zeros();
        a.fixed_view_mut::<3, 3>(0, 3).copy_from(&Mat3::identity());
        a.fixed_view_mut::<3, 3>(3, 0).copy_from(&a21);
        a.fixed_view_mut::<3, 3>(3, 3).copy_from(&a22);
        a
    }

    /// The 42-state right-hand side (target, then Phi column-major) of E&B Eq. 18,
    /// Phi' = A(target) Phi. Allocation-free.
    pub fn stm_rhs(&self, _t: f64, x: &StmState, dx: &mut StmState) {
        let target = unpack_state(x);
        let f = Cr3bpLvlh::from_target_unchecked(&self.cr3bp, &target);
        let a = Self::plant_in(&self.cr3bp, &f, &target);
        let dphi = a * unpack_stm(x);
        dx.fixed_rows_mut::<6>(0).copy_from(&self.cr3bp.derivative(0.0, &target));
        dx.fixed_rows_mut::<36>(6).copy_from_slice(dphi.as_slice());
    }

    /// The Jacobian of the E&B relative EOM (Eq. 15-16) with respect to q at any relative
    /// state: [[0, I], [C (G(r_t + rho) - [omega-dot x] - [omega x]^2) C^T, -2 C [omega x]
    /// C^T]], the plant of Eq. 19 with the gravity gradient taken at the chaser.
    pub fn jacobian(&self, target: &Vec6, q: &Vec6) -> Mat6 {
        let f = Cr3bpLvlh::from_target_unchecked(&self.cr3bp, target);
        Self::jacobian_in(&self.cr3bp, &f, target, q)
    }

    fn jacobian_in(cr3bp: &Cr3bp, f: &Cr3bpLvlh, target: &Vec6, q: &Vec6) -> Mat6 {
        let c = f.rotation();
        let ct = c.transpose();
        let rt = Vec3::new(target[0], target[1], target[2]);
        let rho = ct * Vec3::new(q[0], q[1], q[2]);
        let w = skew(&f.omega);
        let a21: Mat3 = c * (cr3bp.gravity_gradient(&(rt + rho)) - skew(&f.omega_dot) - w * w) * ct;
        let a22: Mat3 = -2.0 * c * w * ct;
        let mut a = Mat6::zeros();
        a.fixed_view_mut::<3, 3>(0, 3).copy_from(&Mat3::identity());
        a.fixed_view_mut::<3, 3>(3, 0).copy_from(&a21);
        a.fixed_view_mut::<3, 3>(3, 3).copy_from(&a22);
        a
    }

    /// Propagate the chaser with the STM of its nonlinear relative motion (48 states: target,
    /// q, then d q / d q0 column-major): q(t1) and d q(t1) / d q(t0).
    pub fn propagate_with_stm(
        &self,
        t0: f64,
        target0: Vec6,
        q0: Vec6,
        t1: f64,
        opts: &Options,
    ) -> Result<(Vec6, Mat6)> {
        let mut x0 = Vec48::zeros();
        x0.fixed_rows_mut::<6>(0).copy_from(&target0);
        x0.fixed_rows_mut::<6>(6).copy_from(&q0);
        x0.fixed_rows_mut::<36>(12).copy_from_slice(Mat6::identity().as_slice());
        let rhs = |_t: f64, x: &Vec48, dx: &mut Vec48| {
            let target = x.fixed_rows::<6>(0).into_owned();
            let q = x.fixed_rows::<6>(6).into_owned();
            let mut x12 = Vec12::zeros();
            x12.fixed_rows_mut::<6>(0).copy_from(&target);
            x12.fixed_rows_mut::<6>(6).copy_from(&q);
            let mut d12 = Vec12::zeros();
            self.rhs(0.0, &x12, &mut d12);
            let f = Cr3bpLvlh::from_target_unchecked(&self.cr3bp, &target);
            let a = Self::jacobian_in(&self.cr3bp, &f, &target, &q);
            let phi = Mat6::from_column_slice(x.fixed_rows::<36>(12).as_slice());
            dx.fixed_rows_mut::<12>(0).copy_from(&d12);
            dx.fixed_rows_mut::<36>(12).copy_from_slice((a * phi).as_slice());
        };
        let sol = solve(rhs, t0, x0, t1, opts)?;
        let xf = sol.final_state();
        Ok((
            xf.fixed_rows::<6>(6).into_owned(),
            Mat6::from_column_slice(xf.fixed_rows::<36>(12).as_slice()),
        ))
    }

    /// Propagate the target and the chaser's LVLH state q0 (E&B Eq. 15-16, 12 states) from t0
    /// to t1.
    pub fn propagate(
        &self,
        t0: f64,
        target0: Vec6,
        q0: Vec6,
        t1: f64,
        opts: &Options,
    ) -> Result<RelativeTrajectory> {
        let mut x0 = Vec12::zeros();
        x0.fixed_rows_mut::<6>(0).copy_from(&target0);
        x0.fixed_rows_mut::<6>(6).copy_from(&q0);
        let solution = solve(|t, x: &Vec12, dx: &mut Vec12| self.rhs(t, x, dx), t0, x0, t1, opts)?;
        Ok(RelativeTrajectory { solution })
    }

    /// Propagate the target with the linear relative STM Phi(t, t0) of q (E&B Eq. 18,
    /// Phi(t0) = I, 42 states) from t0 to t1.
    pub fn propagate_stm(
        &self,
        t0: f64,
        target0: Vec6,
        t1: f64,
        opts: &Options,
    ) -> Result<StmTrajectory> {
        solve_stm(|t, x: &StmState, dx| self.stm_rhs(t, x, dx), t0, &target0, t1, opts)
    }
}

/// A solved 12-state relative trajectory (target and LVLH relative state), dense in time.
#[derive(Debug, Clone)]
pub struct RelativeTrajectory {
    /// The 12-state solution.
    pub solution: Solution<Vec12>,
}

impl RelativeTrajectory {
    /// Target rotating-frame state at t.
    pub fn target_at(&self, t: f64) -> Result<Vec6> {
        Ok(self.solution.state_at(t)?.fixed_rows::<6>(0).into_owned())
    }
    /// LVLH relative state q at t.
    pub fn relative_at(&self, t: f64) -> Result<Vec6> {
        Ok(self.solution.state_at(t)?.fixed_rows::<6>(6).into_owned())
    }
    /// LVLH relative state at the final time.
    pub fn final_relative(&self) -> Vec6 {
        self.solution.final_state().fixed_rows::<6>(6).into_owned()
    }
}
