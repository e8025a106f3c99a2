//! Lyapunov-Floquet analysis of a periodic chief (B&S Eq. 2-7, 35-37), written once for every
//! chief with a period T and a plant A(t): Keplerian orbits treated numerically and corrected
//! CR3BP periodic orbits ([`PeriodicChief`]).
//!
//! - [`monodromy`]: the chief and its STM over one period, M = Phi(t0 + T, t0);
//! - [`eigenvalues`], [`eigenvector`]: the multipliers from nalgebra's real Schur form and each
//!   eigenvector by inverse iteration in complex arithmetic (no LAPACK);
//! - [`stability_indices`]: nu = (lambda + 1/lambda) / 2 of the two non-trivial pairs, from
//!   the traces of M and M^2 alone;
//! - [`matrix_log`]: ln(M) by inverse scaling and squaring (B&S Eq. 7 without eigenvectors);
//! - [`LyapunovFloquet`]: Lambda and P(t) = Phi(t, t0) exp(-Lambda (t - t0)) (Eq. 5), T-periodic
//!   with P(t0 + kT) = I (Eq. 6). The CR3BP modes build Lambda from the Jordan form instead
//!   (Eq. 37, [`crate::astro::modes::floquet`]).

use crate::astro::dynamics::Dynamics;
use crate::astro::integrate::{propagate_stm, Options, StmTrajectory};
use crate::astro::linalg::{CMat6, CVec6};
use crate::astro::{Error, Mat6, Result, Vec6};
use nalgebra::Complex;

/// A chief orbit with period T whose STM can be propagated: the one periodic-chief interface.
pub trait PeriodicChief {
    /// The period T (s for Keplerian chiefs, TU in the CR3BP).
    fn period(&self) -> f64;
    /// The epoch t0 (where P(t0) = I).
    fn epoch(&self) -> f64;
    /// The chief's state at the epoch.
    fn state0(&self) -> Vec6;
    /// The state rate f(x0) at the epoch: the eigenvector of M for the unit multiplier.
    fn rate0(&self) -> Vec6;
    /// The chief and Phi(t, t0) over [t0, t0 + T] with dense output.
    fn one_period(&self, opts: &Options) -> Result<StmTrajectory>;
}

/// Any 6-state model with a state on a periodic orbit: a Keplerian chief in the two-body model,
/// or a CR3BP orbit, propagated numerically.
#[derive(Debug, Clone, Copy)]
pub struct NumericalChief<D> {
    /// The equations of motion (and the plant A(t) = df/dx).
    pub model: D,
    /// State at the epoch.
    pub x0: Vec6,
    /// Epoch.
    pub t0: f64,
    /// Period.
    pub period: f64,
}

impl<D: Dynamics> PeriodicChief for NumericalChief<D> {
    fn period(&self) -> f64 {
        self.period
    }
    fn epoch(&self) -> f64 {
        self.t0
    }
    fn state0(&self) -> Vec6 {
        self.x0
    }
    fn rate0(&self) -> Vec6 {
        self.model.derivative(self.t0, &self.x0)
    }
    fn one_period(&self, opts: &Options) -> Result<StmTrajectory> {
        propagate_stm(&self.model, self.t0, self.x0, self.t0 + self.period, opts)
    }
}

/// The chief over one period and its monodromy matrix M = Phi(t0 + T, t0).
#[derive(Debug, Clone)]
pub struct Monodromy {
    /// Chief and STM over [t0, t0 + T].
    pub trajectory: StmTrajectory,
    /// M = Phi(t0 + T, t0).
    pub matrix: Mat6,
    /// Epoch t0.
    pub t0: f64,
    /// Period T.
    pub period: f64,
}

/// Propagate the chief and its STM over one period.
pub fn monodromy<C: PeriodicChief + ?Sized>(chief: &C, opts: &Options) -> Result<Monodromy> {
    let period = chief.period();
    if !(period.is_finite() && period > 0.0) {
        return Err(Error::invalid("period", format!("T = {period} must be positive")));
    }
    let trajectory = chief.one_period(opts)?;
    let matrix = trajectory.final_stm();
    Ok(Monodromy { trajectory, matrix, t0: chief.epoch(), period })
}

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
