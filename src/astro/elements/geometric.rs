//! Elliott & Bosanac geometric relative elements about a CR3BP periodic orbit with an
//! oscillatory mode (E&B Eq. 18-51): the out-of-plane distance h from the center plane, the
//! ellipse size eps and the phase theta, with their rates, and the non-singular set
//! (h, alpha = eps cos theta, beta = eps sin theta) with rates.
//!
//! The construction, in order:
//! 1. the LVLH-frame monodromy M = Phi(T, 0) of the relative dynamics along the target (E&B Eq.
//!    18-19, [`Cr3bpRelative::propagate_stm`]), its multipliers on the unit circle and the
//!    complex eigenvector of the chosen oscillatory mode ([`oscillatory_modes`], [`select_mode`]);
//! 2. the normalisation of E&B Eq. 26-31 and the two sign checks ([`normalize_eigenvector`]);
//! 3. the eigenvector at any time by E&B Eq. 20, q~' = A q~, i.e. q~(t) = Phi(t, 0) q~(0); for t
//!    outside [0, T], q~(t + kT) = lambda^k q~(t) since M q~ = lambda q~ (so one period of STM
//!    serves any time, before or after the epoch);
//! 4. the center plane at t ([`CenterPlane`]): R = [n-hat r_r r_i] (E&B Eq. 41) and its rate,
//!    and the maps between the LVLH relative state q = (rho, rho') and the elements.
//!
//! Units: everything is nondimensional (LU, TU, rad); [`ElementSet::describe`] prints km, m/s,
//! rad, rad/s with a system's units. Times are measured from the orbit's epoch (t = 0 at the
//! state the orbit was given with).
//!
//! Readings of the OCR text (each verified numerically in tests/geometric_elements.rs):
//! * Eq. 22 prints q~ = q~_r +- i q~_i: one member of the conjugate pair; which one is fixed by
//!   the first sign check.
//! * Eq. 28: [Re q~_1, Im q~_1] = E R(Theta) with R(Theta) = [[cos, sin], [-sin, cos]] for
//!   q~_1 = e^{i Theta} q~_0, so R(Theta) = V of the SVD E = U Sigma V^T gives Re q~_1 = sigma_1 u_1
//!   (the semi-major axis). An SVD may return V with det V = -1 (a reflection, not of the form
//!   of Eq. 28): the sign of its second column (and of u_2) is free, and is flipped to make V a
//!   rotation.
//! * Eq. 31 divides by the norm of the *position* part r_r of Re q~_1, so |r_r| = 1 and eps has
//!   units of length.
//! * The sign checks: "a" is the semi-major axis r_r of q~_2; o_h and o_theta are the LVLH axes,
//!   (0, 0, 1) and (0, 1, 0) in LVLH components.
//! * Eq. 39 prints `eps theta sin theta`: the term is eps theta-dot sin theta.
//! * Eq. 46 prints `h-dot n-hat + h-dot n-hat-dot`: the second term is h n-hat-dot.
//! * Eq. 50 prints `alpha alpha-dot + beta beta`: the numerator is alpha alpha-dot + beta
//!   beta-dot.
//! * Eq. 45's tan^-1(beta / alpha) is the four-quadrant atan2(beta, alpha), theta in (-pi, pi].
//! * Eq. 48: n-hat-dot is the rate of the unit normal, (n' - n-hat (n-hat . n')) / |n| with
//!   n' = v_r x r_i + r_r x v_i (the position rates of q~ are its velocity parts, E&B Eq. 20).
//!
//! Round-off in the sign checks (REPRO.md): at a halo's apolune the semi-major axis lies in the
//! orbit's symmetry plane, so a . o_theta is zero up to round-off (~1e-11 for the NRHO). A check
//! whose value is within [`SIGN_CHECK_TOLERANCE`] of zero is decided by the next LVLH axis
//! instead, deterministically: for n-hat . o_h the order is o_h, o_r, o_theta; for a . o_theta it is
//! o_theta, o_r, o_h. [`SignChecks`] records which axis decided.

use crate::astro::dynamics::cr3bp_relative::{Cr3bpRelative, Vec12};
use crate::astro::frames::cr3bp_lvlh::Cr3bpLvlh;
use crate::astro::integrate::{Options, StmTrajectory};
use crate::astro::linalg::{self, CVec6};
use crate::astro::monodromy::spectrum;
use crate::astro::periodic::PeriodicOrbit;
use crate::astro::{Error, Mat3, Mat6, Result, Vec3, Vec6};
use nalgebra::{Complex, SMatrix};

/// A sign check closer to zero than this (the vectors are unit) is decided by the next axis.
pub const SIGN_CHECK_TOLERANCE: f64 = 1e-9;

/// Which oscillatory mode defines the center plane.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ModeChoice {
    /// The only oscillatory mode, or the in-plane one when there are two.
    #[default]
    Default,
    /// The oscillatory mode whose eigenvector lies mostly in the primaries' plane (xy).
    InPlane,
    /// The oscillatory mode whose eigenvector lies mostly along the rotating z axis.
    OutOfPlane,
}

