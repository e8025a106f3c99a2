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

use crate::astro::control::plan::{Burn, ManeuverPlan};
use crate::astro::dynamics::cr3bp_relative::{Cr3bpRelative, RelativeTrajectory, Vec12};
use crate::astro::elements::geometric::{CenterPlane, ElementSet, GeometricElements, Nonsingular};
use crate::astro::frames::cr3bp_lvlh::Cr3bpLvlh;
use crate::astro::integrate::{solve, Options};
use crate::astro::linalg;
use crate::astro::linalg::skew;
use crate::astro::{Error, Mat3, Mat6, Result, Vec3, Vec6};
use nalgebra::{DMatrix, DVector, SVector};
use std::f64::consts::PI;

/// An element quantity that can be a free variable or a constraint.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Quantity {
    /// h (LU).
    H,
    /// eps (LU).
    Eps,
    /// theta (rad).
    Theta,
    /// alpha = eps cos theta (LU).
    Alpha,
    /// beta = eps sin theta (LU).
    Beta,
    /// h-dot.
    HDot,
    /// eps-dot.
    EpsDot,
    /// theta-dot (rad / TU).
    ThetaDot,
    /// alpha-dot.
    AlphaDot,
    /// beta-dot.
    BetaDot,
}

impl Quantity {
    /// All quantities with their script names.
    pub const ALL: [(Quantity, &'static str); 10] = [
        (Quantity::H, "h"),
        (Quantity::Eps, "eps"),
        (Quantity::Theta, "theta"),
        (Quantity::Alpha, "alpha"),
        (Quantity::Beta, "beta"),
        (Quantity::HDot, "hdot"),
        (Quantity::EpsDot, "epsdot"),
        (Quantity::ThetaDot, "thetadot"),
        (Quantity::AlphaDot, "alphadot"),
        (Quantity::BetaDot, "betadot"),
    ];

    /// Parse a name ("h", "eps", "theta", "alpha", "beta", and each with "dot").
    pub fn parse(name: &str) -> Result<Self> {
        Self::ALL.iter().find(|(_, n)| *n == name).map(|(q, _)| *q).ok_or_else(|| {
            let names: Vec<&str> = Self::ALL.iter().map(|(_, n)| *n).collect();
            Error::invalid("element quantity", format!("\"{name}\": known {}", names.join(", ")))
        })
    }

    /// The script name.
    pub fn name(self) -> &'static str {
        Self::ALL.iter().find(|(q, _)| *q == self).map_or("?", |(_, n)| n)
    }

    /// Whether this is an element rate.
    pub fn is_rate(self) -> bool {
        matches!(
            self,
            Quantity::HDot
                | Quantity::EpsDot
                | Quantity::ThetaDot
                | Quantity::AlphaDot
                | Quantity::BetaDot
        )
    }

    /// Whether this needs the geometric set (undefined at eps = 0).
    pub fn is_geometric(self) -> bool {
        matches!(self, Quantity::Eps | Quantity::Theta | Quantity::EpsDot | Quantity::ThetaDot)
    }

    /// Whether this is an angle (differences wrapped to (-pi, pi]).
    pub fn is_angle(self) -> bool {
        self == Quantity::Theta
    }

    /// The value at the non-singular elements `w` = (h, alpha, beta, rates).
    pub fn value(self, w: &Nonsingular) -> Result<f64> {
        Ok(match self {
            Quantity::H => w.h,
            Quantity::Alpha => w.alpha,
            Quantity::Beta => w.beta,
            Quantity::HDot => w.hdot,
            Quantity::AlphaDot => w.alphadot,
            Quantity::BetaDot => w.betadot,
            _ => {
                let e = w.to_elements()?;
                match self {
                    Quantity::Eps => e.eps,
                    Quantity::Theta => e.theta,
                    Quantity::EpsDot => e.epsdot,
                    _ => e.thetadot,
                }
            }
        })
    }

