//! Relative motion in the LVLH frame of a chief under any position-only gravity model
//! (two-body, J2): the linearised plant and its state transition matrix along the chief, and
//! the one nonlinear truth ([`LvlhTruth`]: chief and deputy propagated, the relative state in
//! LVLH) the linear models are held against.
//!
//! The plant (the general LVLH relative dynamics of B&S Ref. 20, linearised):
//! rho'' = C G C^T rho - 2 w x rho' - w' x rho - w x (w x rho), i.e.
//! A(t) = [[0, I], [-[w' x] - [w x]^2 + C G C^T, -2 [w x]]],
//! with G the inertial gravity gradient at the chief, C the inertial -> LVLH rotation and w, w'
//! the frame angular velocity and acceleration in LVLH components ([`Lvlh`]).

use crate::astro::dynamics::gravity::Gravity;
use crate::astro::dynamics::twobody::TwoBody;
use crate::astro::dynamics::{Dynamics, GravityModel};
use crate::astro::error::require_finite;
use crate::astro::frames::lvlh::Lvlh;
use crate::astro::integrate::{
    propagate, solve_stm, unpack_stm, Options, Solution, StmState, StmTrajectory,
};
use crate::astro::kepler::Elements;
use crate::astro::linalg::skew;
use crate::astro::{Error, Mat3, Mat6, Result, Vec3, Vec6};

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

/// How one orbit of a truth is known at any time of its span.
#[derive(Debug, Clone)]
enum Orbit {
    /// Two-body, by Kepler's equation from the elements at t0 (any t).
    Kepler { elements: Elements, mu: f64, t0: f64 },
    /// Integrated in the truth's gravity (dense output over its span).
    Integrated(Solution<Vec6>),
}

impl Orbit {
    fn state_at(&self, t: f64) -> Result<Vec6> {
        match self {
            Orbit::Kepler { elements, mu, t0 } => {
                Ok(elements.propagate(*mu, t - t0)?.to_state(*mu))
            }
            Orbit::Integrated(sol) => sol.state_at(t),
        }
    }
}

/// The nonlinear truth of relative motion about a chief in an inertial gravity field (two-body
/// or J2): the chief and a deputy propagated in the true gravity, the deputy's state seen in
/// the chief's LVLH frame (B&S Eq. 12, velocity seen in the frame).
///
/// The chief is integrated once over its span ([`LvlhTruth::new`]) or follows Kepler's
/// equation ([`LvlhTruth::kepler`]); the deputy is added from its inertial or LVLH state at
/// the epoch. Plans propagate fresh deputies along the same chief segment by segment
/// ([`LvlhTruth::segment`]). Truth runs use [`TRUTH_TOLERANCE`].
#[derive(Debug, Clone)]
pub struct LvlhTruth<G> {
    gravity: G,
    chief: Orbit,
    deputy: Option<Orbit>,
    t0: f64,
    t1: f64,
    opts: Options,
}

impl<G: GravityModel + Dynamics> LvlhTruth<G> {
    /// The chief with inertial state `chief0` at `t0`, integrated in `gravity` to `t1` with
    /// `opts` (no deputy yet).
    pub fn new(gravity: G, chief0: Vec6, t0: f64, t1: f64, opts: Options) -> Result<Self> {
        let chief = Orbit::Integrated(propagate(&gravity, t0, chief0, t1, &opts)?);
        Ok(LvlhTruth { gravity, chief, deputy: None, t0, t1, opts })
    }

    /// The same chief with the deputy of inertial state `deputy0` at the epoch, integrated over
    /// the chief's span (Kepler's equation for a Keplerian truth).
    pub fn with_deputy(self, deputy0: &Vec6) -> Result<Self> {
        let deputy = match &self.chief {
            Orbit::Kepler { mu, t0, .. } => {
                Orbit::Kepler { elements: Elements::from_state(*mu, deputy0)?, mu: *mu, t0: *t0 }
            }
            Orbit::Integrated(_) => {
                Orbit::Integrated(propagate(&self.gravity, self.t0, *deputy0, self.t1, &self.opts)?)
            }
        };
        Ok(LvlhTruth { deputy: Some(deputy), ..self })
    }

    /// The same chief with the deputy of LVLH state `x0` at the epoch.
    pub fn with_deputy_lvlh(self, x0: &Vec6) -> Result<Self> {
        let deputy0 = self.frame_at(self.t0)?.to_inertial(x0);
        self.with_deputy(&deputy0)
    }

