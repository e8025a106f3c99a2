//! The spectrum of a monodromy matrix M: its multipliers (eigenvalues), eigenvectors, the
//! stability indices, and the one classification of the multipliers ([`classify`]), used by
//! the families (center frequencies), the Floquet modes and the geometric elements.
//!
//! # The classification
//!
//! The four non-trivial multipliers of a symplectic M come in reciprocal pairs {lambda,
//! 1/lambda}; each pair is fixed by its stability index nu = (lambda + 1/lambda) / 2, a root
//! of the quadratic whose coefficients are the traces of M and M^2 (the trivial pair adds
//! exactly 2 to both, [`stability_indices`]). The indices are symmetric functions of the
//! multipliers, so they pair the multipliers by construction and stay well conditioned
//! where the eigenvalues themselves are not (a Jordan block at +-1 moves its eigenvalues by
//! sqrt(eps), its nu by eps).
//!
//! [`classify`] is the one decision, with one tolerance `sigma` ([`SIGMA`] = 1e-2) on the
//! distance between multipliers that would need separate eigenvectors:
//!
//! | condition (first match) | configuration |
//! |---|---|
//! | two pairs within sigma of each other (min over members \|a - b\| / max(\|a\|, \|b\|)) | [`Configuration::Resonant`]: one 4D block (1:1 resonance, Krein collision / Hamiltonian-Hopf point, two equal saddles) |
//! | Im nu != 0 | [`Configuration::Quartet`]: rho e^{+-i theta}, e^{+-i theta} / rho |
//! | otherwise each pair alone ([`Configuration::Pairs`]): | |
//! | \|lambda - 1\| <= sigma | [`Pair::AtPlusOne`]: joins the trivial pair (tangent / pitchfork bifurcation; \|nu - 1\| <~ sigma^2 / 2) |
//! | \|lambda + 1\| <= sigma | [`Pair::AtMinusOne`]: period-doubling bifurcation (\|nu + 1\| <~ sigma^2 / 2) |
//! | \|nu\| < 1 | [`Pair::Center`] e^{+-i theta}, theta = acos nu in (0, pi) |
//! | nu > 1 | [`Pair::Saddle`] lambda > 1 > 1/lambda > 0 |
//! | nu < -1 | [`Pair::Flip`] lambda < -1 < 1/lambda < 0 |
//!
//! Why one tolerance on the multipliers, and why 1e-2: outside the bands every pair is built
//! from its eigenvectors (B&S's modes). Where two multipliers of separate eigenvectors meet
//! (a pair at +-1, two pairs at a resonance or a Krein collision) the eigenvectors merge,
//! generically into a Jordan block. At a separation s each eigenvalue is only good to
//! e_M / s (e_M the relative error of the integrated M), the two eigenvectors differ by an
//! angle ~ s, so the real basis of the pair has a column of size ~ s whose relative error is
//! e_M / s^2, and cond(V) ~ 1 / s (measured on the L2 halo family next to its period
//! doubling: 1.6e-9 relative in one center mode at s = 5.6e-3 with e_M = 5e-14). s >= 1e-2
//! keeps these at 1e4 e_M (1e-10 at rtol 1e-14) and 1e2. Inside a band the block is built
//! on its invariant subspace instead, which is exact at any s, including s = 0 where there
//! are no separate eigenvectors at all. One number covers every collision because it is the
//! separation itself that matters, not where it happens. In the index, the +-1 bands are
//! |nu -+ 1| <~ sigma^2 / 2 = 5e-5 (a few seconds of period along the Earth-Moon halo family).
//! The noise on the multipliers from the monodromy is ~sqrt(e_M) at a collision (a Jordan
//! block splits by the square root of its perturbation): <= 2e-5 on Earth-Moon orbits at
//! rtol 1e-12, well inside sigma, so the classification of a family member does not flicker
//! with rounding.
//! At exactly +1 or -1 a pair is always in its band: the construction never divides by the
//! distance to the bifurcation.
//!
//! The callers that need one multiplier per bounded oscillation (family frequencies, the
//! geometric elements' oscillatory modes) take [`center_members`]: the Schur value (Im > 0)
//! of every pair on the unit circle outside the +1 band, i.e. the centers, the centers of a
//! 1:1 resonance and those within sigma of -1 (their eigenvectors are still those of B&S;
//! only the Floquet modes need the invariant-subspace blocks there).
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

