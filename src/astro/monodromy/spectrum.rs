//! The spectrum of a monodromy matrix M: its multipliers (eigenvalues), eigenvectors, the
//! stability indices, and the one classification of the multipliers.
//!
//! # The classification ([`classify`])
//! M of a periodic orbit is symplectic with a unit (trivial) pair, so its multipliers come as
//! the trivial pair, pairs (lambda, 1 / lambda) and conjugates. One rule with one set of
//! tolerances sorts them; families (center frequencies), Floquet modes and geometric elements
//! (oscillatory modes) all use it:
//!
//! 1. the **trivial pair** is the two multipliers nearest +1;
//! 2. every other multiplier within [`UNIT_TOLERANCE`] (1e-3) of +1 is an **extra unit**
//!    multiplier: the monodromy is degenerate there (a Keplerian chief has six, an orbit at a
//!    bifurcation four). The trivial pair is a Jordan block, so an integration error delta of
//!    M splits it by ~sqrt(delta): up to ~1e-4 at rtol 1e-13 (a complex pair at angle 8e-5 rad
//!    was seen for the 14.48 d halo), hence 1e-3;
//! 3. a multiplier with ||lambda| - 1| < [`UNIT_CIRCLE_TOLERANCE`] (1e-6) and
//!    |Im lambda| > [`REAL_TOLERANCE`] (1e-9) is a **center** (the Im > 0 member of a pair
//!    stands for it, frequency arg(lambda) / T);
//! 4. one with |Im lambda| <= 1e-9 max(|lambda|, 1) is **real**: positive reals pair into
//!    **saddles** (lambda_s < 1 < lambda_u, smallest with largest), negative reals into
//!    **flip** (period-doubling) pairs the same way;
//! 5. anything else is a member of a **complex-unstable quartet** (lambda, conj, 1 / lambda,
//!    1 / conj), represented by its member with |lambda| > 1 and Im > 0.
//!
//! This is the rule the three users had (the two nearest +1 as trivial, 1e-6 and 1e-9), with
//! the geometric elements' 1e-3 of +1 as the one test for extra unit multipliers (the Floquet
//! modes used 1e-4 for it); it gives the same results on every case the tests and scripts run.

use crate::astro::linalg::{CMat6, CVec6};
use crate::astro::{Error, Mat6, Result};
use nalgebra::Complex;

/// The six eigenvalues of a real 6x6 matrix from nalgebra's real Schur form.
pub fn eigenvalues(m: &Mat6) -> Result<[Complex<f64>; 6]> {
    // Defective clusters (a Keplerian monodromy: six unit multipliers in Jordan blocks) can
    // stall the QR iteration at machine epsilon: relax the deflation threshold step by step.
    let schur = [f64::EPSILON, 1e-13, 1e-10]
        .iter()
        .find_map(|&eps| nalgebra::Schur::try_new(*m, eps, 10_000))
        .ok_or(Error::NoConvergence {
            what: "real Schur decomposition",
            iterations: 10_000,
            residual: f64::NAN,
        })?;
    let ev = schur.complex_eigenvalues();
    let mut out = [Complex::new(0.0, 0.0); 6];
    for (o, e) in out.iter_mut().zip(ev.iter()) {
        *o = *e;
    }
    Ok(out)
}

/// Eigenvector of `m` for the (computed) eigenvalue `lambda` by inverse iteration in complex
/// arithmetic, shifted by a relative 1e-10 off the eigenvalue. Unit 2-norm, the largest-modulus
/// entry real and positive (the normalisation of B&S Table 2, REPRO.md). Errors if the residual
/// |M v - lambda v| stays above 1e-8 |lambda|.
pub fn eigenvector(m: &Mat6, lambda: Complex<f64>) -> Result<CVec6> {
    let mc: CMat6 = m.map(|x| Complex::new(x, 0.0));
    let scale = lambda.norm().max(1.0);
    let shift = lambda + Complex::new(1e-10, 0.7e-10) * scale;
    let a = mc - CMat6::identity() * shift;
    let lu = a.lu();
    // A start vector with no special structure (not orthogonal to any eigenvector generically).
    let mut v = CVec6::from_fn(|i, _| Complex::new(1.0 + 0.1 * i as f64, 0.05 * (i as f64 - 2.5)));
    for _ in 0..4 {
        let w = lu.solve(&v).ok_or_else(|| Error::Singular {
            what: "inverse iteration",
            reason: format!("M - sigma I is singular at sigma = {shift}"),
        })?;
        let n = w.norm();
        if !(n.is_finite() && n > 0.0) {
            return Err(Error::Singular {
                what: "inverse iteration",
                reason: format!("non-finite iterate for eigenvalue {lambda}"),
            });
        }
        v = w.unscale(n);
    }
    let v = normalize_phase(&v);
    let res = (mc * v - v * lambda).norm();
    if res > 1e-8 * scale {
        return Err(Error::NoConvergence {
            what: "eigenvector inverse iteration",
            iterations: 4,
            residual: res,
        });
    }
    Ok(v)
}

