//! Classical Keplerian elements of closed orbits: conversion to and from the inertial state,
//! anomalies (true, eccentric, mean), Kepler's equation, period and analytic propagation; and
//! the Keplerian chief of relative motion ([`chief`]).
//!
//! Units are km, s, rad. Angles in the element set may be any finite real; the true anomaly
//! is kept *unwrapped* by the propagation (it grows by 2 pi per revolution), which is what the
//! modal solutions need (REPRO.md: "theta - theta0 is the unwrapped angle").

pub mod chief;

use crate::astro::error::require_finite;
use crate::astro::{Error, Result, Vec3, Vec6};
use std::f64::consts::{PI, TAU};

/// Below this eccentricity [`Elements::from_state`] treats the orbit as circular.
pub const CIRCULAR_TOL: f64 = 1e-11;
/// Below this value of sin(i) (and for i near 0 or pi) [`Elements::from_state`] treats the orbit
/// as equatorial.
pub const EQUATORIAL_TOL: f64 = 1e-11;
/// Iteration limit of [`solve_kepler`].
pub const KEPLER_MAX_ITER: usize = 50;
/// The largest |angle| (rad) an element set accepts. Past it a double resolves an angle to
/// worse than ~1e-9 rad (a centimetre on a 10 000 km orbit); 1e7 rad still holds the true
/// anomaly unwrapped over the 1e6 periods a time argument may span.
pub const MAX_ANGLE: f64 = 1e7;

/// Classical orbital elements of a closed (elliptic or circular) orbit.
///
/// Build it with [`Elements::new`], which validates every field. The fields are public for
/// reading; a literal built by hand bypasses the checks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Elements {
    /// Semi-major axis a, km (> 0).
    pub a: f64,
    /// Eccentricity e, 0 <= e < 1.
    pub e: f64,
    /// Inclination i, rad, in [0, pi].
    pub i: f64,
    /// Right ascension of the ascending node Omega, rad.
    pub raan: f64,
    /// Argument of periapsis omega, rad.
    pub argp: f64,
    /// True anomaly f, rad (may be unwrapped, i.e. outside [0, 2 pi)).
    pub f: f64,
}

impl Elements {
    /// Validating constructor: every field finite, a > 0, 0 <= e < 1, 0 <= i <= pi, the
    /// periapsis a (1 - e) above zero and every angle within [`MAX_ANGLE`].
    pub fn new(a: f64, e: f64, i: f64, raan: f64, argp: f64, f: f64) -> Result<Self> {
        require_finite("semi-major axis", a)?;
        require_finite("eccentricity", e)?;
        require_finite("inclination", i)?;
        require_finite("right ascension of the ascending node", raan)?;
        require_finite("argument of periapsis", argp)?;
        require_finite("true anomaly", f)?;
        if a <= 0.0 {
            return Err(Error::invalid(
                "semi-major axis",
                format!("semi-major axis a = {a} km must be positive (closed orbits only)"),
            ));
        }
        check_eccentricity(e)?;
        if a * (1.0 - e) <= 0.0 || a * (1.0 - e * e) <= 0.0 {
            return Err(Error::invalid(
                "semi-major axis",
                format!("the periapsis a (1 - e) of a = {a:e} km, e = {e} rounds to zero"),
            ));
        }
        for (name, what, x) in [
            ("right ascension of the ascending node", "raan", raan),
            ("argument of periapsis", "argp", argp),
            ("true anomaly", "f", f),
        ] {
            if x.abs() > MAX_ANGLE {
                return Err(Error::invalid(
                    name,
                    format!(
                        "{what} = {x:e} rad is beyond +-{MAX_ANGLE:e} rad, where a double no \
                         longer resolves the angle"
                    ),
                ));
            }
        }
        if !(0.0..=PI).contains(&i) {
            return Err(Error::invalid(
                "inclination",
                format!("inclination i = {i} rad must satisfy 0 <= i <= pi"),
            ));
        }
        Ok(Elements { a, e, i, raan, argp, f })
    }

    /// Re-run the checks of [`Elements::new`] (for element sets built as literals or by sums).
    pub fn validated(self) -> Result<Self> {
        Elements::new(self.a, self.e, self.i, self.raan, self.argp, self.f)
    }

    /// Semi-latus rectum p = a (1 - e^2), km.
    pub fn semi_latus_rectum(&self) -> f64 {
        self.a * (1.0 - self.e * self.e)
    }