/// The tolerance of [`classify`] on multiplier separations (see the module doc).
pub const SIGMA: f64 = 1e-2;

/// One reciprocal pair of non-trivial multipliers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Pair {
    /// e^{+-i theta}, theta in (0, pi): bounded oscillation.
    Center {
        /// Stability index cos(theta).
        nu: f64,
        /// Rotation per period, rad.
        theta: f64,
    },
    /// lambda > 1 and 1/lambda: stable and unstable modes.
    Saddle {
        /// Stability index.
        nu: f64,
        /// The unstable multiplier (> 1).
        lambda: f64,
    },
    /// lambda < -1 and 1/lambda (both negative): stable and unstable modes that change sign
    /// every period (the NRHO's pair).
    Flip {
        /// Stability index.
        nu: f64,
        /// The unstable multiplier (< -1).
        lambda: f64,
    },
    /// Within sigma of +1: merged with the trivial pair into one 4D block.
    AtPlusOne {
        /// Stability index.
        nu: f64,
    },
    /// Within sigma of -1: one 2D block with a sign flip per period.
    AtMinusOne {
        /// Stability index.
        nu: f64,
    },
}

impl Pair {
    /// The stability index of the pair.
    pub fn nu(&self) -> f64 {
        match *self {
            Pair::Center { nu, .. }
            | Pair::Saddle { nu, .. }
            | Pair::Flip { nu, .. }
            | Pair::AtPlusOne { nu }
            | Pair::AtMinusOne { nu } => nu,
        }
    }
    /// Whether the pair is built from its eigenvectors (outside the bifurcation bands).
    pub fn is_regular(&self) -> bool {
        !matches!(self, Pair::AtPlusOne { .. } | Pair::AtMinusOne { .. })
    }
}

/// The four non-trivial multipliers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Configuration {
    /// Two reciprocal pairs, in the order of [`stability_indices`].
    Pairs([Pair; 2]),
    /// A complex quartet lambda, conj(lambda), 1/lambda, 1/conj(lambda).
    Quartet {
        /// The member with |lambda| > 1 and Im lambda > 0.
        lambda: Complex<f64>,
        /// The stability indices (complex conjugates).
        nu: [Complex<f64>; 2],
    },
    /// Two pairs within sigma of each other: one 4D block.
    Resonant {
        /// The stability indices (nearly equal).
        nu: [Complex<f64>; 2],
        /// The block's multipliers are within sigma of the negative real axis: built on
        /// -M with a sign flip per period (two pairs at -1, two equal flip saddles).
        flip: bool,
        /// The block's multipliers are within sigma of +1: merged with the trivial pair.
        with_trivial: bool,
    },
}

/// The stability indices nu = (lambda + 1/lambda) / 2 of the two non-trivial pairs: with
/// s = 2 nu, s1 + s2 = tr M - 2 and s1 s2 = ((tr M - 2)^2 - tr M^2 - 2) / 2. Real roots by
/// the cancellation-free form (the larger from the quadratic formula, the smaller as
/// product / larger); sorted by decreasing |Re nu| as relmo's `stability_indices`.
pub fn stability_indices(m: &Mat6) -> [Complex<f64>; 2] {
    let a = m.trace() - 2.0;
    let b = 0.5 * (a * a - ((m * m).trace() + 2.0));
    let disc = a * a - 4.0 * b;
    let (s1, s2) = if disc >= 0.0 {
        let big = 0.5 * (a + a.signum() * disc.sqrt());
        let small = if big != 0.0 { b / big } else { 0.0 };
        (Complex::new(big, 0.0), Complex::new(small, 0.0))
    } else {
        let im = 0.5 * (-disc).sqrt();
        (Complex::new(0.5 * a, im), Complex::new(0.5 * a, -im))
    };
    let (n1, n2) = (s1 * 0.5, s2 * 0.5);
    if n1.re.abs() >= n2.re.abs() {
        [n1, n2]
    } else {
        [n2, n1]
    }
}

