//! B&S Eq. 14-16: the Clohessy-Wiltshire modes of a circular chief (Ref. 13's real form).
//!
//! Columns of Eq. 15 with tau = t - t0: psi_1 along-track offset, psi_2 drift (x = -2/(3n),
//! y = tau), psi_3 and psi_4 the 2:1 in-plane ellipses, psi_5 and psi_6 the out-of-plane
//! oscillations. Checked here against the CW equations x'' - 2 n y' - 3 n^2 x = 0,
//! y'' + 2 n x' = 0, z'' + n^2 z = 0 (`tests/kepler_modes.rs`), and Eq. 16 is the exact
//! inverse of Psi(t0) (all of Eq. 15-16 as printed is correct).

use super::{FundamentalSolutions, ModeKind};
use crate::astro::{Error, Mat6, Result, Vec6};

/// The CW modes of a circular chief with mean motion n (rad/s), epoch t0 (s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CwModes {
    /// Mean motion n, rad/s.
    pub n: f64,
    /// Epoch t0, s.
    pub t0: f64,
}

/// Names of the CW modes, in the order of Eq. 15.
pub const CW_NAMES: [&str; 6] = [
    "along-track offset",
    "drift",
    "ellipse (cos)",
    "ellipse (sin)",
    "out-of-plane (sin)",
    "out-of-plane (cos)",
];

impl CwModes {
    /// CW modes for mean motion n > 0.
    pub fn new(n: f64, t0: f64) -> Result<Self> {
        if !(n.is_finite() && n > 0.0 && t0.is_finite()) {
            return Err(Error::invalid("mean motion", format!("n = {n} must be positive")));
        }
        Ok(CwModes { n, t0 })
    }

    /// B&S Eq. 16: the constants of the state x0 at the epoch, in closed form.
    pub fn constants_at_epoch(&self, x: &Vec6) -> Vec6 {
        let n = self.n;
        Vec6::new(
            x[1] - 2.0 / n * x[3],
            -6.0 * n * x[0] - 3.0 * x[4],
            3.0 * n * x[0] + 2.0 * x[4],
            x[3],
            x[5] / 2.0,
            n / 2.0 * x[2],
        )
    }
}

impl FundamentalSolutions for CwModes {
    /// B&S Eq. 15.
    fn psi(&self, t: f64) -> Result<Mat6> {
        let n = self.n;
        let tau = t - self.t0;
        let (s, c) = (n * tau).sin_cos();
        #[rustfmt::skip]
        let m = Mat6::new(
            0.0, -2.0 / (3.0 * n), -c / n,      s / n,        0.0,          0.0,
            1.0, tau,              2.0 * s / n, 2.0 * c / n,  0.0,          0.0,
            0.0, 0.0,              0.0,         0.0,          2.0 * s / n,  2.0 * c / n,
            0.0, 0.0,              s,           c,            0.0,          0.0,
            0.0, 1.0,              2.0 * c,     -2.0 * s,     0.0,          0.0,
            0.0, 0.0,              0.0,         0.0,          2.0 * c,      -2.0 * s,
        );
        Ok(m)
    }
    fn epoch(&self) -> f64 {
        self.t0
    }
    fn period(&self) -> f64 {
        std::f64::consts::TAU / self.n
    }
    fn kinds(&self) -> [ModeKind; 6] {
        [
            ModeKind::Periodic,
            ModeKind::Drift,
            ModeKind::Periodic,
            ModeKind::Periodic,
            ModeKind::Periodic,
            ModeKind::Periodic,
        ]
    }
    fn names(&self) -> [&'static str; 6] {
        CW_NAMES
    }
    fn frame(&self) -> &'static str {
        "LVLH"
    }
    fn frequencies(&self) -> Vec<f64> {
        vec![self.n]
    }
    fn constants(&self, x: &Vec6, t: f64) -> Result<Vec6> {
        if t == self.t0 {
            Ok(self.constants_at_epoch(x))
        } else {
            super::psi_solve(&self.psi(t)?, x, t)
        }
    }
}
