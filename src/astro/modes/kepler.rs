//! Keplerian fundamental solutions for an eccentric chief (B&S Eq. 17-25), and the analytic
//! linear relative motion they are built on.
//!
//! # The construction
//! Every solution of the linearised relative motion about a Keplerian chief is a linearised
//! deputy: a constant set of element differences. With the nonsingular set of B&S,
//! delta-alpha = (da, dtheta, di, dq1, dq2, dOmega) (theta = omega + f, q1 = e cos omega,
//! q2 = e sin omega), all but dtheta are constant and
//!
//! ```text
//! dtheta(t) = kappa^2 / eta^3 [ dlambda0 + dn (t - t0) - lambda_q1(theta) dq1 - lambda_q2(theta) dq2 ]
//! dlambda0  = eta^3 / kappa0^2 dtheta0 + lambda_q1(theta0) dq1 + lambda_q2(theta0) dq2
//! ```
//!
//! with lambda = omega + M the mean argument of latitude, dn = -3 n da / (2 a), and the
//! partials of lambda at fixed theta (derived here, not printed in the paper):
//! lambda_q1 = cos(omega) M_e - sin(omega) W, lambda_q2 = sin(omega) M_e + cos(omega) W,
//! M_e = -eta sin f (2 + e cos f) / kappa^2, W = (1 - eta^3 / kappa^2) / e.
//! This is B&S Eq. 19-20 (P_22 = kappa^2 / kappa0^2, P_24, P_25) with the secular term of
//! P_21 kept in time instead of being moved into the Jordan block. The spherical relative
//! state x_s = (dr, theta_r, phi_r, dr', theta_r', phi_r') is G_s(theta) delta-alpha (B&S Eq. 22,
//! checked row by row against the partials of r, theta, r', theta'), and the LVLH state is
//! F(theta)^-1 x_s (Eq. 21: x = dr, y = r theta_r, z = r phi_r with *time* derivatives
//! ydot = r theta_r' + r' theta_r). The out-of-plane rows are written directly:
//! phi_r = a cos(theta - theta0) + b sin(theta - theta0), which is what di and dOmega give;
//! this avoids G_s's dOmega column, which is singular for an equatorial chief.
//!
//! [`KeplerRelative::elementary`] is that 6x6 fundamental matrix (columns da, dtheta0,
//! phi_cos, dq1, dq2, phi_sin). A set of modes is elementary(t) W with the constant W chosen
//! so the modes start from their defining initial conditions. Every mode therefore satisfies
//! psi(t) = Phi(t, t0) psi(t0) exactly; `tests/kepler_modes.rs` checks it against the
//! integrated LVLH STM to 1e-9.
//!
//! # The spherical modes (B&S Eq. 17, 23-25) and where the print is wrong
//! The spherical modes start from the columns v_i of Eq. 23 (mapped by F(theta0)^-1):
//! v1 = theta_r (along-track rotation, a line in y), v2 = phi_r, v3 = dr' - A/(gamma a) theta_r'
//! (the teardrop; the theta_r' part makes its da zero), v4 = phi_r', v5 = the chief's velocity
//! in spherical coordinates, i.e. a time shift (the offset circle: x = r', y = h / r, a circle of
//! radius e mu/h centred at mu/h), v6 = theta_r' (the drift). With the print's v5 scale,
//! 2 R21 a / gamma (A C gamma a, (B+1)^2 C, B gamma a, -2 A (B+1)), the Jordan form of Eq. 17
//! holds: psi_6(theta) - (theta - theta0) psi_5(theta) is 2 pi-periodic in theta (tested).
//! Readings and errata (REPRO.md):
//! - Eq. 24f second line is garbage; eta = sqrt(1 - q1^2 - q2^2).
//! - Eq. 20b's arctan must be continued in theta; here the secular part is n (t - t0) from
//!   Kepler's equation with an unwrapped anomaly, so there is no branch to continue.
//! - Eq. 25a's `r` is r0 (the constants are V^-1 F(theta0) x0, which gives
//!   c1 = theta_r0 + kappa0^2 / (A p) dr0 = theta_r0 - v_t0 / (v_r0 r0) dr0).
//! - The q1 = 0 singularity is an artifact of the printed closed forms of P_21 and P_25 (both
//!   divide by q1). The partials above are regular at q1 = 0, so omega = 270 deg exactly works
//!   and gives modes continuous with the paper's 270.001 deg.
//! - e sin f0 = 0 is intrinsic: A = -e sin f0 = 0 makes v5 a combination of v1 and v3, so the
//!   basis of Eq. 23 loses rank. [`SphericalModes::new`] refuses it and names the fix;
//!   [`nearby_chief`] is the paper's "nearby conditions" (the epsilon option of scripts).