/// Classify one real stability index.
fn pair_of(nu: f64, sigma: f64) -> Pair {
    let lam = multipliers_of(Complex::new(nu, 0.0))[0];
    if (lam - 1.0).norm() <= sigma {
        Pair::AtPlusOne { nu }
    } else if (lam + 1.0).norm() <= sigma {
        Pair::AtMinusOne { nu }
    } else if nu.abs() < 1.0 {
        Pair::Center { nu, theta: nu.acos() }
    } else if nu > 1.0 {
        Pair::Saddle { nu, lambda: nu + (nu * nu - 1.0).sqrt() }
    } else {
        Pair::Flip { nu, lambda: nu - (nu * nu - 1.0).sqrt() }
    }
}

/// The relative distance between the closest members of two reciprocal pairs (relative:
/// the stable members of a strongly unstable quartet, 1/lambda and 1/conj(lambda), are
/// 0.01 apart at |lambda| = 100 and as well separated as lambda and conj(lambda)).
fn pair_distance(nu: [Complex<f64>; 2]) -> f64 {
    let (a, b) = (multipliers_of(nu[0]), multipliers_of(nu[1]));
    let mut d = f64::INFINITY;
    for x in a {
        for y in b {
            d = d.min((x - y).norm() / x.norm().max(y.norm()));
        }
    }
    d
}

/// The configuration of the non-trivial multipliers from the two stability indices, with the
/// separation tolerance `sigma` ([`SIGMA`] unless testing). See the module doc for the table.
pub fn classify(nu: [Complex<f64>; 2], sigma: f64) -> Configuration {
    if pair_distance(nu) <= sigma {
        let ms: Vec<Complex<f64>> = nu.iter().flat_map(|n| multipliers_of(*n)).collect();
        let flip = ms.iter().all(|z| z.re < 0.0 && z.im.abs() <= sigma * z.norm());
        let with_trivial = ms.iter().all(|z| (z - 1.0).norm() <= sigma);
        return Configuration::Resonant { nu, flip, with_trivial };
    }
    if nu[0].im != 0.0 || nu[1].im != 0.0 {
        // nu1 = conj(nu2): lambda + 1/lambda = 2 nu, the root with |lambda| > 1.
        let n = if nu[0].im > 0.0 { nu[0] } else { nu[1] };
        let r = (n * n - 1.0).sqrt();
        let (l1, l2) = (n + r, n - r);
        let big = if l1.norm() > l2.norm() { l1 } else { l2 };
        let lambda = if big.im >= 0.0 { big } else { big.conj() };
        return Configuration::Quartet { lambda, nu };
    }
    Configuration::Pairs([pair_of(nu[0].re, sigma), pair_of(nu[1].re, sigma)])
}

/// The two multipliers of a stability index: nu +- sqrt(nu^2 - 1) (complex on the unit
/// circle for |nu| < 1), the one with Im >= 0 or |lambda| >= 1 first.
pub fn multipliers_of(nu: Complex<f64>) -> [Complex<f64>; 2] {
    let r = (nu * nu - 1.0).sqrt();
    let (a, b) = (nu + r, nu - r);
    if a.norm() > b.norm() + 1e-15 || (a.im > b.im) {
        [a, b]
    } else {
        [b, a]
    }
}

/// Indices into `multipliers` (the Schur values of M) of one member (Im > 0) per pair on the
/// unit circle outside the +1 band of `configuration`: regular centers, the centers of a
/// resonant block and the centers within sigma of -1, by decreasing angle. Each is the
/// unused Im > 0 value nearest e^{i acos nu}; a pair without one is left out.
pub fn center_members(configuration: &Configuration, multipliers: &[Complex<f64>]) -> Vec<usize> {
    let circle = |nu: Complex<f64>| nu.im == 0.0 && nu.re.abs() < 1.0;
    let indices: Vec<Complex<f64>> = match *configuration {
        Configuration::Pairs(pairs) => pairs
            .iter()
            .filter(|p| matches!(p, Pair::Center { .. } | Pair::AtMinusOne { .. }))
            .map(|p| Complex::new(p.nu(), 0.0))
            .filter(|n| circle(*n))
            .collect(),
        Configuration::Resonant { nu, with_trivial: false, .. } => {
            nu.iter().copied().filter(|n| circle(*n)).collect()
        }
        _ => Vec::new(),
    };
    let mut used: Vec<usize> = Vec::new();
    for nu in indices {
        let target = Complex::from_polar(1.0, nu.re.acos());
        let best = (0..multipliers.len())
            .filter(|i| multipliers[*i].im > 0.0 && !used.contains(i))
            .min_by(|&i, &j| {
                (multipliers[i] - target).norm().total_cmp(&(multipliers[j] - target).norm())
            });
        if let Some(i) = best {
            used.push(i);
        }
    }
    used.sort_by(|&i, &j| multipliers[j].arg().total_cmp(&multipliers[i].arg()));
    used
}

