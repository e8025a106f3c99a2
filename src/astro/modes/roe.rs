//! Relative-orbit-element modes of a Keplerian chief: a fundamental-solution set that is well
//! conditioned for every eccentricity in [0, 1), every epoch and every inclination, and that
//! is exactly the CW modes (up to a constant basis change) for a circular chief.
//!
//! # The construction
//! A neighbouring orbit is the chief with six small relative orbit elements (ROE)
//! alpha = (da, dlambda, dex, dey, dix, diy):
//! - da = (a_d - a) / a;
//! - dlambda: the mean argument of latitude lambda = omega + M of the deputy minus the chief's,
//!   both measured in the chief's orbit plane from the chief's ascending node N;
//! - (dex, dey): the difference of the eccentricity vectors (e cos omega, e sin omega), again in
//!   the chief's plane from N (the "geometric" reading, see below);
//! - (dix, diy): the small rotation of the deputy's plane about N and about m = h x N.
//!
//! Linearised two-body motion leaves every ROE constant except dlambda, which drifts:
//! dlambda(t) = dlambda(t0) - 3/2 n da (t - t0). So with J(t) = d x_LVLH / d(a alpha) at the
//! chief's state at t (in-plane block from r, u, r', u' as functions of (a, lambda, q1, q2),
//! cross-track block from the plane rotation),
//!
//! ```text
//! Psi(t) = J(t) Phi_alpha(t, t0),   Phi_alpha = I - 3/2 n (t - t0) e_2 e_1^T
//! ```
//!
//! is exactly d x_LVLH(t) / d(a alpha(t0)): its columns are the drift (da), the time shift
//! along the orbit (dlambda; B&S's offset circle, the along-track offset at e = 0), the two
//! eccentricity-vector modes (2:1 ellipses at e = 0) and the two cross-track modes. The modal
//! constants of the unnormalised set are a alpha(t0) in km.
//!
//! Every term is a polynomial in (cos u, sin u, e cos f, e sin f, q1, q2) over powers of
//! kappa = 1 + e cos f and eta = sqrt(1 - e^2): there is no division by e or by sin i, so
//! nothing is singular for 0 <= e < 1, any f0 and any i in [0, pi]. The two-body LVLH motion
//! does not depend on i or Omega at all; at i = 0 (or pi) the node N is the direction the
//! chief's raan gives, so (dix, diy) are defined about that axis (the modes are the same
//! LVLH functions; only the meaning of the pair in inertial space depends on the raan gauge).
//!
//! # Relation to D'Amico's quasi-nonsingular ROE
//! dlambda, (dix, diy) = (di, sin i dOmega) and da are D'Amico's. D'Amico's eccentricity
//! vector difference uses each orbit's own node, which adds the in-plane part cos i dOmega of
//! the node rotation to the perigee: de_D = de_geometric - cot(i) diy (-q2, q1). The two agree
//! for e = 0 (where the quasi-nonsingular set is exact); for e > 0 D'Amico's set is singular
//! at i = 0, pi, the geometric one is not. [`RoeModes::to_quasi_nonsingular`] is the map.
//!
//! # The partials (nonsingular form)
//! eta = sqrt(1 - e^2), p = a eta^2, h = sqrt(mu p), u = omega + f, C = e cos f, S = e sin f,
//! kappa = 1 + C: r = p / kappa, r' = (h / p) S, u' = h / r^2. With lambda(u, q) at fixed a,
//!
//! ```text
//! du/dlambda|q  = D = kappa^2 / eta^3
//! dlambda/dq1|u = [ (2 + C) (-sin u + q1 S / (1 + eta)) - q2 g ] / kappa^2
//! dlambda/dq2|u = [ (2 + C) ( cos u + q2 S / (1 + eta)) + q1 g ] / kappa^2,  g = (1 - eta^3) / e^2
//! a dr/da = r,  dr/du = r S / kappa,  dr/dq_j = -(r / p) (2 a q_j + r c_j)   (c_1, c_2 = cos u, sin u)
//! a dr'/da = -r'/2,  dr'/du = (h/p) C,  dr'/dq1 = (h/p)(sin u + a q1 S / p),  dr'/dq2 = (h/p)(-cos u + a q2 S / p)
//! a du'/da = -3/2 u',  du'/du = -2 u' S / kappa,  du'/dq_j = u' (2 c_j / kappa + 3 a q_j / p)
//! ```
//!
//! and x = dr, y = r du, x' = dr', y' = r' du + r du', z = r (dix sin u - diy cos u),
//! z' = r' (dix sin u - diy cos u) + r u' (dix cos u + diy sin u). g = (1 + eta + eta^2) /
//! (1 + eta) is regular at e = 0, unlike the printed (1 - eta^3 / kappa^2) / e of B&S Eq. 20,
//! which cancels for small e. At e = 0 the columns are the CW solutions in D'Amico's form:
//! x = a (da - dex cos u - dey sin u), y = a (dlambda - 3/2 n tau da + 2 dex sin u -
//! 2 dey cos u), z = a (dix sin u - diy cos u); Psi_roe = Psi_cw K with a constant K
//! (`tests/roe_modes.rs`).
//!
//! # Why these are the default modes of a Keplerian chief
//! `chief.modes()` (and `osculating`, `plan_*` built on them) use this basis unless a family
//! is named; B&S's spherical and Cartesian modes and the CW modes stay one option away
//! (`chief.modes("spherical")`, `"cartesian"`, `"cw"`) and give exactly the paper's numbers.
//! Measured (`tests/roe_modes.rs`): the Eq. 26-normalised constants never cancel: the
//! cancellation factor (largest |c| over the rms size of the relative orbit,
//! [`super::conditioning`]) is at most ~41 over e in [0, 0.95] x every f0, against 1.7e3 for
//! B&S's spherical modes at e = 0.001 (a 100 m da deputy gets c1 = c5 = -100 km there) and
//! their refusal at e sin f0 = 0 (the default epoch f0 = 0); e = 0 needs no switch to CW; a
//! 100 m da deputy has unnormalised constants (100 m, 0, ...). cond(Psi(t0)) in km, km/s is
//! within 1.7x of the Cartesian modes' everywhere (both are dominated by the km / (km/s) ratio
//! ~ 1/n and, near the periapsis of e > 0.8, by the radius ratio).