impl ModeChoice {
    /// Parse "default", "in-plane" / "in_plane" / "inplane", "out-of-plane" / ....
    pub fn parse(text: &str) -> Result<Self> {
        let t = text.to_ascii_lowercase().replace(['_', ' '], "-");
        match t.as_str() {
            "default" => Ok(ModeChoice::Default),
            "in-plane" | "inplane" => Ok(ModeChoice::InPlane),
            "out-of-plane" | "outofplane" => Ok(ModeChoice::OutOfPlane),
            _ => Err(Error::invalid(
                "oscillatory mode",
                format!("\"{text}\": use \"default\", \"in-plane\" or \"out-of-plane\""),
            )),
        }
    }
}

/// An oscillatory mode of the LVLH monodromy: a multiplier on the unit circle (Im > 0 member
/// of its pair) with its eigenvector as returned by the eigen-solver.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OscillatoryMode {
    /// The multiplier lambda = e^{i omega T}.
    pub multiplier: Complex<f64>,
    /// Eigenvector of the LVLH monodromy (any complex scaling).
    pub eigenvector: CVec6,
    /// Fraction of the position part's squared modulus along the rotating z axis: near 0 for
    /// an in-plane mode, near 1 for an out-of-plane one.
    pub out_of_plane_fraction: f64,
}

impl OscillatoryMode {
    /// Whether this mode counts as in-plane (less than half its position along z).
    pub fn is_in_plane(&self) -> bool {
        self.out_of_plane_fraction < 0.5
    }
}

/// The oscillatory eigenpairs of the LVLH monodromy: the center pairs of the classification
/// ([`spectrum::classify`]), each by its Im > 0 member. `eigenpairs` are (multiplier,
/// eigenvector) in LVLH components; `frame0` is the LVLH frame at the epoch (for the
/// out-of-plane fraction in the rotating frame).
pub fn oscillatory_modes(
    eigenpairs: &[(Complex<f64>, CVec6)],
    frame0: &Cr3bpLvlh,
) -> Vec<OscillatoryMode> {
    let ct = frame0.rotation().transpose();
    let multipliers: Vec<Complex<f64>> = eigenpairs.iter().map(|(l, _)| *l).collect();
    let spectrum = spectrum::classify(&multipliers);
    let mut modes: Vec<OscillatoryMode> = eigenpairs
        .iter()
        .enumerate()
        .filter(|(i, _)| spectrum.is_center_member(*i))
        .map(|(_, (l, v))| {
            let re = ct * Vec3::new(v[0].re, v[1].re, v[2].re);
            let im = ct * Vec3::new(v[0].im, v[1].im, v[2].im);
            let total = re.norm_squared() + im.norm_squared();
            let z = re.z * re.z + im.z * im.z;
            let fraction = if total > 0.0 { z / total } else { 0.0 };
            OscillatoryMode { multiplier: *l, eigenvector: *v, out_of_plane_fraction: fraction }
        })
        .collect();
    modes.sort_by(|a, b| a.out_of_plane_fraction.total_cmp(&b.out_of_plane_fraction));
    modes
}

/// Choose a mode from [`oscillatory_modes`] (sorted in-plane first). Errors: no oscillatory
/// mode at all (the orbit has no multiplier on the unit circle besides the trivial pair), or
/// the requested kind is not among them. `multipliers` are only quoted in the messages.
pub fn select_mode(
    modes: &[OscillatoryMode],
    choice: ModeChoice,
    multipliers: &[Complex<f64>],
) -> Result<OscillatoryMode> {
    let list = || {
        multipliers
            .iter()
            .map(|l| format!("{:.6}{:+.6}i (|l| = {:.6})", l.re, l.im, l.norm()))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let first = modes.first().ok_or_else(|| Error::Singular {
        what: "geometric element set",
        reason: format!(
            "the orbit has no oscillatory mode (no monodromy multiplier on the unit circle \
             besides the trivial pair); multipliers: {}",
            list()
        ),
    })?;
    let found = match choice {
        ModeChoice::Default => Some(first),
        ModeChoice::InPlane => modes.iter().find(|m| m.is_in_plane()),
        ModeChoice::OutOfPlane => modes.iter().rev().find(|m| !m.is_in_plane()),
    };
    found.copied().ok_or_else(|| {
        let have = modes
            .iter()
            .map(|m| {
                format!(
                    "{} (multiplier angle {:.6} rad, out-of-plane fraction {:.3})",
                    if m.is_in_plane() { "in-plane" } else { "out-of-plane" },
                    m.multiplier.arg(),
                    m.out_of_plane_fraction
                )
            })
            .collect::<Vec<_>>()
            .join("; ");
        Error::invalid(
            "oscillatory mode",
            format!("the orbit has no {choice:?} oscillatory mode; it has: {have}"),
        )
    })
}

/// Which LVLH axis decided a sign check.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Axis {
    /// o_r (radial).
    Radial,
    /// o_theta (along-track).
    AlongTrack,
    /// o_h (cross-track).
    CrossTrack,
}

