//! Choosing the oscillatory mode of the LVLH monodromy and normalising its eigenvector (E&B
//! Eq. 26-31 and the two sign checks), with the round-off rule of the sign checks (see the
//! parent module doc).

use super::center_plane::degenerate_plane;
use crate::astro::frames::cr3bp_lvlh::Cr3bpLvlh;
use crate::astro::linalg::CVec6;
use crate::astro::monodromy::spectrum;
use crate::astro::{Error, Result, Vec3, Vec6};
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

/// The oscillatory eigenpairs of the LVLH monodromy: the pairs on the unit circle of the
/// classification of its stability indices `stability` ([`spectrum::classify`],
/// [`spectrum::center_members`]), each by its Im > 0 member. `eigenpairs` are (multiplier,
/// eigenvector) in LVLH components; `frame0` is the LVLH frame at the epoch (for the
/// out-of-plane fraction in the rotating frame).
pub fn oscillatory_modes(
    eigenpairs: &[(Complex<f64>, CVec6)],
    stability: [Complex<f64>; 2],
    frame0: &Cr3bpLvlh,
) -> Vec<OscillatoryMode> {
    let ct = frame0.rotation().transpose();
    let multipliers: Vec<Complex<f64>> = eigenpairs.iter().map(|(l, _)| *l).collect();
    let config = spectrum::classify(stability, spectrum::SIGMA);
    let centers = spectrum::center_members(&config, &multipliers);
    let mut modes: Vec<OscillatoryMode> = eigenpairs
        .iter()
        .enumerate()
        .filter(|(i, _)| centers.contains(i))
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

/// (Re v, Im v).
pub(super) fn split(v: &CVec6) -> (Vec6, Vec6) {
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
        let nu = |z: Complex<f64>| (z + 1.0 / z) * 0.5;
        let stability = [nu(pairs[0].0), nu(pairs[4].0)];
        assert!(oscillatory_modes(&pairs, stability, &frame0).is_empty());
    }
}