use super::{FundamentalSolutions, ModeKind};
use crate::astro::kepler::chief::{KeplerChief, Kinematics};
use crate::astro::kepler::Elements;
use crate::astro::linalg;
use crate::astro::{Error, Mat6, Result};
use std::f64::consts::FRAC_PI_2;

/// Smallest eccentricity the eccentric modes accept (the partials divide by e); below it use
/// the CW modes.
pub const MIN_ECCENTRICITY: f64 = 1e-6;

/// Smallest |e sin f0| the spherical modes accept: below it the basis of Eq. 23 is singular.
pub const MIN_E_SIN_F0: f64 = 1e-8;

/// Chief quantities at one instant.
#[derive(Debug, Clone, Copy)]
struct Local {
    theta: f64,
    r: f64,
    rdot: f64,
    thetadot: f64,
    kappa: f64,
    lq1: f64,
    lq2: f64,
    /// n (t - t0).
    nt: f64,
}

/// The analytic linear relative motion about a Keplerian chief (see the module doc).
#[derive(Debug, Clone)]
pub struct KeplerRelative {
    /// The (two-body) chief whose kinematics the motion is built on.
    pub chief: KeplerChief,
    eta: f64,
    q1: f64,
    q2: f64,
    at0: Local,
}

impl KeplerRelative {
    /// The relative motion about `elements` (epoch t0, two-body with `mu`), e >=
    /// [`MIN_ECCENTRICITY`].
    pub fn new(elements: &Elements, mu: f64, t0: f64) -> Result<Self> {
        let chief = KeplerChief::two_body(elements, mu, t0)?;
        let el = chief.elements;
        if el.e < MIN_ECCENTRICITY {
            return Err(Error::invalid(
                "eccentricity",
                format!(
                    "the eccentric Keplerian modes need e >= {MIN_ECCENTRICITY:e}, got e = {}; use the ROE modes (\"roe\", the default) or the CW modes (\"cw\") for a circular chief",
                    el.e
                ),
            ));
        }
        let mut s = KeplerRelative {
            chief,
            eta: (1.0 - el.e * el.e).sqrt(),
            q1: el.e * el.argp.cos(),
            q2: el.e * el.argp.sin(),
            at0: Local {
                theta: 0.0,
                r: 0.0,
                rdot: 0.0,
                thetadot: 0.0,
                kappa: 0.0,
                lq1: 0.0,
                lq2: 0.0,
                nt: 0.0,
            },
        };
        s.at0 = s.local_of(&chief.kinematics_at_anomaly(el.f, 0.0));
        Ok(s)
    }

    /// The epoch t0 (s).
    pub fn t0(&self) -> f64 {
        self.chief.t0
    }

    /// Chief period (s).
    pub fn period(&self) -> f64 {
        self.chief.period()
    }

    /// Mean motion n (rad/s).
    pub fn mean_motion(&self) -> f64 {
        self.chief.mean_motion()
    }

    /// Argument of latitude of the chief at time t (unwrapped: theta0 + 2 pi per revolution).
    pub fn argument_of_latitude(&self, t: f64) -> Result<f64> {
        Ok(self.local(t)?.theta)
    }

