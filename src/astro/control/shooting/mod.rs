//! Two-impulse single shooting in geometric relative elements (Elliott & Bosanac Eq. 52-57).
//!
//! The chaser starts at time t0 in the state of the departure elements; the first impulse
//! changes the element **rates** named as free variables V (an impulse changes velocity only,
//! so position elements cannot be free); the chaser then follows the nonlinear relative EOM
//! (E&B Eq. 15-16, 12 states with the target) for the time of flight; the constraints F are
//! element quantities at arrival minus their desired values (Eq. 52). Newton's method (Eq. 54)
//! updates V with a forward-difference Jacobian (as in the paper) or the analytic one from
//! the STM of the nonlinear relative dynamics along the chaser,
//!   DF = G(w_f) K_f^-1 Phi(t_f, t0) K_0 (dw_0 / dp) S,
//! with K the non-singular-elements-to-state map of [`CenterPlane`], G the gradient of the
//! constrained quantities with respect to the non-singular elements w, dw/dp the Jacobian of
//! the polar map (Eq. 36-40) when the free rates are geometric, and S the selection of the free
//! components. The second impulse puts the chaser on first-order quasi-periodic motion at
//! arrival: the arrival position is kept and all element rates set to zero (h-dot = eps-dot =
//! theta-dot = 0, the equilibrium set of E&B), so it cancels what is left of h-dot and
//! theta-dot (eps-dot is already a constraint in the paper's examples).
//!
//! The result is a [`Transfer`]: the Newton iterations and history, the states, and the two
//! impulses as a [`ManeuverPlan`] of the control work, whose "constants" are here the
//! non-singular elements w = (h, alpha, beta, h-dot, alpha-dot, beta-dot) at the burn times:
//! c0 = the departure elements, c_target = the arrival elements with zero rates, and each
//! burn's dc = K(t)^-1 [0; dv] = [0; R(t)^-1 dv] (E&B Eq. 43, 49), dv in LVLH components (LU/TU).
//!
//! | file | what it holds |
//! |---|---|
//! | `mod.rs` | [`ShootingProblem`], [`Transfer`], [`ShootingFailure`], [`shoot`] (the Newton loop) |
//! | `quantity.rs` | [`Quantity`]: the element quantities, their values and gradients |
//! | `jacobian.rs` | [`JacobianMethod`]: DF from the STM or by finite differences |
//!
//! The relative dynamics it propagates (the 12-state EOM and the 48-state STM of the nonlinear
//! relative motion) are in [`crate::astro::dynamics::cr3bp_relative`].

mod jacobian;
mod quantity;

pub use jacobian::JacobianMethod;
pub use quantity::Quantity;

use crate::astro::control::plan::{Burn, ManeuverPlan};
use crate::astro::dynamics::cr3bp_relative::RelativeTrajectory;
use crate::astro::elements::geometric::{CenterPlane, GeometricElements, Nonsingular};
use crate::astro::integrate::Options;
use crate::astro::linalg;
use crate::astro::{Error, Mat6, Result, Vec3, Vec6};
use jacobian::{differences, fd_scales, stm_jacobian};
use nalgebra::{DMatrix, DVector};
use quantity::{polar_to_nonsingular, rate_index, wrap, Param};

/// A two-impulse transfer to solve by single shooting.
#[derive(Debug, Clone)]
pub struct ShootingProblem {
    /// Departure time from the orbit's epoch, TU.
    pub t0: f64,
    /// Time of flight, TU (> 0).
    pub tof: f64,
    /// The chaser's elements before the first impulse (non-singular, so the target itself,
    /// w = 0, is allowed).
    pub departure: Nonsingular,
    /// Free departure rates V (E&B Eq. 53, 56): all of h-dot, eps-dot, theta-dot, or all of
    /// h-dot, alpha-dot, beta-dot.
    pub free: Vec<Quantity>,
    /// Initial guess of V (E&B Eq. 55, 57), same order as `free`.
    pub guess: Vec<f64>,
    /// Constraints at arrival, before the second impulse (E&B Eq. 52): quantity = value.
    pub constraints: Vec<(Quantity, f64)>,
    /// Convergence when |F| (Euclidean) is below this (E&B: 1e-11).
    pub tolerance: f64,
    /// Newton iteration limit.
    pub max_iterations: usize,
    /// Jacobian of the constraints.
    pub jacobian: JacobianMethod,
    /// Integration settings.
    pub integration: Options,
}