/// The outcome of the two sign checks of E&B (after Eq. 31).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SignChecks {
    /// n-hat . o_h of q~_2 before the check.
    pub normal_dot_cross_track: f64,
    /// Whether q~_2 was conjugated (first check).
    pub conjugated: bool,
    /// The axis that decided the first check (o_h unless n-hat . o_h is round-off).
    pub normal_axis: Axis,
    /// a . o_theta before the second check (a = r_r after the first check).
    pub axis_dot_along_track: f64,
    /// Whether q~_2 was multiplied by -1 (second check).
    pub negated: bool,
    /// The axis that decided the second check (o_theta unless a . o_theta is round-off).
    pub semi_major_axis: Axis,
}

fn component(v: &Vec3, axis: Axis) -> f64 {
    match axis {
        Axis::Radial => v.x,
        Axis::AlongTrack => v.y,
        Axis::CrossTrack => v.z,
    }
}

/// The first axis in `order` on which the unit vector `v` is clearly nonzero (the last one
/// otherwise), and the component there.
fn deciding(v: &Vec3, order: [Axis; 3]) -> (Axis, f64) {
    for axis in order {
        let c = component(v, axis);
        if c.abs() > SIGN_CHECK_TOLERANCE {
            return (axis, c);
        }
    }
    (order[2], component(v, order[2]))
}

fn split(v: &CVec6) -> (Vec6, Vec6) {
    (v.map(|z| z.re), v.map(|z| z.im))
}

#[cfg(test)]
fn join(re: &Vec6, im: &Vec6) -> CVec6 {
    CVec6::from_fn(|i, _| Complex::new(re[i], im[i]))
}

/// E&B Eq. 26-31 and the sign checks: align Re q~ with the semi-major axis of the 6-D ellipse
/// (SVD of E = [Re q~_0, Im q~_0]), scale to |r_r| = 1, then conjugate if n-hat . o_h < 0 and
/// negate if a . o_theta < 0 (near-zero checks decided by the next axis, see the module doc).
/// `q0` is in LVLH components at the epoch.
pub fn normalize_eigenvector(q0: &CVec6) -> Result<(CVec6, SignChecks)> {
    let (re, im) = split(q0);
    let mut e = SMatrix::<f64, 6, 2>::zeros();
    e.set_column(0, &re);
    e.set_column(1, &im);
    // E&B Eq. 26-27.
    let svd = e.svd(false, true);
    let vt = svd.v_t.ok_or_else(|| Error::Singular {
        what: "eigenvector normalisation",
        reason: "the SVD returned no right singular vectors".into(),
    })?;
    // Columns of V are the rows of V^T; make V a rotation (Eq. 28) by flipping column 2.
    let (v00, v01) = (vt[(0, 0)], vt[(1, 0)]);
    let det = vt[(0, 0)] * vt[(1, 1)] - vt[(0, 1)] * vt[(1, 0)];
    if !det.is_finite() || svd.singular_values[0] <= 0.0 {
        return Err(Error::Singular {
            what: "eigenvector normalisation",
            reason: format!("eigenvector {q0:?} is zero or not finite"),
        });
    }
    // V = [[cos, sin], [-sin, cos]]: V[0][0] = cos Theta, V[0][1] = sin Theta (Eq. 28). V[0][1]
    // is the first entry of V's second column, the (0, 1) entry of V, i.e. V^T (1, 0); flipping
    // the second column for det V = -1 flips it.
    let sin_t = if det < 0.0 { -v01 } else { v01 };
    let theta = sin_t.atan2(v00);
    // E&B Eq. 29-30.
    let c = Complex::new(theta.cos(), theta.sin());
    let q1 = q0.map(|z| z * c);
    // E&B Eq. 31.
    let (re1, _) = split(&q1);
    let rr = Vec3::new(re1[0], re1[1], re1[2]).norm();
    if !(rr.is_finite() && rr > 0.0) {
        return Err(Error::Singular {
            what: "eigenvector normalisation",
            reason: format!("the semi-major axis has no position part (|r_r| = {rr:e})"),
        });
    }
    let mut q2 = q1.map(|z| z / rr);
    // First sign check: n-hat . o_h < 0 -> conjugate.
    let (re2, im2) = split(&q2);
    let n = Vec3::new(re2[0], re2[1], re2[2]).cross(&Vec3::new(im2[0], im2[1], im2[2]));
    let nn = n.norm();
    if !(nn.is_finite() && nn > 0.0) {
        return Err(degenerate_plane(nn));
    }
    let n_hat = n / nn;
    let (normal_axis, nc) = deciding(&n_hat, [Axis::CrossTrack, Axis::Radial, Axis::AlongTrack]);
    let conjugated = nc < 0.0;
    if conjugated {
        q2 = q2.map(|z| z.conj());
    }
    // Second sign check: a . o_theta < 0 -> multiply by -1 (a = r_r, unchanged by conjugation).
    let a = Vec3::new(q2[0].re, q2[1].re, q2[2].re);
    let (semi_major_axis, ac) = deciding(&a, [Axis::AlongTrack, Axis::Radial, Axis::CrossTrack]);
    let negated = ac < 0.0;
    if negated {
        q2 = -q2;
    }
    Ok((
        q2,
        SignChecks {
            normal_dot_cross_track: n_hat.z,
            conjugated,
            normal_axis,
            axis_dot_along_track: a.y,
            negated,
            semi_major_axis,
        },
    ))
}