use super::{psi_solve, FundamentalSolutions, ModeKind, Normalized};
use crate::astro::elements::oe_diff::DeltaElements;
use crate::astro::kepler::{eccentric_to_mean, mean_to_eccentric, Elements};
use crate::astro::linalg;
use crate::astro::{Error, Mat6, Result, Vec6};
use std::f64::consts::TAU;

/// Names of the ROE modes, in order (B&S-style descriptive names).
pub const ROE_NAMES: [&str; 6] = [
    "drift (da)",
    "along-track (dlambda)",
    "relative eccentricity (dex)",
    "relative eccentricity (dey)",
    "cross-track (dix)",
    "cross-track (diy)",
];

/// Kinds of the ROE modes: the da mode drifts along the dlambda mode, the others are periodic.
pub const ROE_KINDS: [ModeKind; 6] = [
    ModeKind::Drift,
    ModeKind::Periodic,
    ModeKind::Periodic,
    ModeKind::Periodic,
    ModeKind::Periodic,
    ModeKind::Periodic,
];

/// Samples per orbit (uniform in eccentric anomaly) of the Eq. 26 maximum search, before the
/// refinement of the peaks. Uniform in E resolves the periapsis peak at e = 0.95 (its width in
/// E is about sqrt(2 (1 - e)) = 0.3 rad, six samples).
pub const NORM_SAMPLES: usize = 128;

/// Largest |sin i| below which the quasi-nonsingular (D'Amico) eccentricity vector is refused.
pub const QNS_MIN_SIN_I: f64 = 1e-9;

/// Chief quantities at one instant (u measured from the chief's ascending node).
#[derive(Debug, Clone, Copy)]
struct Local {
    /// cos u, sin u.
    cu: f64,
    su: f64,
    /// e cos f, e sin f.
    c: f64,
    s: f64,
    /// n (t - t0).
    nt: f64,
}

/// The ROE modes of a Keplerian chief (unnormalised: constants are a alpha(t0) in km).
#[derive(Debug, Clone)]
pub struct RoeModes {
    /// Chief elements at the epoch.
    pub elements: Elements,
    /// Gravitational parameter, km^3/s^2.
    pub mu: f64,
    /// Epoch t0, s.
    pub t0: f64,
    n: f64,
    a: f64,
    p: f64,
    h: f64,
    eta: f64,
    q1: f64,
    q2: f64,
    /// (1 + eta + eta^2) / (1 + eta): (1 - eta^3) / e^2, regular at e = 0.
    g: f64,
    m0: f64,
    e0: f64,
    /// sin, cos of the argument of periapsis (u = omega + f).
    so: f64,
    co: f64,
    initial_inv: Mat6,
}

