//! The Keplerian chief of relative motion: osculating elements at an epoch about a central
//! body, the gravity it truly moves in (two-body or J2), and its two-body kinematics at any
//! time (r, r', h, theta by Kepler's equation) with the two-body LVLH plant A*(t).
//!
//! One type serves the chief of every Keplerian model: the analytic modes
//! ([`crate::astro::modes::kepler`]) take their kinematics from it, the osculating constants
//! ([`crate::astro::modes::osculating`]) its plant A*(t) as the reference the modes solve,
//! and scripts the chief itself.

use crate::astro::constants::Body;
use crate::astro::dynamics::gravity::Gravity;
use crate::astro::dynamics::relative::{propagate_lvlh_stm, LvlhTruth, TRUTH_TOLERANCE};
use crate::astro::error::require_finite;
use crate::astro::integrate::{propagate, Options};
use crate::astro::kepler::{eccentric_to_true, mean_to_eccentric, Elements};
use crate::astro::{Error, Mat6, Result, Vec6};

/// A Keplerian chief (see the module doc).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KeplerChief {
    /// Osculating elements at the epoch t0.
    pub elements: Elements,
    /// The central body.
    pub body: Body,
    /// The gravity the chief moves in (its mu is the body's).
    pub gravity: Gravity,
    /// Epoch t0 (s): the elements hold at t0.
    pub t0: f64,
    /// The calendar instant of t = 0, if the chief has one (times stay seconds from it; set
    /// with [`KeplerChief::with_epoch`]).
    pub epoch: Option<hifitime::Epoch>,
    n: f64,
    p: f64,
    h: f64,
    m0: f64,
}

/// The nonlinear relative motion of one deputy about a chief, sampled
/// ([`KeplerChief::relative_motion`]).
#[derive(Debug, Clone, PartialEq)]
pub struct RelativeMotion {
    /// Sample times, s.
    pub times: Vec<f64>,
    /// The deputy's LVLH state (km, km/s; velocity seen in the frame) at each time.
    pub states: Vec<Vec6>,
    /// The LVLH linear state transition matrix Phi(t, from) about the true chief at each time.
    pub stm: Vec<Mat6>,
}

/// The chief's two-body kinematics at one time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kinematics {
    /// True anomaly f (unwrapped: it grows by 2 pi per revolution), rad.
    pub f: f64,
    /// sin f.
    pub sin_f: f64,
    /// cos f.
    pub cos_f: f64,
    /// 1 + e cos f (= p / r).
    pub kappa: f64,
    /// Argument of latitude theta = omega + f (unwrapped), rad.
    pub theta: f64,
    /// Radius r = p / (1 + e cos f), km.
    pub r: f64,
    /// Radial rate r' = (h / p) e sin f, km/s.
    pub rdot: f64,
    /// theta' = h / r^2, rad/s.
    pub thetadot: f64,
    /// Mean anomaly advanced since the epoch, n (t - t0), rad.
    pub nt: f64,
}

impl KeplerChief {
    /// The chief with `elements` at epoch `t0` about `body`, moving in `gravity` (whose mu must
    /// be the body's).
    pub fn new(elements: &Elements, body: Body, gravity: Gravity, t0: f64) -> Result<Self> {
        use crate::astro::dynamics::GravityModel;
        let el = elements.validated()?;
        let mu = body.mu;
        require_finite("gravitational parameter", mu)?;
        require_finite("epoch", t0)?;
        if mu <= 0.0 {
            return Err(Error::invalid(
                "gravitational parameter",
                format!("mu = {mu} must be > 0"),
            ));
        }
        if gravity.mu() != mu {
            return Err(Error::invalid(
                "gravity model",
                format!("its mu = {} is not the body's {mu}", gravity.mu()),
            ));
        }
        // a^3 overflows (a = 1e308: n = 0, period inf) or underflows (a = 1e-308: n = inf).
        let n = el.mean_motion(mu);
        let period = el.period(mu);
        if !(n.is_finite() && n > 0.0 && period.is_finite() && period > 0.0) {
            return Err(Error::invalid(
                "semi-major axis",
                format!(
                    "a = {:e} km about mu = {mu:e} km^3/s^2 gives the mean motion {n:e} rad/s \
                     and the period {period:e} s: both must be finite and nonzero",
                    el.a
                ),
            ));
        }
        let p = el.semi_latus_rectum();
        if !(mu * p).sqrt().is_finite() {
            return Err(Error::invalid(
                "semi-major axis",
                format!("the angular momentum sqrt(mu p) of a = {:e} km overflows", el.a),
            ));
        }
        Ok(KeplerChief {
            elements: el,
            body,
            gravity,
            t0,
            epoch: None,
            n,
            p,
            h: (mu * p).sqrt(),
            m0: el.mean_anomaly(),
        })
    }