fn degenerate_plane(nn: f64) -> Error {
    Error::Singular {
        what: "center plane",
        reason: format!(
            "the real and imaginary position parts of the eigenvector are collinear \
             (|r_r x r_i| = {nn:.3e}): R = [n-hat r_r r_i] (E&B Eq. 41) is not invertible; \
             for a planar orbit use its in-plane mode"
        ),
    }
}

/// E&B Eq. 32-33: the geometric elements (h, eps, theta) and their rates. Nondimensional: h,
/// eps in LU, theta in rad, rates per TU.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ElementSet {
    /// Distance from the center plane along n-hat.
    pub h: f64,
    /// Size of the relative ellipse through the chaser's projection on the center plane.
    pub eps: f64,
    /// Phase on that ellipse from r_r, rad.
    pub theta: f64,
    /// dh/dt.
    pub hdot: f64,
    /// d eps/dt.
    pub epsdot: f64,
    /// d theta/dt, rad per TU.
    pub thetadot: f64,
}

/// E&B Eq. 35-40: the non-singular quantities z = (h, alpha, beta) and their rates.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Nonsingular {
    /// Distance from the center plane along n-hat.
    pub h: f64,
    /// alpha = eps cos theta (Eq. 36).
    pub alpha: f64,
    /// beta = eps sin theta (Eq. 37).
    pub beta: f64,
    /// dh/dt.
    pub hdot: f64,
    /// Eq. 39.
    pub alphadot: f64,
    /// Eq. 40.
    pub betadot: f64,
}

impl Nonsingular {
    /// (h, alpha, beta, hdot, alphadot, betadot).
    pub fn to_vector(&self) -> Vec6 {
        Vec6::new(self.h, self.alpha, self.beta, self.hdot, self.alphadot, self.betadot)
    }
    /// From (h, alpha, beta, hdot, alphadot, betadot).
    pub fn from_vector(w: &Vec6) -> Self {
        Nonsingular { h: w[0], alpha: w[1], beta: w[2], hdot: w[3], alphadot: w[4], betadot: w[5] }
    }
    /// eps = sqrt(alpha^2 + beta^2) (Eq. 44).
    pub fn eps(&self) -> f64 {
        self.alpha.hypot(self.beta)
    }
    /// Whether eps is zero to round-off of z, where theta is undefined.
    pub fn is_singular(&self) -> bool {
        let scale = Vec3::new(self.h, self.alpha, self.beta).norm();
        let eps = self.eps();
        eps.is_nan() || eps <= 1e-14 * scale
    }
    /// E&B Eq. 44, 45, 50, 51: the geometric elements. `Error::Singular` at eps = 0 (the chaser
    /// on the n-hat axis, theta undefined): use the non-singular set there.
    pub fn to_elements(&self) -> Result<ElementSet> {
        if self.is_singular() {
            return Err(Error::Singular {
                what: "geometric element set",
                reason: format!(
                    "eps = {:e} (h = {:e}): theta is undefined at eps = 0; use the non-singular \
                     elements (h, alpha, beta) and their rates instead",
                    self.eps(),
                    self.h
                ),
            });
        }
        let eps = self.eps();
        let (a, b, ad, bd) = (self.alpha, self.beta, self.alphadot, self.betadot);
        Ok(ElementSet {
            h: self.h,
            eps,
            theta: b.atan2(a),
            hdot: self.hdot,
            epsdot: (a * ad + b * bd) / eps,
            thetadot: (a * bd - b * ad) / (eps * eps),
        })
    }
}

impl ElementSet {
    /// (h, eps, theta, hdot, epsdot, thetadot).
    pub fn to_vector(&self) -> Vec6 {
        Vec6::new(self.h, self.eps, self.theta, self.hdot, self.epsdot, self.thetadot)
    }
    /// From (h, eps, theta, hdot, epsdot, thetadot).
    pub fn from_vector(e: &Vec6) -> Self {
        ElementSet { h: e[0], eps: e[1], theta: e[2], hdot: e[3], epsdot: e[4], thetadot: e[5] }
    }
    /// E&B Eq. 36-37 and 39-40 (Eq. 39 with theta-dot): the non-singular quantities.
    pub fn to_nonsingular(&self) -> Nonsingular {
        let (s, c) = self.theta.sin_cos();
        Nonsingular {
            h: self.h,
            alpha: self.eps * c,
            beta: self.eps * s,
            hdot: self.hdot,
            alphadot: self.epsdot * c - self.eps * self.thetadot * s,
            betadot: self.epsdot * s + self.eps * self.thetadot * c,
        }
    }
    /// The elements in km, rad, m/s and rad/s with length unit `lu` (km) and time unit `tu`
    /// (s).
    pub fn describe(&self, lu: f64, tu: f64) -> String {
        let mps = lu / tu * 1000.0;
        format!(
            "ElementSet(h = {:.6} km, eps = {:.6} km, theta = {:.6} rad, hdot = {:.6e} m/s, \
             epsdot = {:.6e} m/s, thetadot = {:.6e} rad/s)",
            self.h * lu,
            self.eps * lu,
            self.theta,
            self.hdot * mps,
            self.epsdot * mps,
            self.thetadot / tu
        )
    }
}

