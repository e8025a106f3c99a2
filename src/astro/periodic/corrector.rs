//! Differential correction of periodic orbits symmetric about the xz-plane (perpendicular
//! crossings): halo, planar and vertical Lyapunov, and DRO families of any CR3BP.
//!
//! A symmetric orbit starts on the xz-plane with x0 = (x, 0, z, 0, ydot, 0) and crosses it
//! perpendicularly again at the half period: y = xdot = zdot = 0 at t = T/2. The unknowns are
//! u = (x0, z0, ydot0, T/2); the three crossing conditions G(u) = (y, xdot, zdot)(T/2) plus
//! one [`Constraint`] (fixed x0, z0, period, Jacobi constant, or a pseudo-arclength step) make
//! a square 4x4 Newton system whose Jacobian is the half-period STM columns (x0, z0, ydot0)
//! and the state rate f(x(T/2)):
//!
//! dG/du = [Phi_{r,c}(T/2, 0) | f_r(x(T/2))], r in (y, xdot, zdot), c in (x0, z0, ydot0).
//!
//! Planar orbits (Lyapunov, DRO) replace the zdot row by z0 = 0, so the system stays 4x4 and
//! block-diagonal. Half periods of a bare guess are located as the first y = 0 crossing
//! ([`half_period`]).

use crate::astro::dynamics::cr3bp::Cr3bp;
use crate::astro::dynamics::Dynamics;
use crate::astro::integrate::{
    propagate_stm, propagate_stm_ends, propagate_with_events, Direction, Event, Options,
    StmTrajectory,
};
use crate::astro::linalg;
use crate::astro::{Error, Mat6, Result, Vec6};
use nalgebra::{SMatrix, SVector};

/// The corrector's unknowns u = (x0, z0, ydot0, T/2).
pub type Unknowns = SVector<f64, 4>;

/// The fourth equation of the Newton system.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Constraint {
    /// x0 fixed at the value.
    X0(f64),
    /// z0 fixed at the value (3D orbits only).
    Z0(f64),
    /// The full period T fixed (TU).
    Period(f64),
    /// The Jacobi constant fixed.
    Jacobi(f64),
    /// A hyperplane through `point` normal to `normal`: normal . (u - point) = 0. With
    /// point = u_prev + ds t and normal = t this is the pseudo-arclength condition
    /// t . (u - u_prev) = ds.
    Hyperplane {
        /// A point of the plane (the predictor).
        point: Unknowns,
        /// Its normal (the family tangent).
        normal: Unknowns,
    },
}

/// Corrector settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CorrectorOptions {
    /// Convergence: max-norm of the residual (crossing conditions and constraint), default 1e-11.
    pub tol: f64,
    /// Newton iterations before giving up (default 25).
    pub max_iterations: usize,
    /// Integration settings (default rtol = atol = 1e-12, REPRO.md).
    pub integration: Options,
    /// Largest Newton step (max-norm of du ./ `step_scale`), default 0.05: longer steps are
    /// scaled down.
    pub max_step: f64,
    /// Scale of each unknown (x0, z0, ydot0, T/2) for `max_step`; default 1 (plain LU, LU/TU,
    /// TU). Families set it to their system's scale so that one limit suits every mass ratio.
    pub step_scale: Unknowns,
}

impl Default for CorrectorOptions {
    fn default() -> Self {
        CorrectorOptions {
            tol: 1e-11,
            max_iterations: 25,
            integration: Options::default(),
            max_step: 0.05,
            step_scale: Unknowns::repeat(1.0),
        }
    }
}

/// A converged symmetric orbit.
#[derive(Debug, Clone)]
pub struct Correction {
    /// The unknowns (x0, z0, ydot0, T/2).
    pub u: Unknowns,
    /// Newton iterations used (residual evaluations minus one).
    pub iterations: usize,
    /// Final residual (max-norm).
    pub residual: f64,
    /// dG/du at the solution (3x4): its null vector is the family tangent.
    pub jacobian: SMatrix<f64, 3, 4>,
    /// Chief and STM over the half period.
    pub half: StmTrajectory,
    /// Whether the orbit is planar (z = 0).
    pub planar: bool,
}