    /// The chief of a script: `elements` at the epoch t = 0 about `body`, with the body's J2
    /// when `j2` ([`Gravity::of_body`]).
    pub fn of_body(elements: &Elements, body: Body, j2: bool) -> Result<Self> {
        Self::new(elements, body, Gravity::of_body(&body, j2), 0.0)
    }

    /// A two-body chief about a point mass `mu` (the reference chief of the Keplerian modes).
    pub fn two_body(elements: &Elements, mu: f64, t0: f64) -> Result<Self> {
        let body = Body::point_mass(mu);
        Self::new(elements, body, Gravity::of_body(&body, false), t0)
    }

    /// The osculating chief of the inertial state `state` at `t0`: same body and gravity,
    /// elements from the state (for re-initialisations).
    pub fn osculating(&self, state: &Vec6, t0: f64) -> Result<Self> {
        let chief =
            Self::new(&Elements::from_state(self.mu(), state)?, self.body, self.gravity, t0)?;
        Ok(KeplerChief { epoch: self.epoch, ..chief })
    }

    /// The same chief with `epoch` as the calendar instant of t = 0.
    pub fn with_epoch(self, epoch: hifitime::Epoch) -> Self {
        KeplerChief { epoch: Some(epoch), ..self }
    }

    /// Gravitational parameter mu, km^3/s^2.
    pub fn mu(&self) -> f64 {
        self.body.mu
    }

    /// Period T = 2 pi / n of the osculating elements, s.
    pub fn period(&self) -> f64 {
        std::f64::consts::TAU / self.n
    }

    /// Mean motion n, rad/s.
    pub fn mean_motion(&self) -> f64 {
        self.n
    }

    /// Semi-latus rectum p, km.
    pub fn semi_latus_rectum(&self) -> f64 {
        self.p
    }

    /// Specific angular momentum h = sqrt(mu p), km^2/s.
    pub fn angular_momentum(&self) -> f64 {
        self.h
    }

    /// The kinematics at true anomaly `f` with `nt` = n (t - t0) (at the epoch: the epoch's f
    /// and 0, without solving Kepler's equation).
    pub fn kinematics_at_anomaly(&self, f: f64, nt: f64) -> Kinematics {
        let e = self.elements.e;
        let (sin_f, cos_f) = f.sin_cos();
        let kappa = 1.0 + e * cos_f;
        let r = self.p / kappa;
        Kinematics {
            f,
            sin_f,
            cos_f,
            kappa,
            theta: self.elements.argp + f,
            r,
            rdot: self.h / self.p * e * sin_f,
            thetadot: self.h / (r * r),
            nt,
        }
    }

    /// The two-body kinematics at time t by Kepler's equation (any t, unwrapped anomaly).
    pub fn kinematics(&self, t: f64) -> Result<Kinematics> {
        let nt = self.n * (t - self.t0);
        let e = self.elements.e;
        let ecc = mean_to_eccentric(self.m0 + nt, e)?;
        Ok(self.kinematics_at_anomaly(eccentric_to_true(ecc, e), nt))
    }