    /// The gradient with respect to w = (h, alpha, beta, h-dot, alpha-dot, beta-dot), from
    /// E&B Eq. 44-45 and 50-51.
    pub fn gradient(self, w: &Nonsingular) -> Result<Vec6> {
        let mut g = Vec6::zeros();
        let (a, b, ad, bd) = (w.alpha, w.beta, w.alphadot, w.betadot);
        match self {
            Quantity::H => g[0] = 1.0,
            Quantity::Alpha => g[1] = 1.0,
            Quantity::Beta => g[2] = 1.0,
            Quantity::HDot => g[3] = 1.0,
            Quantity::AlphaDot => g[4] = 1.0,
            Quantity::BetaDot => g[5] = 1.0,
            _ => {
                let e = w.to_elements()?;
                let (eps, e2) = (e.eps, e.eps * e.eps);
                match self {
                    Quantity::Eps => {
                        g[1] = a / eps;
                        g[2] = b / eps;
                    }
                    Quantity::Theta => {
                        g[1] = -b / e2;
                        g[2] = a / e2;
                    }
                    Quantity::EpsDot => {
                        g[1] = ad / eps - e.epsdot * a / e2;
                        g[2] = bd / eps - e.epsdot * b / e2;
                        g[4] = a / eps;
                        g[5] = b / eps;
                    }
                    _ => {
                        g[1] = bd / e2 - 2.0 * e.thetadot * a / e2;
                        g[2] = -ad / e2 - 2.0 * e.thetadot * b / e2;
                        g[4] = -b / e2;
                        g[5] = a / e2;
                    }
                }
            }
        }
        Ok(g)
    }
}

/// Which parametrisation of the departure the free rates belong to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Param {
    /// (h, eps, theta, h-dot, eps-dot, theta-dot).
    Geometric,
    /// (h, alpha, beta, h-dot, alpha-dot, beta-dot).
    Nonsingular,
}

/// The index of a free rate in its parametrisation.
fn rate_index(q: Quantity, p: Param) -> Option<usize> {
    match (q, p) {
        (Quantity::HDot, _) => Some(3),
        (Quantity::EpsDot, Param::Geometric) | (Quantity::AlphaDot, Param::Nonsingular) => Some(4),
        (Quantity::ThetaDot, Param::Geometric) | (Quantity::BetaDot, Param::Nonsingular) => Some(5),
        _ => None,
    }
}

/// The polar map p = (h, eps, theta, rates) -> w = (h, alpha, beta, rates) (E&B Eq. 36-40)
/// and its Jacobian dw/dp.
fn polar_to_nonsingular(p: &Vec6) -> (Vec6, Mat6) {
    let (eps, th, epsd, thd) = (p[1], p[2], p[4], p[5]);
    let (s, c) = th.sin_cos();
    let w = ElementSet::from_vector(p).to_nonsingular().to_vector();
    let mut j = Mat6::zeros();
    j[(0, 0)] = 1.0;
    j[(3, 3)] = 1.0;
    // alpha = eps c, beta = eps s.
    j[(1, 1)] = c;
    j[(1, 2)] = -eps * s;
    j[(2, 1)] = s;
    j[(2, 2)] = eps * c;
    // alpha-dot = epsd c - eps thd s, beta-dot = epsd s + eps thd c.
    j[(4, 1)] = -thd * s;
    j[(4, 2)] = -epsd * s - eps * thd * c;
    j[(4, 4)] = c;
    j[(4, 5)] = -eps * s;
    j[(5, 1)] = thd * c;
    j[(5, 2)] = epsd * c - eps * thd * s;
    j[(5, 4)] = s;
    j[(5, 5)] = eps * c;
    (w, j)
}

/// How the Newton Jacobian DF is computed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum JacobianMethod {
    /// First-order forward differences (E&B, after Eq. 54), one extra propagation per free
    /// variable. The step of variable j is `relative_step * max(|V_j|, scale_j)` with scale_j
    /// the rate that changes the position by the formation size over the time of flight
    /// (size / TOF for length rates, 1 / TOF for theta-dot).
    FiniteDifference {
        /// Relative step (default 1e-6).
        relative_step: f64,
    },
    /// The STM of the nonlinear relative EOM along the chaser (one 48-state propagation).
    Stm,
}

