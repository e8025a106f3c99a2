//! ln(M) and the Lyapunov-Floquet transformation of a periodic chief (B&S Eq. 5-7):
//! Lambda and P(t) = Phi(t, t0) exp(-Lambda (t - t0)), T-periodic with P(t0 + kT) = I.
//!
//! The CR3BP modes build Lambda = V L V^-1 from their real block form (Eq. 37,
//! [`crate::astro::modes::floquet`]), with the closed-form [`log_2x2`] / [`exp_2x2`] on the
//! 2x2 blocks near a bifurcation and [`matrix_log`] on the larger ones. [`matrix_log`] and
//! [`LyapunovFloquet::from_log`] (Lambda = ln(M) / T, Eq. 7 without eigenvectors) are also the
//! independent oracle the tests hold the block-form Lambda against, and the route to Lambda for
//! a chief the modes refuse (a Keplerian monodromy in a non-symplectic state); no script path
//! uses [`LyapunovFloquet`].

use super::Monodromy;
use crate::astro::{Error, Mat6, Result};
use nalgebra::Matrix2;

/// Gauss-Legendre nodes and weights on [0, 1] (Newton on the Legendre recurrence).
fn gauss_legendre01(n: usize) -> Vec<(f64, f64)> {
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, x);
            for k in 2..=n {
                let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
            let dx = p1 / dp;
            x -= dx;
            if dx.abs() < 1e-16 {
                break;
            }
        }
        let w = 2.0 / ((1.0 - x * x) * dp * dp);
        out.push((0.5 * (1.0 + x), 0.5 * w));
    }
    out
}

/// Principal matrix logarithm (B&S Eq. 7 without eigenvectors) by inverse scaling and
/// squaring: Denman-Beavers square roots until ||X - I|| <= 0.25, then
/// ln(I + E) = int_0^1 E (I + s E)^-1 ds by 12-point Gauss-Legendre, times 2^k. Needs no
/// eigenvalue on the closed negative real axis (a flip multiplier is refused).
pub fn matrix_log(m: &Mat6) -> Result<Mat6> {
    let singular = |what: &str| Error::Singular {
        what: "matrix logarithm",
        reason: format!(
            "{what}: the monodromy has a multiplier on the negative real axis or is singular"
        ),
    };
    let mut x = *m;
    let mut k = 0u32;
    while (x - Mat6::identity()).norm() > 0.25 {
        if k >= 64 {
            return Err(singular("no convergence of the square roots"));
        }
        let (mut y, mut z) = (x, Mat6::identity());
        let mut converged = false;
        for _ in 0..100 {
            let yi = y.try_inverse().ok_or_else(|| singular("square root"))?;
            let zi = z.try_inverse().ok_or_else(|| singular("square root"))?;
            let yn = (y + zi) * 0.5;
            let zn = (z + yi) * 0.5;
            let d = (yn - y).norm() / yn.norm();
            y = yn;
            z = zn;
            if d < 1e-15 {
                converged = true;
                break;
            }
        }
        if !converged || !y.iter().all(|v| v.is_finite()) {
            return Err(singular("Denman-Beavers square root"));
        }
        x = y;
        k += 1;
    }
    let e = x - Mat6::identity();
    let mut log = Mat6::zeros();
    for (s, w) in gauss_legendre01(12) {
        let inv = (Mat6::identity() + e * s).try_inverse().ok_or_else(|| singular("quadrature"))?;
        log += e * inv * w;
    }
    Ok(log * 2f64.powi(k as i32))
}

/// A Lyapunov-Floquet transformation: Lambda and the T-periodic P(t) of B&S Eq. 5-7.
#[derive(Debug, Clone)]
pub struct LyapunovFloquet {
    /// Chief and STM over one period.
    pub monodromy: Monodromy,
    /// The LTI plant Lambda with exp(Lambda T) = M.
    pub lambda: Mat6,
}

impl LyapunovFloquet {
    /// Lambda = ln(M) / T (B&S Eq. 7) by [`matrix_log`].
    pub fn from_log(monodromy: Monodromy) -> Result<Self> {
        let lambda = matrix_log(&monodromy.matrix)? / monodromy.period;
        Ok(LyapunovFloquet { monodromy, lambda })
    }

    /// With a Lambda computed elsewhere (e.g. from the Jordan form, B&S Eq. 37).
    pub fn with_lambda(monodromy: Monodromy, lambda: Mat6) -> Self {
        LyapunovFloquet { monodromy, lambda }
    }

    /// (t - t0) reduced into [0, T): the time since the last whole period.
    pub fn reduce(&self, t: f64) -> f64 {
        let (t0, period) = (self.monodromy.t0, self.monodromy.period);
        let tau = t - t0;
        let r = tau - period * (tau / period).floor();
        if r >= period {
            0.0
        } else {
            r.max(0.0)
        }
    }

    /// Phi(t0 + tau, t0) for tau in [0, T] from the dense one-period trajectory.
    pub fn stm(&self, tau: f64) -> Result<Mat6> {
        self.monodromy.trajectory.stm_at(self.monodromy.t0 + tau)
    }

    /// P(t) = Phi(t0 + tau', t0) exp(-Lambda tau') with tau' = (t - t0) mod T (B&S Eq. 5, 6):
    /// one period of the STM serves any t.
    pub fn p(&self, t: f64) -> Result<Mat6> {
        let tau = self.reduce(t);
        Ok(self.stm(tau)? * (-self.lambda * tau).exp())
    }
}