impl ShootingProblem {
    /// A problem with E&B's tolerance 1e-11, 25 iterations, forward differences, default
    /// integration.
    pub fn new(
        t0: f64,
        tof: f64,
        departure: Nonsingular,
        free: Vec<Quantity>,
        guess: Vec<f64>,
        constraints: Vec<(Quantity, f64)>,
    ) -> Self {
        ShootingProblem {
            t0,
            tof,
            departure,
            free,
            guess,
            constraints,
            tolerance: 1e-11,
            max_iterations: 25,
            jacobian: JacobianMethod::default(),
            integration: Options::default(),
        }
    }
}

/// One Newton iterate: the free variables and the constraint values there.
#[derive(Debug, Clone, PartialEq)]
pub struct Iteration {
    /// V.
    pub free: Vec<f64>,
    /// F(V).
    pub constraints: Vec<f64>,
    /// |F(V)|.
    pub norm: f64,
}

/// A converged two-impulse transfer.
#[derive(Debug, Clone)]
pub struct Transfer {
    /// The two impulses (departure, arrival) as a maneuver plan in non-singular elements
    /// (see the module doc); burn times in TU from the orbit's epoch, dv LVLH in LU/TU.
    pub plan: ManeuverPlan,
    /// Sum of the burn magnitudes, LU/TU.
    pub total_dv: f64,
    /// Newton updates applied (the last iterate in `history` meets the tolerance).
    pub iterations: usize,
    /// Every iterate, the initial guess first.
    pub history: Vec<Iteration>,
    /// The converged free variables.
    pub free: Vec<f64>,
    /// The chaser's LVLH state after the first burn.
    pub departure_state: Vec6,
    /// The chaser's LVLH state at arrival, before the second burn.
    pub arrival_state: Vec6,
    /// The state after the second burn (on first-order quasi-periodic motion).
    pub final_state: Vec6,
    /// The transfer arc (target and chaser), dense.
    pub trajectory: RelativeTrajectory,
}

/// Shooting did not converge (or failed on the way): the cause and the iterates so far.
#[derive(Debug, Clone, PartialEq)]
pub struct ShootingFailure {
    /// What went wrong.
    pub error: Error,
    /// The iterates before the failure.
    pub history: Vec<Iteration>,
}

impl std::fmt::Display for ShootingFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "single shooting: {}", self.error)?;
        if !self.history.is_empty() {
            write!(f, "; history (iteration: |F|, V):")?;
            for (i, it) in self.history.iter().enumerate() {
                let v: Vec<String> = it.free.iter().map(|x| format!("{x:.6e}")).collect();
                write!(f, " [{i}: {:.3e}, ({})]", it.norm, v.join(", "))?;
            }
        }
        Ok(())
    }
}

impl std::error::Error for ShootingFailure {}

impl From<Error> for ShootingFailure {
    fn from(error: Error) -> Self {
        ShootingFailure { error, history: Vec::new() }
    }
}

/// The departure parametrisation fixed by the free rates.
struct Setup {
    param: Param,
    /// The departure in that parametrisation.
    p0: Vec6,
    /// Index in p of each free variable.
    index: Vec<usize>,
    plane0: CenterPlane,
    target0: Vec6,
    /// Pre-burn LVLH state.
    q_pre: Vec6,
    t1: f64,
}

fn validate(problem: &ShootingProblem) -> Result<Param> {
    let n = problem.free.len();
    if n == 0 || problem.guess.len() != n || problem.constraints.len() != n {
        return Err(Error::invalid(
            "shooting problem",
            format!(
                "{} free variables, {} guesses and {} constraints: all three must be equal and \
                 nonzero (Newton with a square Jacobian)",
                n,
                problem.guess.len(),
                problem.constraints.len()
            ),
        ));
    }
    if !(problem.tof.is_finite() && problem.tof > 0.0) {
        return Err(Error::invalid("time of flight", format!("{} must be > 0", problem.tof)));
    }
    if !(problem.tolerance.is_finite() && problem.tolerance > 0.0) {
        return Err(Error::invalid("tolerance", format!("{} must be > 0", problem.tolerance)));
    }
    for q in &problem.free {
        if !q.is_rate() {
            return Err(Error::invalid(
                "free variable",
                format!(
                    "\"{}\" is a position element; an impulse changes only the rates (hdot, \
                     epsdot, thetadot or hdot, alphadot, betadot)",
                    q.name()
                ),
            ));
        }
    }
    let geometric = problem.free.iter().any(|q| matches!(q, Quantity::EpsDot | Quantity::ThetaDot));
    let nonsingular =
        problem.free.iter().any(|q| matches!(q, Quantity::AlphaDot | Quantity::BetaDot));
    if geometric && nonsingular {
        return Err(Error::invalid(
            "free variables",
            "mix geometric (epsdot, thetadot) and non-singular (alphadot, betadot) rates: use one \
             set with hdot",
        ));
    }
    for (i, a) in problem.free.iter().enumerate() {
        if problem.free[..i].contains(a) {
            return Err(Error::invalid("free variables", format!("\"{}\" twice", a.name())));
        }
    }
    for (i, (a, _)) in problem.constraints.iter().enumerate() {
        if problem.constraints[..i].iter().any(|(b, _)| b == a) {
            return Err(Error::invalid("constraints", format!("\"{}\" twice", a.name())));
        }
    }
    Ok(if geometric { Param::Geometric } else { Param::Nonsingular })
}