impl Default for JacobianMethod {
    fn default() -> Self {
        JacobianMethod::FiniteDifference { relative_step: 1e-6 }
    }
}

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

/// The Jacobian of the E&B relative EOM (Eq. 15-16) with respect to q at any relative state:
/// [[0, I], [C (G(r_t + rho) - [omega-dot x] - [omega x]^2) C^T, -2 C [omega x] C^T]], the plant
/// of Eq. 19 with the gravity gradient taken at the chaser.
pub fn relative_jacobian(relative: &Cr3bpRelative, target: &Vec6, q: &Vec6) -> Mat6 {
    let f = Cr3bpLvlh::from_target_unchecked(&relative.cr3bp, target);
    jacobian_in(relative, &f, target, q)
}

fn jacobian_in(relative: &Cr3bpRelative, f: &Cr3bpLvlh, target: &Vec6, q: &Vec6) -> Mat6 {
    let c = f.rotation();
    let ct = c.transpose();
    let rt = Vec3::new(target[0], target[1], target[2]);
    let rho = ct * Vec3::new(q[0], q[1], q[2]);
    let w = skew(&f.omega);
    let a21: Mat3 =
        c * (relative.cr3bp.gravity_gradient(&(rt + rho)) - skew(&f.omega_dot) - w * w) * ct;
    let a22: Mat3 = -2.0 * c * w * ct;
    let mut a = Mat6::zeros();
    a.fixed_view_mut::<3, 3>(0, 3).copy_from(&Mat3::identity());
    a.fixed_view_mut::<3, 3>(3, 0).copy_from(&a21);
    a.fixed_view_mut::<3, 3>(3, 3).copy_from(&a22);
    a
}

/// 48-state: target (6), q (6), Phi of q column-major (36).
type Vec48 = SVector<f64, 48>;