    /// The chief's kinematics and the partials of the mean argument of latitude there.
    fn local_of(&self, k: &Kinematics) -> Local {
        let e = self.chief.elements.e;
        let (sf, cf, kappa) = (k.sin_f, k.cos_f, k.kappa);
        let eta = self.eta;
        let k2 = kappa * kappa;
        // Partials of the mean argument of latitude at fixed theta (module doc).
        let m_e = -eta * sf * (2.0 + e * cf) / k2;
        let w = (1.0 - eta * eta * eta / k2) / e;
        let (so, co) = self.chief.elements.argp.sin_cos();
        Local {
            theta: k.theta,
            r: k.r,
            rdot: k.rdot,
            thetadot: k.thetadot,
            kappa,
            lq1: co * m_e - so * w,
            lq2: so * m_e + co * w,
            nt: k.nt,
        }
    }

    fn local(&self, t: f64) -> Result<Local> {
        Ok(self.local_of(&self.chief.kinematics(t)?))
    }

    /// The fundamental matrix of linearised deputies: LVLH states [km, km/s] at time t of the
    /// element directions (da, dtheta0, phi_cos, dq1, dq2, phi_sin) set at the epoch
    /// (module doc; B&S Eq. 18-22 with the secular term kept in time).
    pub fn elementary(&self, t: f64) -> Result<Mat6> {
        let l = self.local(t)?;
        Ok(self.elementary_at(&l))
    }

    fn elementary_at(&self, l: &Local) -> Mat6 {
        let (a, p, h, eta) = (
            self.chief.elements.a,
            self.chief.semi_latus_rectum(),
            self.chief.angular_momentum(),
            self.eta,
        );
        let (q1, q2) = (self.q1, self.q2);
        let l0 = &self.at0;
        let (st, ct) = l.theta.sin_cos();
        let (r, vr, td) = (l.r, l.rdot, l.thetadot);
        let g = l.kappa * l.kappa / (eta * eta * eta);
        // dtheta(t) per unit of (da, dtheta0, dq1, dq2) (B&S Eq. 19-20, secular part in time).
        let dth = [
            -1.5 / a * g * l.nt,
            l.kappa * l.kappa / (l0.kappa * l0.kappa),
            g * (l0.lq1 - l.lq1),
            g * (l0.lq2 - l.lq2),
        ];
        // Rows of G_s (B&S Eq. 22), in-plane block, for (da, dq1, dq2); dtheta enters via dth.
        let dr_th = vr * r / (r * td);
        let drdot_th = (1.0 / r - 1.0 / p) * h;
        let thd_th = -2.0 * vr / r;
        let dr_e = [r / a, -(r / p) * (2.0 * a * q1 + r * ct), -(r / p) * (2.0 * a * q2 + r * st)];
        let drdot_e = [-vr / (2.0 * a), (vr * a * q1 + h * st) / p, (vr * a * q2 - h * ct) / p];
        let thd_e = [
            -1.5 * td / a,
            td / p * (3.0 * a * q1 + 2.0 * r * ct),
            td / p * (3.0 * a * q2 + 2.0 * r * st),
        ];
        // Own-element parts of the G_s rows for (da, dtheta0, dq1, dq2); dtheta0 has none.
        let own_dr = [dr_e[0], 0.0, dr_e[1], dr_e[2]];
        let own_drdot = [drdot_e[0], 0.0, drdot_e[1], drdot_e[2]];
        let own_thd = [thd_e[0], 0.0, thd_e[1], thd_e[2]];
        let mut m = Mat6::zeros();
        for (k, col) in [0usize, 1, 3, 4].into_iter().enumerate() {
            let dr = own_dr[k] + dr_th * dth[k];
            let theta_r = dth[k];
            let drdot = own_drdot[k] + drdot_th * dth[k];
            let theta_rd = own_thd[k] + thd_th * dth[k];
            // F(theta)^-1 (B&S Eq. 21 inverted): x = dr, y = r theta_r, ydot = r theta_r' + r' theta_r.
            m[(0, col)] = dr;
            m[(1, col)] = r * theta_r;
            m[(3, col)] = drdot;
            m[(4, col)] = r * theta_rd + vr * theta_r;
        }
        // Out-of-plane: phi_r = cos(theta - theta0) (col 2), sin(theta - theta0) (col 5).
        let (sd, cd) = (l.theta - l0.theta).sin_cos();
        for (col, phi, phid) in [(2usize, cd, -td * sd), (5, sd, td * cd)] {
            m[(2, col)] = r * phi;
            m[(5, col)] = r * phid + vr * phi;
        }
        m
    }
}