fn setup(ge: &GeometricElements, problem: &ShootingProblem) -> Result<Setup> {
    let param = validate(problem)?;
    let plane0 = ge.center_plane(problem.t0)?;
    let target0 = plane0.target;
    let q_pre = plane0.state_from_nonsingular(&problem.departure);
    let p0 = match param {
        Param::Nonsingular => problem.departure.to_vector(),
        Param::Geometric => problem.departure.to_elements()?.to_vector(),
    };
    let index = problem.free.iter().map(|q| rate_index(*q, param).unwrap_or(3)).collect();
    Ok(Setup { param, p0, index, plane0, target0, q_pre, t1: problem.t0 + problem.tof })
}

impl Setup {
    /// The post-burn departure state for V and dq0/dV.
    fn departure(&self, v: &[f64]) -> (Vec6, DMatrix<f64>) {
        let mut p = self.p0;
        for (i, &k) in self.index.iter().enumerate() {
            p[k] = v[i];
        }
        let (w, dw) = match self.param {
            Param::Nonsingular => (p, Mat6::identity()),
            Param::Geometric => polar_to_nonsingular(&p),
        };
        let k = self.plane0.nonsingular_to_state_matrix();
        let q0 = k * w;
        let dq = k * dw;
        let n = v.len();
        let mut s = DMatrix::zeros(6, n);
        for (j, &idx) in self.index.iter().enumerate() {
            for r in 0..6 {
                s[(r, j)] = dq[(r, idx)];
            }
        }
        (q0, s)
    }
}

/// Constraint values at the arrival state.
fn constraints_at(
    plane: &CenterPlane,
    qf: &Vec6,
    cons: &[(Quantity, f64)],
) -> Result<(Vec<f64>, Nonsingular)> {
    let w = plane.nonsingular(qf);
    let mut f = Vec::with_capacity(cons.len());
    for (q, target) in cons {
        let d = q.value(&w)? - target;
        f.push(if q.is_angle() { wrap(d) } else { d });
    }
    Ok((f, w))
}