impl Correction {
    /// The initial state (x0, 0, z0, 0, ydot0, 0).
    pub fn state0(&self) -> Vec6 {
        state_of(&self.u)
    }
    /// The full period T.
    pub fn period(&self) -> f64 {
        2.0 * self.u[3]
    }
    /// The state at the half-period crossing, with the crossing conditions set exactly.
    pub fn half_state(&self) -> Vec6 {
        let mut x = self.half.final_state();
        x[1] = 0.0;
        x[3] = 0.0;
        x[5] = 0.0;
        x
    }
    /// Phi(T/2, 0).
    pub fn half_stm(&self) -> Mat6 {
        self.half.final_stm()
    }
    /// The monodromy from the half-period STM by the xz-plane symmetry:
    /// M = G Phi(T/2)^-1 G Phi(T/2), G = diag(1, -1, 1, -1, 1, -1) (time-reversal symmetry
    /// x(-t) = G x(t) gives Phi(-t, 0) = G Phi(t, 0) G).
    pub fn monodromy_by_symmetry(&self) -> Result<Mat6> {
        let phi = self.half_stm();
        let inv = linalg::inverse(&phi, "half-period STM")?;
        let g = Mat6::from_diagonal(&Vec6::new(1.0, -1.0, 1.0, -1.0, 1.0, -1.0));
        Ok(g * inv * g * phi)
    }
    /// The family tangent: the unit null vector of dG/du ([`null_vector`]).
    pub fn tangent(&self) -> Unknowns {
        null_vector(&self.jacobian)
    }
}

/// The state (x0, 0, z0, 0, ydot0, 0) of the unknowns.
pub fn state_of(u: &Unknowns) -> Vec6 {
    Vec6::new(u[0], 0.0, u[1], 0.0, u[2], 0.0)
}

/// The unit null vector of a 3x4 matrix: n_j = (-1)^j det(J without column j).
pub fn null_vector(j: &SMatrix<f64, 3, 4>) -> Unknowns {
    let mut n = Unknowns::zeros();
    for col in 0..4 {
        let mut m = nalgebra::Matrix3::zeros();
        let mut k = 0;
        for c in 0..4 {
            if c != col {
                m.set_column(k, &j.column(c));
                k += 1;
            }
        }
        n[col] = if col % 2 == 0 { 1.0 } else { -1.0 } * m.determinant();
    }
    let norm = n.norm();
    if norm > 0.0 {
        n / norm
    } else {
        n
    }
}

/// Whether a state has the symmetric form (y, xdot, zdot) = 0 (to `tol`).
pub fn is_symmetric_start(x: &Vec6, tol: f64) -> bool {
    x[1].abs() <= tol && x[3].abs() <= tol && x[5].abs() <= tol
}

/// The first return to the xz-plane (y = 0) of a state starting on it: the half period of a
/// symmetric orbit guess. Searches up to `t_max`.
pub fn half_period(model: &Cr3bp, x0: &Vec6, t_max: f64, opts: &Options) -> Result<f64> {
    // Leaving y = 0 with ydot0 < 0, y first turns negative and returns rising; and vice versa.
    let dir = if x0[4] < 0.0 { Direction::Rising } else { Direction::Falling };
    let (_, hits) = propagate_with_events(
        model,
        0.0,
        *x0,
        t_max,
        Event::new(|_, x: &Vec6| x[1], dir).stop_after(1),
        opts,
    )?;
    hits.first().map(|h| h.t).ok_or_else(|| {
        Error::invalid(
            "periodic-orbit guess",
            format!("no return to the xz-plane within {t_max} TU of the initial state"),
        )
    })
}

/// Residual G(u) and its Jacobian (the crossing part), with the half-period trajectory.
fn crossing(
    model: &Cr3bp,
    u: &Unknowns,
    planar: bool,
    opts: &Options,
    dense: bool,
) -> Result<(SVector<f64, 3>, SMatrix<f64, 3, 4>, StmTrajectory)> {
    if u[3].is_nan() || u[3] <= 0.0 {
        return Err(Error::invalid("half period", format!("T/2 = {} must be positive", u[3])));
    }
    let half = if dense {
        propagate_stm(model, 0.0, state_of(u), u[3], opts)?
    } else {
        propagate_stm_ends(model, 0.0, state_of(u), u[3], opts)?
    };
    let xf = half.final_state();
    let phi = half.final_stm();
    let f = model.derivative(0.0, &xf);
    let mut g = SVector::<f64, 3>::new(xf[1], xf[3], xf[5]);
    let mut j = SMatrix::<f64, 3, 4>::zeros();
    for (r, &row) in [1usize, 3, 5].iter().enumerate() {
        for (c, &col) in [0usize, 2, 4].iter().enumerate() {
            j[(r, c)] = phi[(row, col)];
        }
        j[(r, 3)] = f[row];
    }
    if planar {
        // Out-of-plane motion decouples: replace zdot(T/2) = 0 by z0 = 0.
        g[2] = u[1];
        j.set_row(2, &nalgebra::RowVector4::new(0.0, 1.0, 0.0, 0.0));
        j[(0, 1)] = 0.0;
        j[(1, 1)] = 0.0;
    }
    Ok((g, j, half))
}