/// Unit norm with the largest-modulus entry real and positive.
pub fn normalize_phase(v: &CVec6) -> CVec6 {
    let (mut k, mut best) = (0, -1.0);
    for (i, z) in v.iter().enumerate() {
        if z.norm() > best + 1e-14 {
            best = z.norm();
            k = i;
        }
    }
    let phase = v[k].conj() / v[k].norm();
    let w = v * phase;
    w.unscale(w.norm())
}

/// The two stability indices nu_i = (lambda_i + 1/lambda_i) / 2 of the non-trivial multiplier
/// pairs of a symplectic monodromy with a unit pair: with s_i = 2 nu_i,
/// s1 + s2 = tr M - 2 and s1^2 + s2^2 = tr M^2 + 2. |nu| <= 1 is a center pair (cos of the
/// rotation angle), |nu| > 1 a saddle. Sorted by decreasing |Re nu|; complex values mean a
/// complex-unstable quartet.
pub fn stability_indices(m: &Mat6) -> [Complex<f64>; 2] {
    let a = m.trace() - 2.0;
    let b = 0.5 * (a * a - ((m * m).trace() + 2.0));
    let disc = Complex::new(a * a - 4.0 * b, 0.0).sqrt();
    let s1 = (Complex::new(a, 0.0) + disc) * 0.25;
    let s2 = (Complex::new(a, 0.0) - disc) * 0.25;
    if s1.re.abs() >= s2.re.abs() {
        [s1, s2]
    } else {
        [s2, s1]
    }
}

/// A non-trivial multiplier within this distance of +1 is an extra unit multiplier (see the
/// module doc).
pub const UNIT_TOLERANCE: f64 = 1e-3;
/// A multiplier is on the unit circle when ||lambda| - 1| is below this.
pub const UNIT_CIRCLE_TOLERANCE: f64 = 1e-6;
/// A multiplier is real when |Im lambda| is at most this times max(|lambda|, 1); a center needs
/// |Im lambda| above it.
pub const REAL_TOLERANCE: f64 = 1e-9;

/// The class of one multiplier (see the module doc).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Class {
    /// One of the two multipliers nearest +1.
    Trivial,
    /// Another multiplier within [`UNIT_TOLERANCE`] of +1 (a degenerate monodromy).
    Unit,
    /// On the unit circle, not real: a center pair member.
    Center,
    /// Positive real, not near +1: a saddle pair member.
    Saddle,
    /// Negative real: a flip (period-doubling) pair member.
    Flip,
    /// Off the unit circle and not real: a complex-unstable quartet member.
    Quartet,
}

/// The classified multipliers of a monodromy.
#[derive(Debug, Clone, PartialEq)]
pub struct Classification {
    /// The multipliers as given (the eigen-solver's order).
    pub multipliers: Vec<Complex<f64>>,
    /// The class of each, in the same order.
    pub classes: Vec<Class>,
    /// The trivial pair, nearest +1 first.
    pub trivial: Vec<Complex<f64>>,
    /// Extra unit multipliers, nearest +1 first.
    pub unit: Vec<Complex<f64>>,
    /// One member per center pair (Im > 0), by decreasing angle.
    pub centers: Vec<Complex<f64>>,
    /// Saddle pairs (lambda_s, lambda_u), lambda_s < lambda_u.
    pub saddles: Vec<(f64, f64)>,
    /// Flip pairs (lambda, mu) of negative reals, |lambda| < |mu|.
    pub flips: Vec<(f64, f64)>,
    /// One member per complex-unstable quartet (|lambda| > 1, Im > 0).
    pub quartets: Vec<Complex<f64>>,
    /// Real multipliers left over by the pairing (an odd count: not a symplectic spectrum).
    pub unpaired: Vec<f64>,
}

impl Classification {
    /// Whether `multipliers[i]` stands for a center pair (a center with Im > 0).
    pub fn is_center_member(&self, i: usize) -> bool {
        self.classes[i] == Class::Center && self.multipliers[i].im > 0.0
    }

    /// Center frequencies arg(lambda) / T, decreasing (rad per time unit).
    pub fn frequencies(&self, period: f64) -> Vec<f64> {
        self.centers.iter().map(|z| z.arg() / period).collect()
    }
}