/// The center frequencies arg(lambda) / T (rad per time unit, decreasing) of a monodromy:
/// the [`center_members`] of its classification with the default [`SIGMA`].
pub fn center_frequencies(m: &Mat6, period: f64) -> Result<Vec<f64>> {
    let ev = eigenvalues(m)?;
    let config = classify(stability_indices(m), SIGMA);
    Ok(center_members(&config, &ev).into_iter().map(|i| ev[i].arg() / period).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(re: f64, im: f64) -> Complex<f64> {
        Complex::new(re, im)
    }

    fn r(x: f64) -> Complex<f64> {
        Complex::new(x, 0.0)
    }
    fn pairs(a: f64, b: f64) -> [Pair; 2] {
        match classify([r(a), r(b)], SIGMA) {
            Configuration::Pairs(p) => p,
            c => panic!("{a} {b}: {c:?}"),
        }
    }

    /// nu of a pair at distance s from +-1 (lambda = +-(1 + s) or +-e^{i s}).
    fn nu_at(sign: f64, s: f64, real: bool) -> f64 {
        if real {
            sign * 0.5 * ((1.0 + s) + 1.0 / (1.0 + s))
        } else {
            sign * s.cos()
        }
    }

    #[test]
    fn each_region_of_the_index() {
        assert!(matches!(pairs(0.3, -0.6), [Pair::Center { .. }, Pair::Center { .. }]));
        assert!(matches!(pairs(300.0, 0.2), [Pair::Saddle { .. }, Pair::Center { .. }]));
        assert!(matches!(pairs(-1.3, 0.7), [Pair::Flip { .. }, Pair::Center { .. }]));
        assert!(matches!(pairs(52.0, -2.1), [Pair::Saddle { .. }, Pair::Flip { .. }]));
        // The NRHO: nu = -1.3228 -> lambda_s = -0.457.
        if let [Pair::Flip { lambda, .. }, _] = pairs(-1.322766, 0.683) {
            assert!((1.0 / lambda + 0.457).abs() < 1e-3, "{}", 1.0 / lambda);
        }
        // theta = acos nu, lambda = nu + sqrt(nu^2 - 1) / nu - sqrt(nu^2 - 1).
        if let [Pair::Center { theta, .. }, Pair::Saddle { lambda, .. }] = pairs(0.5, 2.0) {
            assert!((theta - std::f64::consts::FRAC_PI_3).abs() < 1e-15);
            assert!((lambda - (2.0 + 3f64.sqrt())).abs() < 1e-14);
        } else {
            panic!();
        }
        match classify([Complex::new(0.26, 0.94), Complex::new(0.26, -0.94)], SIGMA) {
            Configuration::Quartet { lambda, .. } => {
                assert!(lambda.norm() > 1.0 && lambda.im > 0.0);
                let nu = (lambda + 1.0 / lambda) * 0.5;
                assert!((nu - Complex::new(0.26, 0.94)).norm() < 1e-14, "{nu}");
            }
            c => panic!("{c:?}"),
        }
    }

    #[test]
    fn exactly_at_plus_and_minus_one_is_always_in_the_band() {
        assert!(matches!(pairs(1.0, 0.3), [Pair::AtPlusOne { .. }, Pair::Center { .. }]));
        assert!(matches!(pairs(-1.0, 0.3), [Pair::AtMinusOne { .. }, Pair::Center { .. }]));
        assert!(matches!(pairs(5.0, -1.0), [Pair::Saddle { .. }, Pair::AtMinusOne { .. }]));
        assert!(matches!(pairs(-1.0, 1.0), [Pair::AtMinusOne { .. }, Pair::AtPlusOne { .. }]));
        // Both at -1 or both at +1: one resonant cluster, flagged.
        assert!(matches!(
            classify([r(-1.0), r(-1.0)], SIGMA),
            Configuration::Resonant { flip: true, with_trivial: false, .. }
        ));
        assert!(matches!(
            classify([r(1.0), r(1.0)], SIGMA),
            Configuration::Resonant { flip: false, with_trivial: true, .. }
        ));
    }

    #[test]
    fn band_edges_are_at_sigma_in_the_multiplier() {
        for sign in [1.0, -1.0] {
            for real in [true, false] {
                let inside = nu_at(sign, 0.99 * SIGMA, real);
                let outside = nu_at(sign, 1.01 * SIGMA, real);
                let p_in = pairs(inside, 0.1)[0];
                let p_out = pairs(outside, 0.1)[0];
                assert!(!p_in.is_regular(), "sign {sign} real {real}: {p_in:?}");
                assert!(p_out.is_regular(), "sign {sign} real {real}: {p_out:?}");
                // In nu the band is ~sigma^2 / 2 wide.
                assert!(((inside - sign).abs() - 0.5 * (0.99 * SIGMA).powi(2)).abs() < 1e-6);
            }
        }
        // Resonance: two centers sigma apart on the circle.
        let (a, b) = (1.2f64, 1.2 + 0.99 * SIGMA);
        assert!(matches!(
            classify([r(a.cos()), r(b.cos())], SIGMA),
            Configuration::Resonant { .. }
        ));
        let b = 1.2 + 1.01 * SIGMA;
        assert!(matches!(classify([r(a.cos()), r(b.cos())], SIGMA), Configuration::Pairs(_)));
        // A quartet just born (rho = 1 + 0.5 sigma) is resonant; a developed one is not.
        for (rho, resonant) in [(1.0 + 0.4 * SIGMA, true), (1.0 + 2.0 * SIGMA, false)] {
            let l = Complex::from_polar(rho, 1.1);
            let nu = (l + 1.0 / l) * 0.5;
            let c = classify([nu, nu.conj()], SIGMA);
            assert_eq!(matches!(c, Configuration::Resonant { .. }), resonant, "{c:?}");
        }
        // Two equal saddles (relative distance), large or small.
        for lam in [3.0f64, 800.0] {
            let nu1 = 0.5 * (lam + 1.0 / lam);
            let l2 = lam * (1.0 + 0.5 * SIGMA);
            let nu2 = 0.5 * (l2 + 1.0 / l2);
            assert!(matches!(
                classify([r(nu1), r(nu2)], SIGMA),
                Configuration::Resonant { flip: false, .. }
            ));
            assert!(matches!(
                classify([r(-nu1), r(-nu2)], SIGMA),
                Configuration::Resonant { flip: true, .. }
            ));
        }
    }

    #[test]
    fn the_classification_does_not_flicker_with_monodromy_noise() {
        // Relative noise 1e-10 on every entry of a symplectic monodromy near each boundary:
        // the configuration is the same for every draw.
        use nalgebra::Matrix2;
        let blocks = |b2: Matrix2<f64>, b3: Matrix2<f64>| {
            let mut m = Mat6::identity();
            m[(0, 3)] = 2.0; // the trivial Jordan pair
            for (k, b) in [(1usize, b2), (2, b3)] {
                m[(k, k)] = b[(0, 0)];
                m[(k, k + 3)] = b[(0, 1)];
                m[(k + 3, k)] = b[(1, 0)];
                m[(k + 3, k + 3)] = b[(1, 1)];
            }
            m
        };
        let rot = |t: f64| Matrix2::new(t.cos(), t.sin(), -t.sin(), t.cos());
        let cases = [
            ("center at 0.98 sigma from -1", blocks(-rot(0.98 * SIGMA), rot(0.7))),
            (
                "flip at 1.02 sigma",
                blocks(
                    Matrix2::new(-(1.0 + 1.02 * SIGMA), 0.0, 0.0, -1.0 / (1.0 + 1.02 * SIGMA)),
                    rot(0.7),
                ),
            ),
            ("Jordan at -1", blocks(Matrix2::new(-1.0, 1.0, 0.0, -1.0), rot(0.7))),
            ("Jordan at +1", blocks(Matrix2::new(1.0, 1.0, 0.0, 1.0), rot(0.7))),
        ];
        let mut seed = 12345u64;
        let mut rand = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        };
        for (label, m) in cases {
            let base = std::mem::discriminant(&classify(stability_indices(&m), SIGMA));
            let base_pairs = match classify(stability_indices(&m), SIGMA) {
                Configuration::Pairs(p) => p.map(|q| std::mem::discriminant(&q)),
                _ => panic!("{label}"),
            };
            for _ in 0..200 {
                let noisy = m + Mat6::from_fn(|_, _| 1e-10 * rand()) * m.amax();
                let c = classify(stability_indices(&noisy), SIGMA);
                assert_eq!(std::mem::discriminant(&c), base, "{label}: {c:?}");
                if let Configuration::Pairs(p) = c {
                    assert_eq!(p.map(|q| std::mem::discriminant(&q)), base_pairs, "{label}: {c:?}");
                }
            }
        }
    }

    #[test]
    fn the_indices_are_well_conditioned_where_the_eigenvalues_are_not() {
        // A Jordan block at -1 perturbed by 1e-12: its eigenvalues move by 1e-6, nu by ~1e-12.
        let mut m = Mat6::identity();
        m[(0, 3)] = 2.0;
        m[(1, 1)] = -1.0;
        m[(1, 4)] = 1.0;
        m[(4, 1)] = 1e-12;
        m[(4, 4)] = -1.0;
        let ev = eigenvalues(&m).unwrap();
        let split = ev.iter().filter(|z| z.re < 0.0).map(|z| (z + 1.0).norm()).fold(0.0, f64::max);
        let nu = stability_indices(&m);
        let dn = nu.iter().map(|z| (z + 1.0).norm()).fold(f64::INFINITY, f64::min);
        eprintln!("eigenvalues split by {split:.1e}, nu off -1 by {dn:.1e}");
        assert!(split > 1e-7 && dn < 1e-11);
        // multipliers_of inverts nu on both sides.
        for nu in [r(-1.3), r(0.4), r(7.0), Complex::new(0.3, 0.8)] {
            let [a, b] = multipliers_of(nu);
            assert!(((a + b) * 0.5 - nu).norm() < 1e-14 && (a * b - 1.0).norm() < 1e-14);
        }
    }

    #[test]
    fn center_members_are_the_unit_circle_pairs_outside_the_plus_one_band() {
        // The multipliers of the unstable 4.8 d Earth-Moon DRO at rtol 1e-12: the Jordan pair
        // at +1 split into a complex pair 1.15e-3 from +1, a saddle and a flip pair: no
        // oscillatory mode (the split trivial pair is not one).
        let ev = [
            c(416.44996554958703, 0.0),
            c(0.9999999944159896, 0.001154072891276347),
            c(0.9999999944159896, -0.001154072891276347),
            c(0.002401250620156656, 0.0),
            c(-51.97000729957065, 0.0),
            c(-0.019241867608273525, 0.0),
        ];
        let nu = |z: Complex<f64>| (z + 1.0 / z) * 0.5;
        let config = classify([nu(ev[0]), nu(ev[4])], SIGMA);
        assert!(matches!(config, Configuration::Pairs([Pair::Saddle { .. }, Pair::Flip { .. }])));
        assert!(center_members(&config, &ev).is_empty());
        // Two centers (one within sigma of -1, still on the circle), by decreasing angle.
        let (a, b) = (0.7f64, std::f64::consts::PI - 0.5 * SIGMA);
        let ev = [
            c(a.cos(), a.sin()),
            c(1.0 + 2e-7, 0.0),
            c(b.cos(), -b.sin()),
            c(1.0 - 2e-7, 0.0),
            c(a.cos(), -a.sin()),
            c(b.cos(), b.sin()),
        ];
        let config = classify([r(b.cos()), r(a.cos())], SIGMA);
        assert!(matches!(
            config,
            Configuration::Pairs([Pair::AtMinusOne { .. }, Pair::Center { .. }])
        ));
        assert_eq!(center_members(&config, &ev), vec![5, 0]);
        // A pair within sigma of +1 joins the trivial pair: not a center member.
        let config = classify([r((0.5 * SIGMA).cos()), r(a.cos())], SIGMA);
        assert_eq!(center_members(&config, &ev), vec![0]);
    }
}