impl RoeModes {
    /// The ROE modes about `elements` (epoch t0): any 0 <= e < 1, any f0, any i.
    pub fn new(elements: &Elements, mu: f64, t0: f64) -> Result<Self> {
        let el = elements.validated()?;
        if !(mu.is_finite() && mu > 0.0 && t0.is_finite()) {
            return Err(Error::invalid(
                "ROE modes",
                format!("mu = {mu} must be positive and t0 = {t0} finite"),
            ));
        }
        let e = el.e;
        let eta = (1.0 - e * e).sqrt();
        let p = el.semi_latus_rectum();
        let e0 = el.eccentric_anomaly();
        let mut s = RoeModes {
            elements: el,
            mu,
            t0,
            n: el.mean_motion(mu),
            a: el.a,
            p,
            h: (mu * p).sqrt(),
            eta,
            q1: e * el.argp.cos(),
            q2: e * el.argp.sin(),
            g: (1.0 + eta + eta * eta) / (1.0 + eta),
            m0: eccentric_to_mean(e0, e),
            e0,
            so: el.argp.sin(),
            co: el.argp.cos(),
            initial_inv: Mat6::identity(),
        };
        let j0 = s.jacobian(&s.local_of_f(el.f, 0.0));
        s.initial_inv = linalg::inverse(&j0, "ROE mode basis")?;
        Ok(s)
    }

    /// The modes normalised by B&S Eq. 26 (each mode's largest position norm over exactly one
    /// orbit from the epoch is 1), with the maximum found by [`RoeModes::max_position_norms`].
    pub fn normalized(self) -> Result<Normalized<RoeModes>> {
        let scale = self.max_position_norms();
        if let Some(i) = scale.iter().position(|s| !(s.is_finite() && *s > 0.0)) {
            return Err(Error::Singular {
                what: "mode normalisation",
                reason: format!("mode {} has no position component over one period", i + 1),
            });
        }
        Ok(Normalized { inner: self, scale })
    }

    /// Mean motion n, rad/s.
    pub fn mean_motion(&self) -> f64 {
        self.n
    }

    fn local_of_f(&self, f: f64, nt: f64) -> Local {
        let e = self.elements.e;
        let (sf, cf) = f.sin_cos();
        let (su, cu) = (self.elements.argp + f).sin_cos();
        Local { cu, su, c: e * cf, s: e * sf, nt }
    }

    fn local(&self, t: f64) -> Result<Local> {
        let nt = self.n * (t - self.t0);
        let ecc = mean_to_eccentric(self.m0 + nt, self.elements.e)?;
        // n (t - t0) exactly as given (not recomputed from E, which would add round-off).
        Ok(Local { nt, ..self.local_of_eccentric(ecc) })
    }

    /// The chief at the (unwrapped) eccentric anomaly E: cos f = (cos E - e) / (1 - e cos E),
    /// sin f = eta sin E / (1 - e cos E) (no atan2; u only enters through cos u, sin u).
    fn local_of_eccentric(&self, ecc: f64) -> Local {
        let e = self.elements.e;
        let (se, ce) = ecc.sin_cos();
        let k = 1.0 / (1.0 - e * ce);
        let (cf, sf) = ((ce - e) * k, self.eta * se * k);
        let nt = ecc - e * se - self.m0;
        Local {
            cu: cf * self.co - sf * self.so,
            su: sf * self.co + cf * self.so,
            c: e * cf,
            s: e * sf,
            nt,
        }
    }