/// The chief the paper's "nearby conditions" replace a singular one with: when
/// |e sin f0| < epsilon, the epoch true anomaly moves so that |e sin f0| = epsilon (sign of
/// sin f0 kept, cos f0's sign kept) and omega moves the other way so theta0 is unchanged; an
/// eccentricity below epsilon becomes epsilon with f0 = 90 deg (theta0 kept). Other chiefs are
/// returned unchanged. The modes of the nearby chief satisfy the true chief's STM only to
/// O(epsilon).
pub fn nearby_chief(el: &Elements, epsilon: f64) -> Result<Elements> {
    if !(epsilon.is_finite() && epsilon > 0.0 && epsilon < 0.1) {
        return Err(Error::invalid("epsilon", format!("epsilon = {epsilon} must be in (0, 0.1)")));
    }
    let theta0 = el.argp + el.f;
    if el.e < epsilon {
        return Elements::new(el.a, epsilon, el.i, el.raan, theta0 - FRAC_PI_2, FRAC_PI_2);
    }
    let (sf, cf) = el.f.sin_cos();
    if (el.e * sf).abs() >= epsilon {
        return Ok(*el);
    }
    let s = epsilon / el.e * if sf < 0.0 { -1.0 } else { 1.0 };
    let c = (1.0 - s * s).sqrt() * if cf < 0.0 { -1.0 } else { 1.0 };
    let revs = (el.f / std::f64::consts::TAU).round() * std::f64::consts::TAU;
    let f = revs + s.atan2(c);
    Elements::new(el.a, el.e, el.i, el.raan, theta0 - f, f)
}

/// B&S Eq. 17-25: the spherical Keplerian modes, linearly mapped to Cartesian LVLH
/// (unnormalised; wrap in [`super::Normalized`] for Eq. 26).
#[derive(Debug, Clone)]
pub struct SphericalModes {
    /// The relative motion the modes live in.
    pub motion: KeplerRelative,
    /// Initial conditions of the six modes in Cartesian LVLH: F(theta0)^-1 V (Eq. 21, 23).
    pub initial: Mat6,
    /// elementary(t) weights: Psi(t) = elementary(t) W.
    w: Mat6,
    /// Psi(t0)^-1 (B&S Eq. 25 for the spherical basis).
    initial_inv: Mat6,
}

impl SphericalModes {
    /// The spherical modes about `elements` (epoch t0). Errors: e < [`MIN_ECCENTRICITY`]
    /// (use CW modes), |e sin f0| < [`MIN_E_SIN_F0`] (basis singular; move the epoch or use
    /// [`nearby_chief`]).
    pub fn new(elements: &Elements, mu: f64, t0: f64) -> Result<Self> {
        let motion = KeplerRelative::new(elements, mu, t0)?;
        let el = &motion.chief.elements;
        let esf = el.e * el.f.sin();
        if esf.abs() < MIN_E_SIN_F0 {
            return Err(Error::Singular {
                what: "spherical Keplerian modes",
                reason: format!(
                    "e sin f0 = {esf:.3e} (e = {}, f0 = {} deg): the basis of B&S Eq. 23 loses rank at periapsis and apoapsis. Move the epoch (e.g. f: deg(90)), use the paper's nearby chief (scripts: modes(\"spherical\", #{{ epsilon: 1e-6 }})), or use the \"roe\" (default) or \"cartesian\" modes",
                    el.e,
                    el.f.to_degrees()
                ),
            });
        }
        let v = Self::basis(&motion);
        let initial = v;
        let w = linalg::solve(&motion.elementary(t0)?, &initial, "spherical-mode weights")?;
        let initial_inv = linalg::solve(&initial, &Mat6::identity(), "spherical mode basis")?;
        Ok(SphericalModes { motion, initial, w, initial_inv })
    }