    /// A*(t): the two-body LVLH plant at the Keplerian chief (B&S Eq. 28b), in closed form
    /// from r, r' and h: with w = h / r^2 and w' = -2 h r' / r^3,
    /// A* = [[0, I], [K, -2 [w e_z x]]], K = [[2 mu/r^3 + w^2, w', 0], [-w', w^2 - mu/r^3, 0],
    /// [0, 0, -mu/r^3]] (the two-body case of `dynamics::relative::plant_at`; tested equal to
    /// it).
    pub fn plant(&self, t: f64) -> Result<Mat6> {
        let k = self.kinematics(t)?;
        let (r, rdot) = (k.r, k.rdot);
        let w = k.thetadot;
        let wd = -2.0 * w * rdot / r;
        let g = self.mu() / (r * r * r);
        let mut a = Mat6::zeros();
        a[(0, 3)] = 1.0;
        a[(1, 4)] = 1.0;
        a[(2, 5)] = 1.0;
        a[(3, 0)] = 2.0 * g + w * w;
        a[(3, 1)] = wd;
        a[(4, 0)] = -wd;
        a[(4, 1)] = w * w - g;
        a[(5, 2)] = -g;
        a[(3, 4)] = 2.0 * w;
        a[(4, 3)] = -2.0 * w;
        Ok(a)
    }

    /// Inertial state of the Keplerian (two-body) chief at t, by Kepler's equation.
    pub fn two_body_state(&self, t: f64) -> Result<Vec6> {
        let mu = self.mu();
        Ok(self.elements.propagate(mu, t - self.t0)?.to_state(mu))
    }

    /// Inertial state at t in the chief's gravity: Kepler's equation for two-body, a DOP853
    /// propagation from the epoch at the truth tolerance ([`TRUTH_TOLERANCE`]) with J2.
    pub fn state_at(&self, t: f64) -> Result<Vec6> {
        match &self.gravity {
            Gravity::TwoBody(_) => self.two_body_state(t),
            Gravity::J2(j2) => {
                let opts = Options::with_tol(TRUTH_TOLERANCE, TRUTH_TOLERANCE);
                let x0 = self.elements.to_state(self.mu());
                Ok(*propagate(j2, self.t0, x0, t, &opts)?.final_state())
            }
        }
    }
}

impl KeplerChief {
    /// The nonlinear motion of a deputy with LVLH state `x0` at `from`, in the chief's gravity
    /// (two-body or J2): chief and deputy propagated by the one truth ([`LvlhTruth`], at
    /// [`TRUTH_TOLERANCE`]), sampled at `points` times evenly spaced on [from, to] (both ends
    /// included), with the linear LVLH STM about the same true chief alongside.
    pub fn relative_motion(
        &self,
        x0: &Vec6,
        from: f64,
        to: f64,
        points: usize,
    ) -> Result<RelativeMotion> {
        let times = sample_times(x0, from, to, points)?;
        let opts = Options::with_tol(TRUTH_TOLERANCE, TRUTH_TOLERANCE);
        let chief0 = self.state_at(from)?;
        let truth = LvlhTruth::new(self.gravity, chief0, from, to, opts)?.with_deputy_lvlh(x0)?;
        let stm = propagate_lvlh_stm(&self.gravity, from, &chief0, to, &opts)?;
        let states = times.iter().map(|&t| truth.relative_at(t)).collect::<Result<Vec<_>>>()?;
        let stm = times.iter().map(|&t| stm.stm_at(t)).collect::<Result<Vec<_>>>()?;
        Ok(RelativeMotion { times, states, stm })
    }