    /// A fresh deputy along this chief: from the LVLH state `x0` at `t0` integrated to `t1`
    /// (inside the chief's span), its LVLH states at `samples` and at `t1`.
    pub fn segment(
        &self,
        t0: f64,
        x0: &Vec6,
        t1: f64,
        samples: &[f64],
    ) -> Result<(Vec<Vec6>, Vec6)> {
        let deputy0 = self.frame_at(t0)?.to_inertial(x0);
        let deputy = propagate(&self.gravity, t0, deputy0, t1, &self.opts)?;
        let rel = |t: f64| -> Result<Vec6> { Ok(self.frame_at(t)?.to_lvlh(&deputy.state_at(t)?)) };
        let states = samples.iter().map(|&t| rel(t)).collect::<Result<Vec<_>>>()?;
        Ok((states, rel(t1)?))
    }
}

impl<G: GravityModel> LvlhTruth<G> {
    /// The chief's inertial state at t.
    pub fn chief_at(&self, t: f64) -> Result<Vec6> {
        self.chief.state_at(t)
    }

    /// The chief's LVLH frame at t (rates from the true gravity).
    pub fn frame_at(&self, t: f64) -> Result<Lvlh> {
        Lvlh::from_chief(&self.gravity, &self.chief.state_at(t)?)
    }

    fn deputy(&self) -> Result<&Orbit> {
        self.deputy.as_ref().ok_or_else(|| {
            Error::invalid(
                "truth",
                "it has no deputy (add one with with_deputy or with_deputy_lvlh)",
            )
        })
    }

    /// The deputy's inertial state at t.
    pub fn deputy_at(&self, t: f64) -> Result<Vec6> {
        self.deputy()?.state_at(t)
    }

    /// The deputy's LVLH state (rho, rho') relative to the chief at t (B&S Eq. 12).
    pub fn relative_at(&self, t: f64) -> Result<Vec6> {
        Ok(self.frame_at(t)?.to_lvlh(&self.deputy()?.state_at(t)?))
    }
}

impl LvlhTruth<Gravity> {
    /// Two-body truth: the chief (`chief` at `t0`) and the deputy (`deputy` at `t0`) both by
    /// Kepler's equation, at any t.
    pub fn kepler(mu: f64, t0: f64, chief: &Elements, deputy: &Elements) -> Result<Self> {
        require_finite("gravitational parameter", mu)?;
        require_finite("epoch", t0)?;
        let (chief, deputy) = (chief.validated()?, deputy.validated()?);
        Ok(LvlhTruth {
            gravity: Gravity::TwoBody(TwoBody::new(mu)),
            chief: Orbit::Kepler { elements: chief, mu, t0 },
            deputy: Some(Orbit::Kepler { elements: deputy, mu, t0 }),
            t0,
            t1: f64::INFINITY,
            opts: Options::with_tol(TRUTH_TOLERANCE, TRUTH_TOLERANCE),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::astro::constants::EARTH;
    use crate::astro::dynamics::j2::J2Gravity;

    #[test]
    fn a_deputy_given_in_lvlh_is_seen_there_and_a_chief_alone_has_no_relative_state() {
        let deg = f64::to_radians;
        let el = Elements::new(7000.0, 0.01, deg(50.0), 0.3, 1.0, 0.2).unwrap();
        let chief0 = el.to_state(EARTH.mu);
        let opts = Options::with_tol(TRUTH_TOLERANCE, TRUTH_TOLERANCE);
        let truth = LvlhTruth::new(J2Gravity::earth(), chief0, 5.0, 3000.0, opts).unwrap();
        let err = truth.relative_at(10.0).unwrap_err().to_string();
        assert!(err.contains("no deputy"), "{err}");
        let x0 = Vec6::new(0.5, -1.0, 0.2, 1e-4, -2e-4, 3e-4);
        let truth = truth.with_deputy_lvlh(&x0).unwrap();
        assert!((truth.relative_at(5.0).unwrap() - x0).norm() < 1e-12);
        // A fresh segment from the same state follows the same deputy (same integration).
        let (s, end) = truth.segment(5.0, &x0, 3000.0, &[1000.0]).unwrap();
        assert_eq!(s[0], truth.relative_at(1000.0).unwrap());
        assert_eq!(end, truth.relative_at(3000.0).unwrap());
    }
}
