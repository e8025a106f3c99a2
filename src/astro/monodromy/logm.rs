//! ln(M) and the Lyapunov-Floquet transformation of a periodic chief (B&S Eq. 5-7):
//! Lambda and P(t) = Phi(t, t0) exp(-Lambda (t - t0)), T-periodic with P(t0 + kT) = I.
//!
//! The CR3BP modes build Lambda from the Jordan form (Eq. 37,
//! [`crate::astro::modes::floquet`]), with [`LyapunovFloquet::with_lambda`]. [`matrix_log`] and
//! [`LyapunovFloquet::from_log`] (Lambda = ln(M) / T, Eq. 7 without eigenvectors) are kept as
//! the independent oracle the tests hold the Jordan-form Lambda against, and as the route to
//! Lambda for a chief the modes refuse (a Keplerian monodromy, six unit multipliers); no
//! script path uses them.

use super::Monodromy;
use crate::astro::{Error, Mat6, Result};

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
}