    /// The chief and a deputy with LVLH state `x0` at `from`, propagated as in
    /// [`KeplerChief::relative_motion`] (the same truth) and sampled at `points` times evenly
    /// spaced on [from, to]: the chief's and the deputy's inertial states and the deputy's LVLH
    /// state at each time.
    pub fn tracks(&self, x0: &Vec6, from: f64, to: f64, points: usize) -> Result<Tracks> {
        let times = sample_times(x0, from, to, points)?;
        let opts = Options::with_tol(TRUTH_TOLERANCE, TRUTH_TOLERANCE);
        let chief0 = self.state_at(from)?;
        let truth = LvlhTruth::new(self.gravity, chief0, from, to, opts)?.with_deputy_lvlh(x0)?;
        let (mut chief, mut deputy, mut relative) = (Vec::new(), Vec::new(), Vec::new());
        for &t in &times {
            chief.push(truth.chief_at(t)?);
            deputy.push(truth.deputy_at(t)?);
            relative.push(truth.relative_at(t)?);
        }
        Ok(Tracks { times, chief, deputy, relative })
    }
}

/// The checked span of a sampled propagation: a finite relative state and times, to != from,
/// and `points` >= 2 times evenly spaced on [from, to] (both ends exactly).
fn sample_times(x0: &Vec6, from: f64, to: f64, points: usize) -> Result<Vec<f64>> {
    require_finite("start time", from)?;
    require_finite("end time", to)?;
    for k in 0..6 {
        require_finite("relative state", x0[k])?;
    }
    if to == from || points < 2 {
        return Err(Error::invalid(
            "propagation span",
            format!("from = {from} s to = {to} s with {points} points: needs to != from and at least 2 points"),
        ));
    }
    let times: Vec<f64> =
        (0..points)
            .map(|k| {
                if k + 1 == points {
                    to
                } else {
                    from + (to - from) * k as f64 / (points - 1) as f64
                }
            })
            .collect();
    Ok(times)
}

/// A chief and one deputy sampled together ([`KeplerChief::tracks`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Tracks {
    /// Sample times, s.
    pub times: Vec<f64>,
    /// The chief's inertial state (km, km/s) at each time.
    pub chief: Vec<Vec6>,
    /// The deputy's inertial state (km, km/s) at each time.
    pub deputy: Vec<Vec6>,
    /// The deputy's LVLH state (km, km/s; velocity seen in the frame) at each time.
    pub relative: Vec<Vec6>,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::astro::constants::EARTH;
    use crate::astro::linalg::split;

    fn table1() -> Elements {
        let deg = f64::to_radians;
        Elements::new(8600.0, 0.2, deg(25.0), 0.0, deg(270.001), deg(90.0)).unwrap()
    }

    #[test]
    fn kinematics_agree_with_the_propagated_state() {
        let chief = KeplerChief::two_body(&table1(), EARTH.mu, 100.0).unwrap();
        for k in 0..9 {
            let t = 100.0 + 0.37 * k as f64 * chief.period();
            let kin = chief.kinematics(t).unwrap();
            let (r, v) = split(&chief.state_at(t).unwrap());
            assert!((kin.r - r.norm()).abs() < 1e-9 * kin.r);
            assert!((kin.rdot - r.dot(&v) / r.norm()).abs() < 1e-12);
            let h = r.cross(&v).norm();
            assert!((kin.thetadot * kin.r * kin.r - h).abs() < 1e-9 * h);
        }
    }

    #[test]
    fn the_gravity_must_be_the_bodys() {
        let el = table1();
        let j2 = KeplerChief::of_body(&el, EARTH, true).unwrap();
        assert!(j2.gravity.is_j2() && j2.t0 == 0.0);
        // After one period J2 has moved the chief away from the Keplerian state (km-level).
        let t = j2.period();
        let d = (j2.state_at(t).unwrap() - j2.two_body_state(t).unwrap()).fixed_rows::<3>(0).norm();
        assert!(d > 1.0 && d < 100.0, "{d}");
        let moon = Gravity::of_body(&crate::astro::constants::MOON, false);
        assert!(KeplerChief::new(&el, EARTH, moon, 0.0).is_err());
    }
}