/// Solve the transfer by Newton's method (E&B Eq. 54) on V.
pub fn shoot(
    ge: &GeometricElements,
    problem: &ShootingProblem,
) -> std::result::Result<Transfer, ShootingFailure> {
    let setup = setup(ge, problem)?;
    let rel = ge.relative();
    let plane_f = ge.center_plane(setup.t1)?;
    let opts = &problem.integration;
    let scales = fd_scales(&problem.departure, &problem.free, &problem.constraints, problem.tof);
    let mut v: Vec<f64> = problem.guess.clone();
    let mut history: Vec<Iteration> = Vec::new();
    let fail = |error: Error, history: &Vec<Iteration>| ShootingFailure {
        error,
        history: history.clone(),
    };
    // F at V (12-state propagation).
    let eval = |v: &[f64]| -> Result<Vec<f64>> {
        let (q0, _) = setup.departure(v);
        let qf = rel.propagate(problem.t0, setup.target0, q0, setup.t1, opts)?.final_relative();
        Ok(constraints_at(&plane_f, &qf, &problem.constraints)?.0)
    };
    let mut iterations = 0;
    loop {
        crate::astro::interrupt::check().map_err(|stop| fail(stop.into(), &history))?;
        let (f, jac) = match problem.jacobian {
            JacobianMethod::Stm => {
                let (q0, dq0) = setup.departure(&v);
                let (qf, phi) = rel
                    .propagate_with_stm(problem.t0, setup.target0, q0, setup.t1, opts)
                    .map_err(|e| fail(e, &history))?;
                let (f, wf) = constraints_at(&plane_f, &qf, &problem.constraints)
                    .map_err(|e| fail(e, &history))?;
                let kinv_phi = plane_f.state_to_nonsingular_matrix() * phi;
                let jac = stm_jacobian(&problem.constraints, &wf, &kinv_phi, &dq0)
                    .map_err(|e| fail(e, &history))?;
                (f, jac)
            }
            JacobianMethod::FiniteDifference { relative_step } => {
                let f = eval(&v).map_err(|e| fail(e, &history))?;
                let n = problem.free.len();
                let norm = DVector::from_column_slice(&f).norm();
                let jac = if norm >= problem.tolerance {
                    differences(&v, &f, &problem.constraints, &scales, relative_step, false, eval)
                        .map_err(|e| fail(e, &history))?
                } else {
                    DMatrix::zeros(n, n)
                };
                (f, jac)
            }
        };
        let norm = DVector::from_column_slice(&f).norm();
        history.push(Iteration { free: v.clone(), constraints: f.clone(), norm });
        if !norm.is_finite() {
            return Err(fail(
                Error::NoConvergence {
                    what: "single shooting (non-finite constraints)",
                    iterations,
                    residual: norm,
                },
                &history,
            ));
        }
        if norm < problem.tolerance {
            break;
        }
        if iterations >= problem.max_iterations {
            return Err(fail(
                Error::NoConvergence { what: "single shooting", iterations, residual: norm },
                &history,
            ));
        }
        let fv = DVector::from_column_slice(&f);
        let dv = linalg::solve(&jac, &fv, "shooting Jacobian").map_err(|e| {
            fail(
                e.context(format!(
                    "DF at iteration {iterations} (do the constraints depend independently on \
                     the free variables?)"
                )),
                &history,
            )
        })?;
        for (vj, dvj) in v.iter_mut().zip(dv.iter()) {
            *vj -= dvj;
        }
        iterations += 1;
    }
    // The converged arc and the two impulses.
    let (q0, _) = setup.departure(&v);
    let trajectory = rel
        .propagate(problem.t0, setup.target0, q0, setup.t1, opts)
        .map_err(|e| fail(e, &history))?;
    let qf = trajectory.final_relative();
    let wf = plane_f.nonsingular(&qf);
    let on_motion = Nonsingular { hdot: 0.0, alphadot: 0.0, betadot: 0.0, ..wf };
    let q_after = plane_f.state_from_nonsingular(&on_motion);
    let dv1 = Vec3::new(q0[3] - setup.q_pre[3], q0[4] - setup.q_pre[4], q0[5] - setup.q_pre[5]);
    let dv2 = Vec3::new(q_after[3] - qf[3], q_after[4] - qf[4], q_after[5] - qf[5]);
    let dc = |plane: &CenterPlane, dv: &Vec3| {
        plane.state_to_nonsingular_matrix() * Vec6::new(0.0, 0.0, 0.0, dv.x, dv.y, dv.z)
    };
    let burns = vec![
        Burn { t: problem.t0, dv: dv1, dc: dc(&setup.plane0, &dv1) },
        Burn { t: setup.t1, dv: dv2, dc: dc(&plane_f, &dv2) },
    ];
    let plan =
        ManeuverPlan::new(problem.departure.to_vector(), on_motion.to_vector(), burns, "LVLH");
    Ok(Transfer {
        total_dv: plan.total_dv(),
        plan,
        iterations,
        history,
        free: v,
        departure_state: q0,
        arrival_state: qf,
        final_state: q_after,
        trajectory,
    })
}

/// The Newton Jacobian DF at V by both methods, for checks: (analytic from the STM, central
/// differences of 12-state propagations with step `relative_step * max(|V_j|, scale_j)`).
/// Central rather than forward differences so that the check is not limited by the
/// first-order truncation error; all differenced runs use the same 12-state integration (the
/// 48-state run takes other steps, whose round-off would not cancel).
pub fn jacobians(
    ge: &GeometricElements,
    problem: &ShootingProblem,
    v: &[f64],
    relative_step: f64,
) -> Result<(DMatrix<f64>, DMatrix<f64>)> {
    let setup = setup(ge, problem)?;
    let rel = ge.relative();
    let plane_f = ge.center_plane(setup.t1)?;
    let opts = &problem.integration;
    let (q0, dq0) = setup.departure(v);
    let (qf, phi) = rel.propagate_with_stm(problem.t0, setup.target0, q0, setup.t1, opts)?;
    let (_, wf) = constraints_at(&plane_f, &qf, &problem.constraints)?;
    let kinv_phi = plane_f.state_to_nonsingular_matrix() * phi;
    let analytic = stm_jacobian(&problem.constraints, &wf, &kinv_phi, &dq0)?;
    let scales = fd_scales(&problem.departure, &problem.free, &problem.constraints, problem.tof);
    let eval = |vp: &[f64]| -> Result<Vec<f64>> {
        let (q0p, _) = setup.departure(vp);
        let qfp = rel.propagate(problem.t0, setup.target0, q0p, setup.t1, opts)?.final_relative();
        Ok(constraints_at(&plane_f, &qfp, &problem.constraints)?.0)
    };
    let fd = differences(v, &[], &problem.constraints, &scales, relative_step, true, eval)?;
    Ok((analytic, fd))
}