impl Nonsingular {
    /// The quantities in km, m/s with length unit `lu` (km) and time unit `tu` (s).
    pub fn describe(&self, lu: f64, tu: f64) -> String {
        let mps = lu / tu * 1000.0;
        format!(
            "Nonsingular(h = {:.6} km, alpha = {:.6} km, beta = {:.6} km, hdot = {:.6e} m/s, \
             alphadot = {:.6e} m/s, betadot = {:.6e} m/s)",
            self.h * lu,
            self.alpha * lu,
            self.beta * lu,
            self.hdot * mps,
            self.alphadot * mps,
            self.betadot * mps
        )
    }
}

/// The center plane at one time: the propagated eigenvector, R = [n-hat r_r r_i] (E&B Eq. 41),
/// its rate R-dot = [n-hat-dot v_r v_i] (Eq. 48) and R^-1. LVLH components.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CenterPlane {
    /// Time from the epoch, TU.
    pub t: f64,
    /// The target's rotating-frame state at t.
    pub target: Vec6,
    /// Re q~(t) = (r_r, v_r).
    pub real: Vec6,
    /// Im q~(t) = (r_i, v_i).
    pub imag: Vec6,
    /// Unit normal n-hat = r_r x r_i / |r_r x r_i| (Eq. 25).
    pub normal: Vec3,
    /// Its rate n-hat-dot.
    pub normal_rate: Vec3,
    r: Mat3,
    rdot: Mat3,
    r_inv: Mat3,
}

impl CenterPlane {
    /// The plane of the eigenvector (Re, Im) at time `t` with the target state `target`.
    /// `Error::Singular` when r_r and r_i are collinear.
    pub fn new(t: f64, target: Vec6, real: Vec6, imag: Vec6) -> Result<Self> {
        let rr = Vec3::new(real[0], real[1], real[2]);
        let vr = Vec3::new(real[3], real[4], real[5]);
        let ri = Vec3::new(imag[0], imag[1], imag[2]);
        let vi = Vec3::new(imag[3], imag[4], imag[5]);
        let n = rr.cross(&ri);
        let nn = n.norm();
        // Collinear to round-off: |r_r x r_i| tiny against |r_r| |r_i|.
        if nn.is_nan() || nn <= 1e-10 * rr.norm() * ri.norm() {
            return Err(degenerate_plane(nn));
        }
        let n_hat = n / nn;
        let ndot = vr.cross(&ri) + rr.cross(&vi);
        let n_hat_dot = (ndot - n_hat * n_hat.dot(&ndot)) / nn;
        let r = Mat3::from_columns(&[n_hat, rr, ri]);
        let rdot = Mat3::from_columns(&[n_hat_dot, vr, vi]);
        let r_inv = linalg::inverse(&r, "center plane R = [n-hat r_r r_i] (E&B Eq. 41)")?;
        Ok(CenterPlane {
            t,
            target,
            real,
            imag,
            normal: n_hat,
            normal_rate: n_hat_dot,
            r,
            rdot,
            r_inv,
        })
    }

    /// E&B Eq. 41: R = [n-hat r_r r_i].
    pub fn basis(&self) -> Mat3 {
        self.r
    }

    /// E&B Eq. 48: R-dot = [n-hat-dot v_r v_i].
    pub fn basis_rate(&self) -> Mat3 {
        self.rdot
    }