    /// J = d x_LVLH / d(a alpha) at the chief state `l` (columns da, dlambda, dex, dey, dix,
    /// diy; the partials are listed in the module doc).
    fn jacobian(&self, l: &Local) -> Mat6 {
        let (a, p, hp, eta) = (self.a, self.p, self.h / self.p, self.eta);
        let (q1, q2) = (self.q1, self.q2);
        let (cu, su, c, s) = (l.cu, l.su, l.c, l.s);
        let kappa = 1.0 + c;
        let k2 = kappa * kappa;
        let r = p / kappa;
        let rdot = hp * s;
        let udot = self.h / (r * r);
        // d u / d lambda at fixed (q1, q2), and d lambda / d q_j at fixed u (regular in e).
        let d = k2 / (eta * eta * eta);
        let w = s / (1.0 + eta);
        let lq1 = ((2.0 + c) * (-su + q1 * w) - q2 * self.g) / k2;
        let lq2 = ((2.0 + c) * (cu + q2 * w) + q1 * self.g) / k2;
        // Partials of r, r', u' (a-partials times a).
        let r_u = r * s / kappa;
        let r_q = [-(r / p) * (2.0 * a * q1 + r * cu), -(r / p) * (2.0 * a * q2 + r * su)];
        let rd_u = hp * c;
        let rd_q = [hp * (su + a * q1 * s / p), hp * (-cu + a * q2 * s / p)];
        let ud_u = -2.0 * udot * s / kappa;
        let ud_q = [
            udot * (2.0 * cu / kappa + 3.0 * a * q1 / p),
            udot * (2.0 * su / kappa + 3.0 * a * q2 / p),
        ];
        // (da, du, dq1, dq2) of each in-plane parameter.
        let dirs = [
            (1.0, 0.0, 0.0, 0.0),
            (0.0, d, 0.0, 0.0),
            (0.0, -d * lq1, 1.0, 0.0),
            (0.0, -d * lq2, 0.0, 1.0),
        ];
        let inv_a = 1.0 / a;
        let mut m = Mat6::zeros();
        for (col, (da, du, dq1, dq2)) in dirs.into_iter().enumerate() {
            let dr = r * da + r_u * du + r_q[0] * dq1 + r_q[1] * dq2;
            let drd = -0.5 * rdot * da + rd_u * du + rd_q[0] * dq1 + rd_q[1] * dq2;
            let dud = -1.5 * udot * da + ud_u * du + ud_q[0] * dq1 + ud_q[1] * dq2;
            // LVLH: x = dr, y = r du, and their time derivatives (the frame turns at u').
            m[(0, col)] = dr * inv_a;
            m[(1, col)] = r * du * inv_a;
            m[(3, col)] = drd * inv_a;
            m[(4, col)] = (rdot * du + r * dud) * inv_a;
        }
        // Plane rotation about N (dix) and m (diy): z = r (dix sin u - diy cos u).
        m[(2, 4)] = r * su * inv_a;
        m[(5, 4)] = (rdot * su + r * udot * cu) * inv_a;
        m[(2, 5)] = -r * cu * inv_a;
        m[(5, 5)] = (-rdot * cu + r * udot * su) * inv_a;
        // dlambda drifts by -3/2 n da (t - t0).
        let drift = -1.5 * l.nt;
        for k in 0..6 {
            m[(k, 0)] += drift * m[(k, 1)];
        }
        m
    }

    /// Position norms of the six modes at the eccentric anomaly `ecc` (unwrapped; E0 is the
    /// epoch): the position rows of [`RoeModes::jacobian`] only, for the Eq. 26 search.
    fn position_norms_at_eccentric(&self, ecc: f64) -> [f64; 6] {
        let l = self.local_of_eccentric(ecc);
        let (a, p, eta) = (self.a, self.p, self.eta);
        let (q1, q2) = (self.q1, self.q2);
        let (cu, su, c, s) = (l.cu, l.su, l.c, l.s);
        let kappa = 1.0 + c;
        let k2 = kappa * kappa;
        let r = p / kappa;
        let d = k2 / (eta * eta * eta);
        let w = s / (1.0 + eta);
        let lq1 = ((2.0 + c) * (-su + q1 * w) - q2 * self.g) / k2;
        let lq2 = ((2.0 + c) * (cu + q2 * w) + q1 * self.g) / k2;
        let r_u = r * s / kappa;
        let r_q1 = -(r / p) * (2.0 * a * q1 + r * cu);
        let r_q2 = -(r / p) * (2.0 * a * q2 + r * su);
        // (x, y) of each in-plane column, then the drift; z of the cross-track pair.
        let lam = (r_u * d, r * d);
        let ex = (r_q1 - r_u * d * lq1, -r * d * lq1);
        let ey = (r_q2 - r_u * d * lq2, -r * d * lq2);
        let drift = -1.5 * l.nt;
        let da = (r + drift * lam.0, drift * lam.1);
        let hyp = |v: (f64, f64)| (v.0 * v.0 + v.1 * v.1).sqrt() / a;
        [hyp(da), hyp(lam), hyp(ex), hyp(ey), (r * su / a).abs(), (r * cu / a).abs()]
    }