/// The constraint's value and gradient at u.
fn constraint_row(model: &Cr3bp, c: &Constraint, u: &Unknowns) -> (f64, Unknowns) {
    match *c {
        Constraint::X0(v) => (u[0] - v, Unknowns::new(1.0, 0.0, 0.0, 0.0)),
        Constraint::Z0(v) => (u[1] - v, Unknowns::new(0.0, 1.0, 0.0, 0.0)),
        Constraint::Period(t) => (2.0 * u[3] - t, Unknowns::new(0.0, 0.0, 0.0, 2.0)),
        Constraint::Jacobi(cj) => {
            let x = state_of(u);
            let r = x.fixed_rows::<3>(0).into_owned();
            let grad = model.pseudo_potential_gradient(&r);
            // C = 2U - v^2 with v = (0, ydot, 0) at the symmetric start.
            (model.jacobi(&x) - cj, Unknowns::new(2.0 * grad.x, 2.0 * grad.z, -2.0 * u[2], 0.0))
        }
        Constraint::Hyperplane { point, normal } => (normal.dot(&(u - point)), normal),
    }
}

/// Newton's method on the symmetric-orbit system from the guess `u`.
///
/// Errors: [`Error::NoConvergence`] naming the iterations and the last residual when the
/// residual does not fall below `opts.tol`; integration errors (e.g. a collision) as they come;
/// [`Error::Singular`] for a singular Newton matrix (e.g. a period turning point under a
/// fixed-period constraint).
pub fn correct(
    model: &Cr3bp,
    guess: Unknowns,
    planar: bool,
    constraint: &Constraint,
    opts: &CorrectorOptions,
) -> Result<Correction> {
    correct_with(model, guess, planar, constraint, opts, true)
}

/// [`correct`] whose half-period trajectories keep only their end states (no dense output:
/// 12 instead of 15 right-hand sides a step, the same iterates bit for bit), for callers that
/// use the crossing state and STM alone ([`Correction::half_state`], [`Correction::half_stm`]).
pub fn correct_ends(
    model: &Cr3bp,
    guess: Unknowns,
    planar: bool,
    constraint: &Constraint,
    opts: &CorrectorOptions,
) -> Result<Correction> {
    correct_with(model, guess, planar, constraint, opts, false)
}

fn correct_with(
    model: &Cr3bp,
    guess: Unknowns,
    planar: bool,
    constraint: &Constraint,
    opts: &CorrectorOptions,
    dense: bool,
) -> Result<Correction> {
    if planar && matches!(constraint, Constraint::Z0(_)) {
        return Err(Error::invalid("constraint", "a fixed z0 does not define a planar orbit"));
    }
    let mut u = guess;
    if planar {
        u[1] = 0.0;
    }
    let mut residual = f64::INFINITY;
    // Newton that stops gaining (4 iterations without halving the best residual, once it is
    // near the tolerance) has hit the integration's noise floor: give up early.
    let (mut best, mut stalled) = (f64::INFINITY, 0);
    for it in 0..=opts.max_iterations {
        crate::astro::interrupt::check()?;
        let (g, j, half) = crossing(model, &u, planar, &opts.integration, dense)?;
        let (c, dc) = constraint_row(model, constraint, &u);
        let f = SVector::<f64, 4>::new(g[0], g[1], g[2], c);
        residual = f.amax();
        if !residual.is_finite() {
            break;
        }
        if residual < opts.tol {
            return Ok(Correction { u, iterations: it, residual, jacobian: j, half, planar });
        }
        if residual < 0.5 * best {
            best = residual;
            stalled = 0;
        } else {
            stalled += 1;
        }
        if it == opts.max_iterations || (stalled >= 4 && best < 1e3 * opts.tol) {
            return Err(Error::NoConvergence {
                what: "periodic-orbit corrector",
                iterations: it,
                residual,
            });
        }
        let mut a = SMatrix::<f64, 4, 4>::zeros();
        a.fixed_view_mut::<3, 4>(0, 0).copy_from(&j);
        a.set_row(3, &dc.transpose());
        let du = linalg::solve(&a, &(-f), "corrector Newton matrix").map_err(|e| {
            e.context(format!(
                "at u = ({:.6}, {:.6}, {:.6}, {:.6}) under {constraint:?}",
                u[0], u[1], u[2], u[3]
            ))
        })?;
        let step = du.component_div(&opts.step_scale).amax();
        u += if step > opts.max_step { du * (opts.max_step / step) } else { du };
    }
    Err(Error::NoConvergence {
        what: "periodic-orbit corrector",
        iterations: opts.max_iterations,
        residual,
    })
}

/// One more Newton step from a converged orbit under the same constraint, kept if it lowers
/// the residual (the corrector stops at its tolerance, which may leave 1e-12 where 1e-14 is
/// within reach): for orbits handed to the user.
pub fn polish(
    model: &Cr3bp,
    c: Correction,
    constraint: &Constraint,
    opts: &CorrectorOptions,
) -> Correction {
    let o = CorrectorOptions { tol: 0.1 * c.residual, max_iterations: 1, ..*opts };
    match correct(model, c.u, c.planar, constraint, &o) {
        Ok(p) if p.residual < c.residual => p,
        _ => c,
    }
}