    /// The linear map K from w = (z, z-dot) to q = (rho, rho') (E&B Eq. 42 and 47):
    /// K = [[R, 0], [R-dot, R]].
    pub fn nonsingular_to_state_matrix(&self) -> Mat6 {
        let mut k = Mat6::zeros();
        k.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.r);
        k.fixed_view_mut::<3, 3>(3, 0).copy_from(&self.rdot);
        k.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.r);
        k
    }

    /// K^-1 = [[R^-1, 0], [-R^-1 R-dot R^-1, R^-1]] (E&B Eq. 43 and 49).
    pub fn state_to_nonsingular_matrix(&self) -> Mat6 {
        let mut k = Mat6::zeros();
        k.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.r_inv);
        k.fixed_view_mut::<3, 3>(3, 0).copy_from(&(-self.r_inv * self.rdot * self.r_inv));
        k.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.r_inv);
        k
    }

    /// E&B Eq. 43 and 49: z = R^-1 rho, z-dot = R^-1 (rho' - R-dot z).
    pub fn nonsingular(&self, q: &Vec6) -> Nonsingular {
        let rho = Vec3::new(q[0], q[1], q[2]);
        let rho_p = Vec3::new(q[3], q[4], q[5]);
        let z = self.r_inv * rho;
        let zd = self.r_inv * (rho_p - self.rdot * z);
        Nonsingular { h: z.x, alpha: z.y, beta: z.z, hdot: zd.x, alphadot: zd.y, betadot: zd.z }
    }

    /// E&B Eq. 42 and 47: rho = R z, rho' = R-dot z + R z-dot.
    pub fn state_from_nonsingular(&self, w: &Nonsingular) -> Vec6 {
        let z = Vec3::new(w.h, w.alpha, w.beta);
        let zd = Vec3::new(w.hdot, w.alphadot, w.betadot);
        let rho = self.r * z;
        let rho_p = self.rdot * z + self.r * zd;
        Vec6::new(rho.x, rho.y, rho.z, rho_p.x, rho_p.y, rho_p.z)
    }

    /// E&B Eq. 43-45 and 49-51: the geometric elements of the LVLH relative state q.
    /// `Error::Singular` at eps = 0 (use [`CenterPlane::nonsingular`]).
    pub fn elements(&self, q: &Vec6) -> Result<ElementSet> {
        self.nonsingular(q).to_elements()
    }

    /// E&B Eq. 34 and 46 (through Eq. 36-40 and 42, 47): the LVLH relative state.
    pub fn state(&self, el: &ElementSet) -> Vec6 {
        self.state_from_nonsingular(&el.to_nonsingular())
    }
}

/// The geometric element set of one periodic orbit and oscillatory mode: the normalised
/// eigenvector at the epoch and the LVLH STM over one period, so that the center plane is
/// available at any time.
#[derive(Debug, Clone)]
pub struct GeometricElements {
    relative: Cr3bpRelative,
    period: f64,
    stm: StmTrajectory,
    mode: OscillatoryMode,
    eigenvector0: CVec6,
    checks: SignChecks,
    modes: Vec<OscillatoryMode>,
}

impl GeometricElements {
    /// The LVLH STM of the relative dynamics over one period from the epoch state `target0`
    /// (E&B Eq. 18-19; its final value is the LVLH monodromy).
    pub fn one_period(
        relative: &Cr3bpRelative,
        target0: &Vec6,
        period: f64,
        opts: &Options,
    ) -> Result<StmTrajectory> {
        if !(period.is_finite() && period > 0.0) {
            return Err(Error::invalid("period", format!("T = {period} must be positive")));
        }
        Cr3bpLvlh::new(&relative.cr3bp, target0)?;
        relative.propagate_stm(0.0, *target0, period, opts)
    }

    /// Integration tolerance (rtol = atol) of the one-period LVLH STM of [`Self::new`]:
    /// tighter than the default 1e-12 because the eigenvector at any time comes from it (at
    /// the NRHO perilune, 1e-12 leaves ~5e-8 / TU in the element rates of exact linear
    /// quasi-periodic motion, 1e-13 ~1e-9 / TU; 1e-14 is no better, round-off).
    pub const STM_TOLERANCE: f64 = 1e-13;

    /// The element set of a corrected periodic orbit (epoch t = 0 at `orbit.state0`): the
    /// LVLH monodromy over one period (E&B Eq. 18-19, rtol = atol = [`Self::STM_TOLERANCE`]),
    /// its multipliers and eigenvectors ([`spectrum::eigenvalues`], [`spectrum::eigenvector`]),
    /// the oscillatory mode chosen by `choice`, normalised by E&B Eq. 26-31.
    pub fn new(orbit: &PeriodicOrbit, choice: ModeChoice) -> Result<Self> {
        let relative = Cr3bpRelative { cr3bp: orbit.model.dynamics };
        let opts = Options::with_tol(Self::STM_TOLERANCE, Self::STM_TOLERANCE);
        let stm = Self::one_period(&relative, &orbit.state0, orbit.period, &opts)?;
        let m = stm.final_stm();
        let multipliers = spectrum::eigenvalues(&m)?;
        let classes = spectrum::classify(&multipliers);
        let mut pairs = Vec::new();
        for (i, l) in multipliers.into_iter().enumerate() {
            // Only the oscillatory modes need eigenvectors (not the trivial Jordan pair at +1,
            // where inverse iteration is inaccurate).
            if classes.is_center_member(i) {
                pairs.push((l, spectrum::eigenvector(&m, l)?));
            } else {
                pairs.push((l, CVec6::zeros()));
            }
        }
        Self::from_eigenpairs(relative, orbit.period, stm, &pairs, choice)
    }