    /// B&S Eq. 26: the largest position norm of each mode over exactly one orbit from the
    /// epoch. Sampled uniformly in eccentric anomaly (no Kepler solve) on [`NORM_SAMPLES`]
    /// points; every sampled local maximum within [`PEAK_MARGIN`] of the best sample is
    /// refined (a norm can have two nearly equal peaks, so refining only the best sample can
    /// pick the wrong one): by successive parabolic interpolation for the five modes that are
    /// periodic in E, by golden-section search at the ends of the orbit for the drift mode.
    pub fn max_position_norms(&self) -> Vec6 {
        let n = NORM_SAMPLES;
        let step = TAU / n as f64;
        let at = |k: usize| self.e0 + step * k as f64;
        let norms: Vec<[f64; 6]> =
            (0..=n).map(|k| self.position_norms_at_eccentric(at(k))).collect();
        let mut out = Vec6::zeros();
        for i in 0..6 {
            let norm_at = |ecc: f64| self.position_norms_at_eccentric(ecc)[i];
            let sampled = norms.iter().map(|v| v[i]).fold(0.0, f64::max);
            let mut best = sampled;
            let periodic = i > 0;
            for k in 0..=n {
                let v = norms[k][i];
                if v < (1.0 - PEAK_MARGIN) * sampled || (periodic && k == n) {
                    continue;
                }
                // Neighbours; the periodic modes wrap around (sample n is sample 0).
                let (kl, kr) = match (k, periodic) {
                    (0, true) => (Some(n - 1), Some(1)),
                    (0, false) => (None, Some(1)),
                    (k, false) if k == n => (Some(n - 1), None),
                    (k, _) => (Some(k - 1), Some(k + 1)),
                };
                let (left, right) = (kl.map(|j| norms[j][i]), kr.map(|j| norms[j][i]));
                if left.is_some_and(|l| l > v) || right.is_some_and(|r| r > v) {
                    continue;
                }
                let x = at(k);
                best = best.max(match (left, right) {
                    (Some(l), Some(r)) => {
                        parabolic_max(norm_at, [x - step, x, x + step], [l, v, r])
                    }
                    (None, _) => golden_max(norm_at, x, x + step),
                    (_, None) => golden_max(norm_at, x - step, x),
                });
            }
            out[i] = best;
        }
        out
    }

    /// The first-order ROE a alpha (km) of a deputy given by classical element differences
    /// (B&S Table 1 style: `df` is the true-anomaly difference). Needs e > 0 or de = dargp = 0
    /// like the classical set itself; exact to first order in the differences.
    pub fn roe_of_differences(&self, delta: &DeltaElements) -> Vec6 {
        let el = &self.elements;
        let (e, eta) = (el.e, self.eta);
        let (sf, cf) = el.f.sin_cos();
        let kappa = 1.0 + e * cf;
        let k2 = kappa * kappa;
        // M(f, e): dM = eta^3 / kappa^2 df - eta sin f (2 + e cos f) / kappa^2 de.
        let dm = eta * eta * eta / k2 * delta.df - eta * sf * (2.0 + e * cf) / k2 * delta.de;
        let (si, ci) = el.i.sin_cos();
        let dw = delta.dargp + ci * delta.draan; // in-plane rotation of the perigee
        let (so, co) = el.argp.sin_cos();
        let a = self.a;
        Vec6::new(
            delta.da,
            a * (dm + dw),
            a * (co * delta.de - e * so * dw),
            a * (so * delta.de + e * co * dw),
            a * delta.di,
            a * si * delta.draan,
        )
    }