    /// Mean motion n = sqrt(mu / a^3), rad/s.
    pub fn mean_motion(&self, mu: f64) -> f64 {
        (mu / (self.a * self.a * self.a)).sqrt()
    }

    /// Orbital period T = 2 pi / n, s.
    pub fn period(&self, mu: f64) -> f64 {
        TAU / self.mean_motion(mu)
    }

    /// Argument of latitude theta = omega + f, rad (unwrapped like f).
    pub fn argument_of_latitude(&self) -> f64 {
        self.argp + self.f
    }

    /// Orbit radius r = p / (1 + e cos f), km.
    pub fn radius(&self) -> f64 {
        self.semi_latus_rectum() / (1.0 + self.e * self.f.cos())
    }

    /// Specific angular momentum h = sqrt(mu p), km^2/s.
    pub fn angular_momentum(&self, mu: f64) -> f64 {
        (mu * self.semi_latus_rectum()).sqrt()
    }

    /// Eccentric anomaly E of the true anomaly f (same revolution count), rad.
    pub fn eccentric_anomaly(&self) -> f64 {
        true_to_eccentric(self.f, self.e)
    }

    /// Mean anomaly M = E - e sin E (same revolution count), rad.
    pub fn mean_anomaly(&self) -> f64 {
        eccentric_to_mean(self.eccentric_anomaly(), self.e)
    }

    /// Inertial position and velocity (r, v), km and km/s, via the perifocal frame:
    /// r = p / (1 + e cos f) (cos f P + sin f Q), v = sqrt(mu / p) (-sin f P + (e + cos f) Q),
    /// with P, Q the perifocal axes rotated by R3(-Omega) R1(-i) R3(-omega).
    pub fn to_state(&self, mu: f64) -> Vec6 {
        let p = self.semi_latus_rectum();
        let (sf, cf) = self.f.sin_cos();
        let r = p / (1.0 + self.e * cf);
        let vs = (mu / p).sqrt();
        let (pp, qq) = perifocal_axes(self.i, self.raan, self.argp);
        let pos = (pp * cf + qq * sf) * r;
        let vel = (pp * (-sf) + qq * (self.e + cf)) * vs;
        Vec6::new(pos.x, pos.y, pos.z, vel.x, vel.y, vel.z)
    }

    /// Elements of an inertial state (r, v).
    ///
    /// Conventions for the singular cases (the state is reproduced exactly by [`to_state`]):
    /// - equatorial (sin i < [`EQUATORIAL_TOL`]): raan = 0 and argp is measured from the x axis
    ///   (longitude of periapsis; for i = pi it is measured in the retrograde sense);
    /// - circular (e < [`CIRCULAR_TOL`]): e = 0, argp = 0 and f is the argument of latitude
    ///   (the true longitude when also equatorial).
    ///
    /// Angles are returned in [0, 2 pi). Errors: non-finite input, r = 0, rectilinear motion
    /// (h = 0), or an open orbit (e >= 1).
    ///
    /// [`to_state`]: Elements::to_state
    pub fn from_state(mu: f64, x: &Vec6) -> Result<Elements> {
        for k in 0..6 {
            require_finite("state", x[k])?;
        }
        require_finite("gravitational parameter", mu)?;
        if mu <= 0.0 {
            return Err(Error::invalid(
                "gravitational parameter",
                format!("mu = {mu} must be > 0"),
            ));
        }
        let r = Vec3::new(x[0], x[1], x[2]);
        let v = Vec3::new(x[3], x[4], x[5]);
        let rn = r.norm();
        if rn == 0.0 {
            return Err(Error::Singular {
                what: "state",
                reason: "position is zero; elements are undefined".into(),
            });
        }
        let h = r.cross(&v);
        let hn = h.norm();
        if hn <= 1e-14 * rn * v.norm().max(f64::MIN_POSITIVE) || hn == 0.0 {
            return Err(Error::Singular {
                what: "state",
                reason: "angular momentum is zero (rectilinear motion); elements are undefined"
                    .into(),
            });
        }
        let ev = v.cross(&h) / mu - r / rn;
        let e = ev.norm();
        let energy = 0.5 * v.norm_squared() - mu / rn;
        if e >= 1.0 || energy >= 0.0 {
            return Err(Error::invalid(
                "eccentricity",
                format!(
                    "eccentricity e = {e} must satisfy 0 <= e < 1 (relmo handles closed orbits only)"
                ),
            ));
        }
        let a = -mu / (2.0 * energy);
        let w = h / hn;
        let i = w.z.clamp(-1.0, 1.0).acos();
        let sin_i = (w.x * w.x + w.y * w.y).sqrt();
        let equatorial = sin_i < EQUATORIAL_TOL;
        let circular = e < CIRCULAR_TOL;
        // Reference direction in the orbit plane from which argp (or f) is counted.
        let (raan, node) = if equatorial {
            (0.0, Vec3::new(1.0, 0.0, 0.0))
        } else {
            let raan = w.x.atan2(-w.y);
            (raan, Vec3::new(raan.cos(), raan.sin(), 0.0))
        };
        // In-plane angle of a vector u from `node`, positive in the sense of motion.
        let angle = |u: &Vec3| -> f64 {
            let y = w.dot(&node.cross(u));
            let xx = node.dot(u);
            wrap_2pi(y.atan2(xx))
        };
        let (e, argp, f) = if circular {
            (0.0, 0.0, angle(&r))
        } else {
            let argp = angle(&ev);
            let f = wrap_2pi(angle(&r) - argp);
            (e, argp, f)
        };
        // When equatorial with i = pi, the raan = 0 node sits on x and the angles are measured
        // in the sense of motion (about h), which is what to_state assumes for i = pi too.
        let i = if equatorial {
            if w.z > 0.0 {
                0.0
            } else {
                PI
            }
        } else {
            i
        };
        Elements::new(a, e, i, raan, argp, f)
    }