    /// B&S Eq. 23-24 mapped to Cartesian by F(theta0)^-1 (Eq. 21): column i is psi_i(t0).
    fn basis(m: &KeplerRelative) -> Mat6 {
        let l0 = &m.at0;
        let (a, mu, h) = (m.chief.elements.a, m.chief.mu(), m.chief.angular_momentum());
        let (st, ct) = l0.theta.sin_cos();
        let r0 = l0.r;
        let aa = m.q2 * ct - m.q1 * st; // Eq. 24b
        let bb = m.q1 * ct + m.q2 * st; // Eq. 24c
        let gamma = aa * aa + bb * bb - 1.0; // Eq. 24e
        let cc = h * r0 * r0 / (a * mu * gamma); // Eq. 24d
        let r21 = -1.5 * a * m.eta / (r0 * r0); // Eq. 24a
        let k5 = 2.0 * r21 * a / gamma;
        // Spherical columns (dr, theta_r, phi_r, dr', theta_r', phi_r').
        let mut vs = Mat6::zeros();
        vs[(1, 0)] = 1.0;
        vs[(2, 1)] = 1.0;
        vs[(3, 2)] = 1.0;
        vs[(4, 2)] = -aa / (gamma * a);
        vs[(5, 3)] = 1.0;
        vs[(0, 4)] = k5 * aa * cc * gamma * a;
        vs[(1, 4)] = k5 * (bb + 1.0) * (bb + 1.0) * cc;
        vs[(3, 4)] = k5 * bb * gamma * a;
        vs[(4, 4)] = k5 * (-2.0 * aa * (bb + 1.0));
        vs[(4, 5)] = 1.0;
        spherical_to_cartesian(&vs, r0, l0.rdot)
    }
}

/// F(theta)^-1 applied to the columns of a spherical-coordinate matrix (B&S Eq. 21).
fn spherical_to_cartesian(vs: &Mat6, r: f64, rdot: f64) -> Mat6 {
    let mut out = Mat6::zeros();
    for j in 0..6 {
        out[(0, j)] = vs[(0, j)];
        out[(1, j)] = r * vs[(1, j)];
        out[(2, j)] = r * vs[(2, j)];
        out[(3, j)] = vs[(3, j)];
        out[(4, j)] = r * vs[(4, j)] + rdot * vs[(1, j)];
        out[(5, j)] = r * vs[(5, j)] + rdot * vs[(2, j)];
    }
    out
}

/// Names of the spherical modes (B&S Sec. II.A, Fig. 2).
pub const SPHERICAL_NAMES: [&str; 6] = [
    "along-track line",
    "out-of-plane (cos)",
    "teardrop",
    "out-of-plane (sin)",
    "offset circle",
    "drift",
];

/// Kinds of the Keplerian modes (both bases): five periodic, mode 6 drifts.
pub const KEPLER_KINDS: [ModeKind; 6] = [
    ModeKind::Periodic,
    ModeKind::Periodic,
    ModeKind::Periodic,
    ModeKind::Periodic,
    ModeKind::Periodic,
    ModeKind::Drift,
];

impl FundamentalSolutions for SphericalModes {
    fn psi(&self, t: f64) -> Result<Mat6> {
        Ok(self.motion.elementary(t)? * self.w)
    }
    fn epoch(&self) -> f64 {
        self.motion.t0()
    }
    fn period(&self) -> f64 {
        self.motion.period()
    }
    fn kinds(&self) -> [ModeKind; 6] {
        KEPLER_KINDS
    }
    fn names(&self) -> [&'static str; 6] {
        SPHERICAL_NAMES
    }
    fn frame(&self) -> &'static str {
        "LVLH"
    }
    fn frequencies(&self) -> Vec<f64> {
        vec![self.motion.mean_motion()]
    }
    fn constants(&self, x: &crate::astro::Vec6, t: f64) -> Result<crate::astro::Vec6> {
        if t == self.motion.t0() {
            Ok(self.initial_inv * x)
        } else {
            super::psi_solve(&self.psi(t)?, x, t)
        }
    }
}

/// A Keplerian mode set as elementary(t) W, for other bases on the same motion.
pub(super) fn weights_for(motion: &KeplerRelative, initial: &Mat6) -> Result<Mat6> {
    linalg::solve(&motion.elementary(motion.t0())?, initial, "mode weights")
}