/// Classify multipliers by the rule of the module doc (any number of them; a monodromy has six).
pub fn classify(multipliers: &[Complex<f64>]) -> Classification {
    let n = multipliers.len();
    let one = Complex::new(1.0, 0.0);
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&i, &j| (multipliers[i] - one).norm().total_cmp(&(multipliers[j] - one).norm()));
    let mut classes = vec![Class::Trivial; n];
    let (mut trivial, mut unit, mut centers) = (Vec::new(), Vec::new(), Vec::new());
    let (mut positive, mut negative, mut quartets) = (Vec::new(), Vec::new(), Vec::new());
    for (rank, &i) in order.iter().enumerate() {
        let z = multipliers[i];
        let class = if rank < 2 {
            trivial.push(z);
            Class::Trivial
        } else if (z - one).norm() < UNIT_TOLERANCE {
            unit.push(z);
            Class::Unit
        } else if (z.norm() - 1.0).abs() < UNIT_CIRCLE_TOLERANCE && z.im.abs() > REAL_TOLERANCE {
            if z.im > 0.0 {
                centers.push(z);
            }
            Class::Center
        } else if z.im.abs() <= REAL_TOLERANCE * z.norm().max(1.0) {
            if z.re > 0.0 {
                positive.push(z.re);
                Class::Saddle
            } else {
                negative.push(z.re);
                Class::Flip
            }
        } else {
            if z.norm() > 1.0 && z.im > 0.0 {
                quartets.push(z);
            }
            Class::Quartet
        };
        classes[i] = class;
    }
    centers.sort_by(|a: &Complex<f64>, b| b.arg().total_cmp(&a.arg()));
    let mut unpaired = Vec::new();
    let mut pairs = |mut v: Vec<f64>| -> Vec<(f64, f64)> {
        v.sort_by(|a, b| a.abs().total_cmp(&b.abs()));
        let k = v.len();
        if k % 2 == 1 {
            unpaired.push(v[k / 2]);
        }
        (0..k / 2).map(|p| (v[p], v[k - 1 - p])).collect()
    };
    let saddles = pairs(positive);
    let flips = pairs(negative);
    Classification {
        multipliers: multipliers.to_vec(),
        classes,
        trivial,
        unit,
        centers,
        saddles,
        flips,
        quartets,
        unpaired,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(re: f64, im: f64) -> Complex<f64> {
        Complex::new(re, im)
    }

    #[test]
    fn a_stable_halo_has_the_trivial_pair_and_two_centers() {
        let (a, b) = (0.7f64, 2.9f64);
        let ev = [
            c(a.cos(), a.sin()),
            c(1.0 + 2e-7, 0.0),
            c(b.cos(), -b.sin()),
            c(1.0 - 2e-7, 0.0),
            c(a.cos(), -a.sin()),
            c(b.cos(), b.sin()),
        ];
        let s = classify(&ev);
        assert_eq!(s.trivial.len(), 2);
        assert!(s.trivial.iter().all(|z| (z - 1.0).norm() < 1e-6));
        assert_eq!(s.centers, vec![c(b.cos(), b.sin()), c(a.cos(), a.sin())]);
        assert_eq!(s.frequencies(2.0), vec![b / 2.0, a / 2.0]);
        assert!(s.saddles.is_empty() && s.flips.is_empty() && s.quartets.is_empty());
        assert_eq!(s.classes[0], Class::Center);
        assert!(s.is_center_member(0) && !s.is_center_member(4));
    }

    #[test]
    fn a_trivial_pair_split_beyond_the_unit_tolerance_is_still_the_trivial_pair() {
        // The multipliers of the unstable 4.8 d Earth-Moon DRO at rtol 1e-12: the Jordan pair
        // at +1 split into a complex pair 1.15e-3 from +1, a saddle and a flip pair. The
        // geometric elements' former rule (on the unit circle and 1e-3 away from +1) took the
        // split trivial pair for an oscillatory mode; as the pair nearest +1 it is trivial.
        let ev = [
            c(416.44996554958703, 0.0),
            c(0.9999999944159896, 0.001154072891276347),
            c(0.9999999944159896, -0.001154072891276347),
            c(0.002401250620156656, 0.0),
            c(-51.97000729957065, 0.0),
            c(-0.019241867608273525, 0.0),
        ];
        let s = classify(&ev);
        assert!(s.centers.is_empty() && s.unit.is_empty());
        assert_eq!(s.classes[1], Class::Trivial);
        assert_eq!(s.saddles, vec![(0.002401250620156656, 416.44996554958703)]);
        assert_eq!(s.flips, vec![(-0.019241867608273525, -51.97000729957065)]);
    }

    #[test]
    fn degenerate_and_complex_unstable_spectra_are_named() {
        // A Keplerian monodromy: six unit multipliers.
        let kepler = [
            c(1.0, 1e-7),
            c(1.0, -1e-7),
            c(1.0 + 1e-8, 0.0),
            c(1.0, 0.0),
            c(1.0, 0.0),
            c(1.0, 0.0),
        ];
        assert_eq!(classify(&kepler).unit.len(), 4);
        // A complex-unstable quartet besides the trivial pair.
        let z = c(1.5, 0.8);
        let w = c(1.0, 0.0) / z;
        let ev = [c(1.0, 0.0), c(1.0, 0.0), z, z.conj(), w, w.conj()];
        let s = classify(&ev);
        assert_eq!(s.quartets, vec![z]);
        assert!(s.classes[2..].iter().all(|k| *k == Class::Quartet));
    }
}