    /// The matrix mapping these (geometric) a alpha to D'Amico's quasi-nonsingular a alpha:
    /// de_D = de - cot(i) diy (-q2, q1). Refused for e > 0 on an equatorial chief, where the
    /// quasi-nonsingular set is singular.
    pub fn to_quasi_nonsingular(&self) -> Result<Mat6> {
        let si = self.elements.i.sin();
        let mut m = Mat6::identity();
        if self.elements.e == 0.0 {
            return Ok(m);
        }
        if si.abs() < QNS_MIN_SIN_I {
            return Err(Error::Singular {
                what: "quasi-nonsingular ROE",
                reason: format!(
                    "sin i = {si:.3e} with e = {}: D'Amico's eccentricity vector is undefined for an equatorial eccentric chief; use the geometric ROE",
                    self.elements.e
                ),
            });
        }
        let cot = self.elements.i.cos() / si;
        m[(2, 5)] = cot * self.q2;
        m[(3, 5)] = -cot * self.q1;
        Ok(m)
    }
}

/// Sampled peaks more than this fraction below the best sample are not refined: between
/// samples 0.05 rad apart a peak rises above its samples by under 1 % even at e = 0.95 (peak
/// width in E ~ sqrt(2 (1 - e)) = 0.3 rad).
pub const PEAK_MARGIN: f64 = 0.05;

/// Successive parabolic interpolation of a smooth maximum bracketed by x[0] < x[1] < x[2] with
/// y[1] the largest: the vertex of the parabola through the three points replaces the worst
/// of them, keeping the largest value in the middle (superlinear; 6 steps reach ~1e-14).
/// The largest value met.
fn parabolic_max(f: impl Fn(f64) -> f64, mut x: [f64; 3], mut y: [f64; 3]) -> f64 {
    let mut best = y[1];
    for _ in 0..6 {
        let (d0, d2) = (x[1] - x[0], x[1] - x[2]);
        let (g0, g2) = (y[1] - y[0], y[1] - y[2]);
        let den = d0 * g2 - d2 * g0;
        if den == 0.0 || !den.is_finite() {
            break;
        }
        let xv = x[1] - 0.5 * (d0 * d0 * g2 - d2 * d2 * g0) / den;
        if !(xv > x[0] && xv < x[2]) || (xv - x[1]).abs() < 1e-10 * (1.0 + x[1].abs()) {
            break;
        }
        let yv = f(xv);
        best = best.max(yv);
        // Keep the highest point in the middle with its neighbours on either side.
        let pts = if xv < x[1] { [x[0], xv, x[1], x[2]] } else { [x[0], x[1], xv, x[2]] };
        let vals = if xv < x[1] { [y[0], yv, y[1], y[2]] } else { [y[0], y[1], yv, y[2]] };
        let m = if vals[1] >= vals[2] { 1 } else { 2 };
        x = [pts[m - 1], pts[m], pts[m + 1]];
        y = [vals[m - 1], vals[m], vals[m + 1]];
    }
    best
}

/// Golden-section search for the maximum of f on [lo, hi] (unimodal there); the largest
/// value met, ends included. The bracket shrinks to 1e-6 rad: the maximum's value is then
/// exact to ~1e-12 relative (the error is quadratic in the bracket).
fn golden_max(f: impl Fn(f64) -> f64, lo: f64, hi: f64) -> f64 {
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut a, mut b) = (lo, hi);
    let (mut c, mut d) = (b - g * (b - a), a + g * (b - a));
    let (mut fc, mut fd) = (f(c), f(d));
    let ends = f(lo).max(f(hi));
    while b - a > 1e-6 {
        if fc > fd {
            b = d;
            d = c;
            fd = fc;
            c = b - g * (b - a);
            fc = f(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + g * (b - a);
            fd = f(d);
        }
    }
    ends.max(fc).max(fd)
}

impl FundamentalSolutions for RoeModes {
    fn psi(&self, t: f64) -> Result<Mat6> {
        Ok(self.jacobian(&self.local(t)?))
    }
    fn epoch(&self) -> f64 {
        self.t0
    }
    fn period(&self) -> f64 {
        TAU / self.n
    }
    fn kinds(&self) -> [ModeKind; 6] {
        ROE_KINDS
    }
    fn names(&self) -> [&'static str; 6] {
        ROE_NAMES
    }
    fn frame(&self) -> &'static str {
        "LVLH"
    }
    fn frequencies(&self) -> Vec<f64> {
        vec![self.n]
    }
    fn constants(&self, x: &Vec6, t: f64) -> Result<Vec6> {
        if t == self.t0 {
            Ok(self.initial_inv * x)
        } else {
            psi_solve(&self.psi(t)?, x, t)
        }
    }
}
