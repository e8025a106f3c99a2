//! Cartesian Keplerian modes (B&S Fig. 5; defined in the authors' Ref. 13, not in this paper).
//!
//! # Derivation
//! About a Keplerian chief the monodromy matrix is M = Phi(t0 + T, t0) = I + N with N of rank
//! one (N^2 = 0): only the semi-major-axis difference da changes the state after one period,
//! and it does so along the chief's velocity (a time shift). So the Lyapunov-Floquet matrix
//! is Lambda = ln(M) / T = N / T, with one Jordan block of size two: a drift mode and the
//! periodic mode it drifts along. Any Jordan basis therefore has
//! - v6 with da != 0 (the generalised eigenvector), and v5 = Lambda v6 = (M - I) v6 / T,
//!   which is always the chief-velocity mode: the offset circle, whatever v6 is;
//! - four more eigenvectors in ker N = {x : da(x) = 0} (three in-plane, and z, z').
//!
//! In the spherical basis, v6 = theta_r' and the in-plane eigenvectors are the theta_r rotation
//! (a line), the dr' teardrop and the circle: two non-trivial planar modes (teardrop, drift).
//! The Cartesian basis takes the Cartesian unit vectors instead:
//! v6 = e_ydot, v1 = e_x - (l_x / l_ydot) e_ydot, v3 = e_xdot - (l_xdot / l_ydot) e_ydot,
//! v5 = (M - I) e_ydot / T, v2 = e_z, v4 = e_zdot, where l is the linear da functional at the
//! epoch (the projections of e_x and e_xdot onto ker N along v6). Projecting e_y instead gives
//! y = r0 theta_r with ydot = r0' theta_r, i.e. the spherical line again, so e_x and e_xdot are
//! the only Cartesian choices that differ from the spherical basis. This basis has three
//! non-trivial planar modes (1, 3 and the drift 6) and the circle (5), as B&S Sec. II.A says;
//! for e -> 0 it tends to the CW modes' own initial conditions (x with ydot = -2 n x, xdot,
//! ydot). A basis with the circle replaced by a non-trivial mode does not exist (the Jordan
//! chain forces v5), so this is the reading used. Every mode is checked against the integrated
//! STM (`tests/kepler_modes.rs`).

use super::kepler::{weights_for, KeplerRelative, KEPLER_KINDS};
use super::FundamentalSolutions;
use crate::astro::kepler::Elements;
use crate::astro::linalg;
use crate::astro::{Mat6, Result};

/// The Cartesian Keplerian modes (unnormalised; see the module doc).
#[derive(Debug, Clone)]
pub struct CartesianModes {
    /// The relative motion the modes live in.
    pub motion: KeplerRelative,
    /// Initial conditions (column i is psi_i(t0)).
    pub initial: Mat6,
    w: Mat6,
    /// Psi(t0)^-1 (B&S Eq. 25 for the spherical basis).
    initial_inv: Mat6,
}

/// Names of the Cartesian modes.
pub const CARTESIAN_NAMES: [&str; 6] = [
    "radial (x)",
    "out-of-plane (z)",
    "radial rate (xdot)",
    "out-of-plane (zdot)",
    "offset circle",
    "drift",
];

impl CartesianModes {
    /// The Cartesian modes about `elements` (epoch t0), e >= the eccentric minimum.
    pub fn new(elements: &Elements, mu: f64, t0: f64) -> Result<Self> {
        let motion = KeplerRelative::new(elements, mu, t0)?;
        let e0 = motion.elementary(t0)?;
        let e1 = motion.elementary(t0 + motion.period())?;
        // Row 0 of E0^-1 is the da functional (column 0 of the elementary matrix is da).
        let inv = linalg::solve(&e0, &Mat6::identity(), "elementary matrix")?;
        let l = inv.row(0);
        let mut v = Mat6::zeros();
        v[(0, 0)] = 1.0;
        v[(4, 0)] = -l[0] / l[4];
        v[(2, 1)] = 1.0;
        v[(3, 2)] = 1.0;
        v[(4, 2)] = -l[3] / l[4];
        v[(5, 3)] = 1.0;
        v[(4, 5)] = 1.0;
        let ey = v.column(5).into_owned();
        let v5 = (e1 - e0) * (inv * ey) / motion.period();
        v.set_column(4, &v5);
        let w = weights_for(&motion, &v)?;
        let initial_inv = linalg::solve(&v, &Mat6::identity(), "Cartesian mode basis")?;
        Ok(CartesianModes { motion, initial: v, w, initial_inv })
    }
}

impl FundamentalSolutions for CartesianModes {
    fn psi(&self, t: f64) -> Result<Mat6> {
        Ok(self.motion.elementary(t)? * self.w)
    }
    fn epoch(&self) -> f64 {
        self.motion.t0()
    }
    fn period(&self) -> f64 {
        self.motion.period()
    }
    fn kinds(&self) -> [super::ModeKind; 6] {
        KEPLER_KINDS
    }
    fn names(&self) -> [&'static str; 6] {
        CARTESIAN_NAMES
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