    /// The element set from the one-period LVLH STM `stm` (from [`Self::one_period`]) and the
    /// eigenpairs (multiplier, eigenvector) of its monodromy `stm.final_stm()`, choosing the
    /// oscillatory mode by `choice` ([`select_mode`]) and normalising it (E&B Eq. 26-31).
    pub fn from_eigenpairs(
        relative: Cr3bpRelative,
        period: f64,
        stm: StmTrajectory,
        eigenpairs: &[(Complex<f64>, CVec6)],
        choice: ModeChoice,
    ) -> Result<Self> {
        let target0 = stm.initial_state();
        let frame0 = Cr3bpLvlh::new(&relative.cr3bp, &target0)?;
        let modes = oscillatory_modes(eigenpairs, &frame0);
        let multipliers: Vec<Complex<f64>> = eigenpairs.iter().map(|(l, _)| *l).collect();
        let mode = select_mode(&modes, choice, &multipliers)?;
        let (eigenvector0, checks) = normalize_eigenvector(&mode.eigenvector)?;
        // The conjugated eigenvector (first sign check) belongs to the conjugate multiplier.
        let mut mode = mode;
        if checks.conjugated {
            mode.multiplier = mode.multiplier.conj();
            mode.eigenvector = mode.eigenvector.map(|z| z.conj());
        }
        let ge = GeometricElements { relative, period, stm, mode, eigenvector0, checks, modes };
        // Reject a degenerate center plane now (e.g. the out-of-plane mode of a planar orbit).
        ge.center_plane(0.0)?;
        Ok(ge)
    }

    /// The orbit's period T, TU.
    pub fn period(&self) -> f64 {
        self.period
    }
    /// The relative dynamics.
    pub fn relative(&self) -> &Cr3bpRelative {
        &self.relative
    }
    /// The chosen oscillatory mode: the multiplier of the normalised eigenvector (the
    /// conjugate of the Im > 0 one if the first sign check conjugated) and the raw eigenvector
    /// (conjugated likewise).
    pub fn mode(&self) -> &OscillatoryMode {
        &self.mode
    }
    /// All oscillatory modes of the orbit, in-plane first.
    pub fn modes(&self) -> &[OscillatoryMode] {
        &self.modes
    }
    /// The normalised eigenvector q~ at the epoch (E&B Eq. 31 after the sign checks).
    pub fn eigenvector0(&self) -> CVec6 {
        self.eigenvector0
    }
    /// The sign checks applied.
    pub fn sign_checks(&self) -> SignChecks {
        self.checks
    }
    /// The LVLH monodromy M = Phi(T, 0).
    pub fn monodromy(&self) -> Mat6 {
        self.stm.final_stm()
    }
    /// The LVLH STM over one period.
    pub fn stm(&self) -> &StmTrajectory {
        &self.stm
    }

    /// Split t into k periods and tau in [0, T].
    fn reduce(&self, t: f64) -> Result<(i32, f64)> {
        if !t.is_finite() {
            return Err(Error::invalid("time", format!("t = {t} is not finite")));
        }
        let k = (t / self.period).floor();
        if k.abs() > 1e6 {
            return Err(Error::invalid("time", format!("t = {t} is more than 1e6 periods away")));
        }
        let tau = (t - k * self.period).clamp(0.0, self.period);
        Ok((k as i32, tau))
    }

    /// The target's rotating-frame state at t (periodic).
    pub fn target_at(&self, t: f64) -> Result<Vec6> {
        let (_, tau) = self.reduce(t)?;
        self.stm.state_at(tau)
    }

    /// E&B Eq. 20: the eigenvector at t, q~(t) = lambda^k Phi(tau, 0) q~(0) with t = kT + tau.
    /// Returns (Re q~(t), Im q~(t)).
    pub fn eigenvector_at(&self, t: f64) -> Result<(Vec6, Vec6)> {
        let (k, tau) = self.reduce(t)?;
        let phi = self.stm.stm_at(tau)?;
        let q = self.eigenvector0.map(|z| z * self.mode.multiplier.powi(k));
        let (re, im) = split(&q);
        Ok((phi * re, phi * im))
    }

    /// The center plane (E&B Eq. 41, 48) at t.
    pub fn center_plane(&self, t: f64) -> Result<CenterPlane> {
        let (k, tau) = self.reduce(t)?;
        let (target, phi) = self.stm.state_and_stm_at(tau)?;
        let q = self.eigenvector0.map(|z| z * self.mode.multiplier.powi(k));
        let (re, im) = split(&q);
        CenterPlane::new(t, target, phi * re, phi * im)
    }

    /// Geometric elements of the LVLH relative state q at t (E&B Eq. 43-45, 49-51).
    pub fn elements(&self, q: &Vec6, t: f64) -> Result<ElementSet> {
        self.center_plane(t)?.elements(q)
    }

    /// Non-singular elements of q at t (E&B Eq. 43, 49).
    pub fn nonsingular(&self, q: &Vec6, t: f64) -> Result<Nonsingular> {
        Ok(self.center_plane(t)?.nonsingular(q))
    }

    /// The LVLH relative state of the elements at t (E&B Eq. 34, 46).
    pub fn state(&self, el: &ElementSet, t: f64) -> Result<Vec6> {
        Ok(self.center_plane(t)?.state(el))
    }

    /// The LVLH relative state of the non-singular elements at t (E&B Eq. 42, 47).
    pub fn state_from_nonsingular(&self, w: &Nonsingular, t: f64) -> Result<Vec6> {
        Ok(self.center_plane(t)?.state_from_nonsingular(w))
    }

