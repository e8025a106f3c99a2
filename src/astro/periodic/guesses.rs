//! First guesses of the families from the linearisation about a collinear point (planar and
//! vertical Lyapunov orbits) and a small circular retrograde orbit about P2 (the DRO seed).
//! Halos need no analytic guess: they start at their bifurcation from the planar Lyapunov
//! family ([`super::families`]).

use super::corrector::Unknowns;
use crate::astro::dynamics::cr3bp::Cr3bp;
use crate::astro::Result;
use std::f64::consts::PI;

/// A collinear point with its linearisation (Szebehely; Richardson 1980, Eq. 8 with n = 2).
#[derive(Debug, Clone, Copy)]
pub(super) struct Collinear {
    /// Which point (1, 2 or 3).
    pub l: usize,
    /// x of the point.
    pub x: f64,
    /// Distance to the nearer primary (P2 for L1, L2; P1 for L3).
    pub gamma: f64,
    /// c2 = (1 - mu) / r1^3 + mu / r2^3 (U_xx = 1 + 2 c2, U_zz = -c2).
    pub c2: f64,
    /// In-plane center frequency lambda: lambda^4 + (c2 - 2) lambda^2 - (c2 - 1)(1 + 2 c2) = 0.
    pub lambda: f64,
    /// y / x amplitude ratio of the in-plane oscillation, (lambda^2 + 1 + 2 c2) / (2 lambda).
    pub k: f64,
}

impl Collinear {
    pub(super) fn new(model: &Cr3bp, l: usize) -> Result<Self> {
        let mu = model.mu;
        let x = model.collinear_point(l)?.x;
        let (r1, r2) = ((x + mu).abs(), (x - 1.0 + mu).abs());
        let gamma = if l == 3 { r1 } else { r2 };
        let c2 = (1.0 - mu) / r1.powi(3) + mu / r2.powi(3);
        let lambda = (0.5 * (2.0 - c2 + (9.0 * c2 * c2 - 8.0 * c2).sqrt())).sqrt();
        let k = (lambda * lambda + 1.0 + 2.0 * c2) / (2.0 * lambda);
        Ok(Collinear { l, x, gamma, c2, lambda, k })
    }

    /// The scale of the unknowns at `u`: gamma for positions, gamma or |ydot0| (whichever is
    /// larger: the crossing speed grows without bound as a family nears a primary) for the
    /// velocity, the linear half period for T/2.
    pub(super) fn scale(&self, u: &Unknowns) -> Unknowns {
        Unknowns::new(self.gamma, self.gamma, self.gamma.max(u[2].abs()), PI / self.lambda)
    }

    /// The side of the point facing P2 along x (+1 for L1 and L3, -1 for L2).
    pub(super) fn toward_p2(l: usize) -> f64 {
        if l == 2 {
            -1.0
        } else {
            1.0
        }
    }

    /// The linear planar Lyapunov orbit with x-amplitude `ax` (LU): the unknowns
    /// (x0, z0 = 0, ydot0, T/2 = pi / lambda) at the crossing on P2's side.
    pub(super) fn linear_lyapunov(&self, ax: f64) -> Unknowns {
        let sgn = Self::toward_p2(self.l);
        Unknowns::new(self.x + sgn * ax, 0.0, -sgn * self.k * self.lambda * ax, PI / self.lambda)
    }

    /// The linear vertical oscillation z = az cos(sqrt(c2) t) at the point: the unknowns at
    /// its z = az crossing (T/2 = pi / sqrt(c2)).
    pub(super) fn linear_vertical(&self, az: f64) -> Unknowns {
        Unknowns::new(self.x, az, 0.0, PI / self.c2.sqrt())
    }
}

/// The DRO seed: a circular retrograde orbit about P2 of radius d = 0.1 (mu / 3)^(1/3) (a tenth
/// of the Hill radius, where P1's pull is a small perturbation), as (x0, ydot0) at its crossing
/// between L1 and P2; ydot0 = sqrt(mu / d) + d adds the frame's rotation to the inertial speed.
pub(super) fn dro_seed(mu: f64) -> (f64, f64) {
    let d = 0.1 * (mu / 3.0).cbrt();
    (1.0 - mu - d, (mu / d).sqrt() + d)
}