// Closed-form exp and log of a real 2x2 matrix, stable where its eigenvalues meet (the
// Floquet blocks near a bifurcation).
//
// Any real 2x2 A = m I + N with m = tr(A) / 2 and N = A - m I has N^2 = d I, d = m^2 - det A
// (Cayley-Hamilton). So every analytic f(A) = a I + b N, with b the divided difference of f
// over the eigenvalues m +- sqrt(d):
//
// - exp(A s) = e^{m s} (cosh(r s) I + sinh(r s) / r N), r = sqrt(d) (d > 0), with cos/sin
//   for d < 0 (r = sqrt(-d)) and I + s N for d = 0;
// - ln(A) = ln(det A) / 2 I + g N with g = atanh(r / m) / r (d > 0), atan2(r, m) / r (d < 0),
//   1 / m (d = 0): the principal real logarithm, defined when no eigenvalue is <= 0.
//
// The divided differences stay finite as d -> 0 (a pair merging into a Jordan block), unlike
// an eigenvector formula.

fn split(a: &Matrix2<f64>) -> (f64, Matrix2<f64>, f64) {
    let m = 0.5 * (a[(0, 0)] + a[(1, 1)]);
    let n = a - Matrix2::identity() * m;
    // d from N itself (N^2 = d I): -det N, no cancellation against m^2.
    let d = -(n[(0, 0)] * n[(1, 1)] - n[(0, 1)] * n[(1, 0)]);
    (m, n, d)
}

/// exp(A s).
pub fn exp_2x2(a: &Matrix2<f64>, s: f64) -> Matrix2<f64> {
    let (m, n, d) = split(a);
    let (c, k) = if d > 0.0 {
        let r = d.sqrt();
        ((r * s).cosh(), (r * s).sinh() / r)
    } else if d < 0.0 {
        let r = (-d).sqrt();
        ((r * s).cos(), (r * s).sin() / r)
    } else {
        (1.0, s)
    };
    (Matrix2::identity() * c + n * k) * (m * s).exp()
}

/// The principal real logarithm, or None if an eigenvalue is real and <= 0.
pub fn log_2x2(a: &Matrix2<f64>) -> Option<Matrix2<f64>> {
    let (m, n, d) = split(a);
    let det = m * m - d;
    if det <= 0.0 {
        return None;
    }
    let g = if d > 0.0 {
        let r = d.sqrt();
        if m <= r {
            return None; // a real eigenvalue m - r <= 0
        }
        let x = r / m;
        // atanh(x) / r without cancellation for small x.
        if x < 1e-8 {
            1.0 / m
        } else {
            0.5 * (2.0 * x / (1.0 - x)).ln_1p() / r
        }
    } else if d < 0.0 {
        let r = (-d).sqrt();
        r.atan2(m) / r
    } else {
        if m <= 0.0 {
            return None;
        }
        1.0 / m
    };
    Some(Matrix2::identity() * (0.5 * det.ln()) + n * g)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gauss_legendre_integrates_polynomials() {
        let q = gauss_legendre01(12);
        let s: f64 = q.iter().map(|(x, w)| w * x.powi(9)).sum();
        assert!((s - 0.1).abs() < 1e-15);
    }

    #[test]
    fn matrix_log_inverts_exp() {
        let a = Mat6::from_fn(|i, j| ((i * 7 + j * 3) % 5) as f64 * 0.1 - 0.2);
        let l = matrix_log(&a.exp()).unwrap();
        assert!((l.exp() - a.exp()).norm() < 1e-12 * a.exp().norm());
    }

    fn check(a: Matrix2<f64>) {
        let l = log_2x2(&a).unwrap();
        let back = exp_2x2(&l, 1.0);
        assert!((back - a).amax() < 1e-13 * a.amax().max(1.0), "{a} -> {l} -> {back}");
    }

    #[test]
    fn log_inverts_exp_in_every_regime() {
        check(Matrix2::new(2.0, 0.3, 0.1, 0.7)); // real distinct
        check(Matrix2::new(0.6, -0.8, 0.8, 0.6)); // rotation
        check(Matrix2::new(1.0, 2.0, 0.0, 1.0)); // Jordan at 1
        check(Matrix2::new(1.0, 1e-9, -1e-9, 1.0)); // rotation by 1e-9
        check(Matrix2::new(1.0 + 1e-9, 1.0, 0.0, 1.0 - 1e-9)); // nearly Jordan
        check(Matrix2::new(-0.99, 0.1, -0.5, -0.99)); // rotation near pi
        assert!(log_2x2(&Matrix2::new(-2.0, 0.0, 0.0, -0.5)).is_none());
        assert!(log_2x2(&Matrix2::new(-1.0, 1.0, 0.0, -1.0)).is_none());
    }

    #[test]
    fn exp_matches_the_series() {
        for a in [
            Matrix2::new(0.2, 0.3, -0.1, 0.05),
            Matrix2::new(0.0, 1.0, 0.0, 0.0),
            Matrix2::new(0.1, -2.0, 2.0, 0.1),
        ] {
            for s in [0.0, 0.3, -1.7, 4.0] {
                let e = exp_2x2(&a, s);
                let r = (a * s).exp();
                assert!((e - r).amax() < 1e-13 * r.amax(), "{a} s={s}");
            }
        }
    }
}