    /// Analytic Kepler propagation by dt seconds: M(t) = M0 + n dt, solved for E then f.
    /// The true anomaly stays unwrapped: it advances by 2 pi per revolution.
    pub fn propagate(&self, mu: f64, dt: f64) -> Result<Elements> {
        require_finite("time step", dt)?;
        let m = self.mean_anomaly() + self.mean_motion(mu) * dt;
        let ecc = mean_to_eccentric(m, self.e)?;
        Ok(Elements { f: eccentric_to_true(ecc, self.e), ..*self })
    }
}

fn check_eccentricity(e: f64) -> Result<()> {
    if !(0.0..1.0).contains(&e) {
        return Err(Error::invalid(
            "eccentricity",
            format!(
                "eccentricity e = {e} must satisfy 0 <= e < 1 (relmo handles closed orbits only)"
            ),
        ));
    }
    Ok(())
}

/// Perifocal axes P (to periapsis) and Q (90 deg ahead in the orbit plane) in inertial components.
fn perifocal_axes(i: f64, raan: f64, argp: f64) -> (Vec3, Vec3) {
    let (so, co) = raan.sin_cos();
    let (sw, cw) = argp.sin_cos();
    let (si, ci) = i.sin_cos();
    let p = Vec3::new(co * cw - so * sw * ci, so * cw + co * sw * ci, sw * si);
    let q = Vec3::new(-co * sw - so * cw * ci, -so * sw + co * cw * ci, cw * si);
    (p, q)
}

fn wrap_2pi(x: f64) -> f64 {
    let y = x.rem_euclid(TAU);
    if y >= TAU {
        0.0
    } else {
        y
    }
}

/// Split an angle into (revolutions k, reduced angle in [-pi, pi]) with x = reduced + 2 pi k.
fn split_revolutions(x: f64) -> (f64, f64) {
    let k = (x / TAU).round();
    (k, x - TAU * k)
}

/// True anomaly f -> eccentric anomaly E, tan(E/2) = sqrt((1-e)/(1+e)) tan(f/2), continued
/// across revolutions (E and f agree at multiples of pi).
pub fn true_to_eccentric(f: f64, e: f64) -> f64 {
    let (k, fr) = split_revolutions(f);
    let (s, c) = (0.5 * fr).sin_cos();
    2.0 * ((1.0 - e).sqrt() * s).atan2((1.0 + e).sqrt() * c) + TAU * k
}

/// Eccentric anomaly E -> true anomaly f, tan(f/2) = sqrt((1+e)/(1-e)) tan(E/2), continued
/// across revolutions.
pub fn eccentric_to_true(ecc: f64, e: f64) -> f64 {
    let (k, er) = split_revolutions(ecc);
    let (s, c) = (0.5 * er).sin_cos();
    2.0 * ((1.0 + e).sqrt() * s).atan2((1.0 - e).sqrt() * c) + TAU * k
}