    /// Natural motion from the elements `w0` at `t0`: (t, q, non-singular elements) at
    /// `points` evenly spaced times over [t0, t1], from the nonlinear relative EOM (E&B Eq.
    /// 15-16) or, with `linear`, the linearised q' = A(target) q (Eq. 19), rtol = atol = 1e-12.
    pub fn natural_motion(
        &self,
        w0: &Nonsingular,
        t0: f64,
        t1: f64,
        points: usize,
        linear: bool,
    ) -> Result<Vec<(f64, Vec6, Nonsingular)>> {
        let q0 = self.state_from_nonsingular(w0, t0)?;
        let target0 = self.target_at(t0)?;
        let opts = Options::default();
        let rel = *self.relative();
        let sol = if linear {
            let rhs = |_t: f64, x: &Vec12, dx: &mut Vec12| {
                let tg = x.fixed_rows::<6>(0).into_owned();
                let q = x.fixed_rows::<6>(6).into_owned();
                let a = rel.plant(&tg);
                let mut d = Vec12::zeros();
                rel.rhs(0.0, x, &mut d);
                dx.fixed_rows_mut::<6>(0).copy_from(&d.fixed_rows::<6>(0));
                dx.fixed_rows_mut::<6>(6).copy_from(&(a * q));
            };
            let mut x0 = Vec12::zeros();
            x0.fixed_rows_mut::<6>(0).copy_from(&target0);
            x0.fixed_rows_mut::<6>(6).copy_from(&q0);
            crate::astro::integrate::solve(rhs, t0, x0, t1, &opts)?
        } else {
            rel.propagate(t0, target0, q0, t1, &opts)?.solution
        };
        let n = points.max(2);
        let mut out = Vec::with_capacity(n);
        let mut x = Vec12::zeros();
        for k in 0..n {
            let t = t0 + (t1 - t0) * k as f64 / (n - 1) as f64;
            sol.state_at_into(t, &mut x)?;
            let q = x.fixed_rows::<6>(6).into_owned();
            out.push((t, q, self.nonsingular(&q, t)?));
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normalisation_is_invariant_under_complex_scaling() {
        let re = Vec6::new(0.3, -0.8, 0.1, 0.02, 0.4, -0.1);
        let im = Vec6::new(0.5, 0.2, -0.3, -0.2, 0.05, 0.3);
        let q = join(&re, &im);
        let (a, _) = normalize_eigenvector(&q).unwrap();
        for phase in [0.3_f64, 1.7, -2.9] {
            let c = Complex::new(phase.cos(), phase.sin()) * 2.5;
            let (b, _) = normalize_eigenvector(&q.map(|z| z * c)).unwrap();
            assert!((a - b).norm() < 1e-12, "{phase}: {}", (a - b).norm());
            let (b, _) = normalize_eigenvector(&q.map(|z| z.conj() * c)).unwrap();
            assert!((a - b).norm() < 1e-12, "conj {phase}: {}", (a - b).norm());
        }
        // Unit semi-major position axis, aligned: Re . Im = 0 (principal axes).
        let (re, im) = split(&a);
        assert!((Vec3::new(re[0], re[1], re[2]).norm() - 1.0).abs() < 1e-14);
        assert!(re.dot(&im).abs() < 1e-14);
        assert!(re.norm() >= im.norm());
    }

    #[test]
    fn a_split_trivial_pair_is_not_an_oscillatory_mode() {
        // The unstable 4.8 d DRO (saddle and flip pairs only) with its trivial pair split into
        // a complex pair 1.15e-3 from +1 by the integration error: no oscillatory mode (the
        // former filter, 1e-3 from +1 on the unit circle, returned the split pair).
        let cr3bp = crate::astro::dynamics::cr3bp::Cr3bp::new(0.012150585609624).unwrap();
        let frame0 = Cr3bpLvlh::new(&cr3bp, &Vec6::new(0.9, 0.0, 0.05, 0.0, 0.3, 0.0)).unwrap();
        let ev = [
            (416.44996554958703, 0.0),
            (0.9999999944159896, 0.001154072891276347),
            (0.9999999944159896, -0.001154072891276347),
            (0.002401250620156656, 0.0),
            (-51.97000729957065, 0.0),
            (-0.019241867608273525, 0.0),
        ];
        let v = CVec6::from_element(Complex::new(1.0, 0.5));
        let pairs: Vec<_> = ev.iter().map(|&(re, im)| (Complex::new(re, im), v)).collect();
        assert!(oscillatory_modes(&pairs, &frame0).is_empty());
    }

    #[test]
    fn polar_maps_invert() {
        let el =
            ElementSet { h: 0.1, eps: 2.0, theta: -2.5, hdot: 0.3, epsdot: -0.2, thetadot: 0.7 };
        let back = el.to_nonsingular().to_elements().unwrap();
        assert!((back.to_vector() - el.to_vector()).norm() < 1e-14);
        let zero = Nonsingular { h: 1.0, ..Default::default() };
        let err = zero.to_elements().unwrap_err().to_string();
        assert!(err.contains("non-singular"), "{err}");
    }
}