/// Propagate the chaser with the STM of its nonlinear relative motion: q(t1) and
/// d q(t1) / d q(t0).
pub fn propagate_with_stm(
    relative: &Cr3bpRelative,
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
        relative.rhs(0.0, &x12, &mut d12);
        let f = Cr3bpLvlh::from_target_unchecked(&relative.cr3bp, &target);
        let a = jacobian_in(relative, &f, &target, &q);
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

fn wrap(x: f64) -> f64 {
    let y = (x + PI).rem_euclid(2.0 * PI) - PI;
    if y == -PI {
        PI
    } else {
        y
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

/// Finite-difference scale of each free variable (see [`JacobianMethod::FiniteDifference`]).
fn fd_scales(problem: &ShootingProblem, setup: &Setup) -> Vec<f64> {
    let mut size = problem.departure.eps().max(problem.departure.h.abs());
    for (q, v) in &problem.constraints {
        if matches!(q, Quantity::Eps | Quantity::Alpha | Quantity::Beta | Quantity::H) {
            size = size.max(v.abs());
        }
    }
    if size.is_nan() || size <= 0.0 {
        size = 1e-6;
    }
    setup
        .index
        .iter()
        .zip(&problem.free)
        .map(|(_, q)| if *q == Quantity::ThetaDot { 1.0 / problem.tof } else { size / problem.tof })
        .collect()
}

/// Solve the transfer by Newton's method (E&B Eq. 54) on V.
pub fn shoot(
    ge: &GeometricElements,
    problem: &ShootingProblem,
) -> std::result::Result<Transfer, ShootingFailure> {
    let setup = setup(ge, problem)?;
    let rel = ge.relative();
    let plane_f = ge.center_plane(setup.t1)?;
    let n = problem.free.len();
    let opts = &problem.integration;
    let scales = fd_scales(problem, &setup);
    let mut v: Vec<f64> = problem.guess.clone();
    let mut history: Vec<Iteration> = Vec::new();
    let fail = |error: Error, history: &Vec<Iteration>| ShootingFailure {
        error,
        history: history.clone(),
    };
    // F at V (12-state propagation).
    let eval = |v: &[f64]| -> Result<(Vec<f64>, Vec6)> {
        let (q0, _) = setup.departure(v);
        let tr = rel.propagate(problem.t0, setup.target0, q0, setup.t1, opts)?;
        let qf = tr.final_relative();
        Ok((constraints_at(&plane_f, &qf, &problem.constraints)?.0, qf))
    };
    let mut iterations = 0;
    loop {
        let (f, jac) = match problem.jacobian {
            JacobianMethod::Stm => {
                let (q0, dq0) = setup.departure(&v);
                let (qf, phi) =
                    propagate_with_stm(rel, problem.t0, setup.target0, q0, setup.t1, opts)
                        .map_err(|e| fail(e, &history))?;
                let (f, wf) = constraints_at(&plane_f, &qf, &problem.constraints)
                    .map_err(|e| fail(e, &history))?;
                let kinv = plane_f.state_to_nonsingular_matrix() * phi;
                let mut g = DMatrix::zeros(n, 6);
                for (i, (q, _)) in problem.constraints.iter().enumerate() {
                    let gi = q.gradient(&wf).map_err(|e| fail(e, &history))?;
                    let row = gi.transpose() * kinv;
                    for c in 0..6 {
                        g[(i, c)] = row[c];
                    }
                }
                (f, g * dq0)
            }
            JacobianMethod::FiniteDifference { relative_step } => {
                let (f, _) = eval(&v).map_err(|e| fail(e, &history))?;
                let mut jac = DMatrix::zeros(n, n);
                let norm = DVector::from_column_slice(&f).norm();
                if norm >= problem.tolerance {
                    for j in 0..n {
                        let step = relative_step * v[j].abs().max(scales[j]);
                        let mut vp = v.clone();
                        vp[j] += step;
                        let (fp, _) = eval(&vp).map_err(|e| fail(e, &history))?;
                        for i in 0..n {
                            let d = fp[i] - f[i];
                            let d = if problem.constraints[i].0.is_angle() { wrap(d) } else { d };
                            jac[(i, j)] = d / step;
                        }
                    }
                }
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
        for j in 0..n {
            v[j] -= dv[j];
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
    let n = problem.free.len();
    let opts = &problem.integration;
    let (q0, dq0) = setup.departure(v);
    let (qf, phi) = propagate_with_stm(rel, problem.t0, setup.target0, q0, setup.t1, opts)?;
    let (_, wf) = constraints_at(&plane_f, &qf, &problem.constraints)?;
    let kinv = plane_f.state_to_nonsingular_matrix() * phi;
    let mut g = DMatrix::zeros(n, 6);
    for (i, (q, _)) in problem.constraints.iter().enumerate() {
        let row = q.gradient(&wf)?.transpose() * kinv;
        for c in 0..6 {
            g[(i, c)] = row[c];
        }
    }
    let analytic = g * dq0;
    let scales = fd_scales(problem, &setup);
    let mut fd = DMatrix::zeros(n, n);
    for j in 0..n {
        let step = relative_step * v[j].abs().max(scales[j]);
        let mut fj = [Vec::new(), Vec::new()];
        for (s, sign) in [1.0, -1.0].iter().enumerate() {
            let mut vp = v.to_vec();
            vp[j] += sign * step;
            let (q0p, _) = setup.departure(&vp);
            let qfp =
                rel.propagate(problem.t0, setup.target0, q0p, setup.t1, opts)?.final_relative();
            fj[s] = constraints_at(&plane_f, &qfp, &problem.constraints)?.0;
        }
        for i in 0..n {
            let d = fj[0][i] - fj[1][i];
            let d = if problem.constraints[i].0.is_angle() { wrap(d) } else { d };
            fd[(i, j)] = d / (2.0 * step);
        }
    }
    Ok((analytic, fd))
}