/// Where a chief is at its epoch: by one of the anomalies or the time since periapsis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Epoch {
    /// True anomaly f, rad.
    True(f64),
    /// Mean anomaly M, rad.
    Mean(f64),
    /// Eccentric anomaly E, rad.
    Eccentric(f64),
    /// Time since the periapsis passage t - tp, s (M = n (t - tp)).
    SincePeriapsis(f64),
}

impl Epoch {
    /// The true anomaly (same revolution count) on an orbit with semi-major axis `a` (km) and
    /// eccentricity `e` about `mu` (km^3/s^2; used only by [`Epoch::SincePeriapsis`]).
    pub fn true_anomaly(self, a: f64, e: f64, mu: f64) -> Result<f64> {
        let value = match self {
            Epoch::True(f) | Epoch::Mean(f) | Epoch::Eccentric(f) | Epoch::SincePeriapsis(f) => f,
        };
        require_finite("epoch", value)?;
        if !((0.0..1.0).contains(&e) && a > 0.0 && mu > 0.0) {
            return Err(Error::invalid(
                "epoch",
                format!("needs an ellipse (a = {a} > 0, 0 <= e = {e} < 1) and mu = {mu} > 0"),
            ));
        }
        Ok(match self {
            Epoch::True(f) => f,
            Epoch::Eccentric(ecc) => eccentric_to_true(ecc, e),
            Epoch::Mean(m) => eccentric_to_true(mean_to_eccentric(m, e)?, e),
            Epoch::SincePeriapsis(dt) => {
                let n = (mu / (a * a * a)).sqrt();
                eccentric_to_true(mean_to_eccentric(n * dt, e)?, e)
            }
        })
    }
}

/// Kepler's equation M = E - e sin E.
pub fn eccentric_to_mean(ecc: f64, e: f64) -> f64 {
    ecc - e * ecc.sin()
}

/// Mean anomaly M -> eccentric anomaly E (solves Kepler's equation, see [`solve_kepler`]).
pub fn mean_to_eccentric(m: f64, e: f64) -> Result<f64> {
    solve_kepler(m, e)
}

/// True anomaly -> mean anomaly.
pub fn true_to_mean(f: f64, e: f64) -> f64 {
    eccentric_to_mean(true_to_eccentric(f, e), e)
}

/// Solve Kepler's equation E - e sin E = M for E (same revolution count as M).
///
/// M is reduced to [-pi, pi]; the start is Danby's E0 = M + 0.85 e sign(sin M), then Newton
/// steps (with a Halley correction) until |dE| <= 4 eps (1 + |E|). The iteration converges from
/// this start for every 0 <= e < 1 (tested up to e = 0.999); after [`KEPLER_MAX_ITER`] steps
/// it returns [`Error::NoConvergence`] with the residual.
pub fn solve_kepler(m: f64, e: f64) -> Result<f64> {
    require_finite("mean anomaly", m)?;
    require_finite("eccentricity", e)?;
    check_eccentricity(e)?;
    let (k, mr) = split_revolutions(m);
    if e == 0.0 {
        return Ok(m);
    }
    let mut ecc = if mr == 0.0 { 0.0 } else { mr + 0.85 * e * mr.signum() };
    let mut residual = f64::INFINITY;
    for _ in 0..KEPLER_MAX_ITER {
        let (s, c) = ecc.sin_cos();
        let g = ecc - e * s - mr;
        residual = g.abs();
        // Converged when the residual is at the round-off level of its own evaluation.
        if residual <= 4.0 * f64::EPSILON * (1.0 + ecc.abs()) {
            return Ok(ecc + TAU * k);
        }
        let dg = 1.0 - e * c;
        let newton = g / dg;
        // Halley: dE = g / (g' - g g'' / (2 g')), g'' = e sin E.
        let d = g / (dg - 0.5 * newton * e * s);
        let d = if d.is_finite() { d } else { newton };
        ecc -= d;
        if d.abs() <= f64::EPSILON * (1.0 + ecc.abs()) {
            return Ok(ecc + TAU * k);
        }
    }
    Err(Error::NoConvergence {
        what: "Kepler equation solver",
        iterations: KEPLER_MAX_ITER,
        residual,
    })
}
