//! Fundamental solutions of linearised relative motion (B&S Eq. 1, 8, 26).
//!
//! Whatever the chief (a circular orbit and the CW modes, an eccentric Kepler orbit and the
//! spherical or Cartesian Keplerian modes, a CR3BP periodic orbit and its Floquet modes), a
//! set of modes answers three questions through [`FundamentalSolutions`]:
//!
//! - `psi(t)`: the 6x6 matrix whose columns are the modes psi_1..psi_6 at time t;
//! - `constants(x, t)`: the modal constants c with x = Psi(t) c;
//! - `state(c, t)`: x(t) = Psi(t) c.
//!
//! Control (B_c(t) = Psi(t)^-1 [0; I]), design sweeps, plots and the J2 variation of
//! parameters are written once against this trait. [`Normalized`] scales each mode so its
//! largest position norm over exactly one chief period from the epoch is 1 (B&S Eq. 26).
//!
//! | file | what it holds |
//! |---|---|
//! | `cw.rs` | CW modes of a circular chief (Eq. 14-16) |
//! | `kepler.rs` | the analytic Keplerian linear motion and the spherical modes (Eq. 17-25, errata) |
//! | `cartesian.rs` | the Cartesian Keplerian Jordan basis (Fig. 5; derivation in its doc) |
//! | `roe.rs` | relative-orbit-element modes: the default of every Keplerian chief (why: its doc) |
//! | `conditioning.rs` | cond(Psi(t0)), unit-free cond and the cancellation factor every `modes()` reports |
//! | `floquet.rs` | numerical Floquet modes of a CR3BP periodic orbit (Eq. 35-46) |
//! | `sweep.rs` | design sweeps with re-scaling and the t0 / T/2 markers (Fig. 7-9) |
//! | [`osculating`] | modal constants as osculating states: variation of parameters (J2), first-order expansion (Sec. II.B, III.A, IV.B) |

use crate::astro::linalg;
use crate::astro::{Error, Mat6, Result, Vec6};
use nalgebra::SMatrix;

pub mod cartesian;
pub mod conditioning;
pub mod cw;
pub mod floquet;
pub mod kepler;
pub mod osculating;
pub mod roe;
pub mod sweep;

/// What a mode does over time.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ModeKind {
    /// Periodic with the chief (the trivial / along-track / offset-circle modes).
    Periodic,
    /// Grows linearly in time (the period-mismatch drift).
    Drift,
    /// Bounded oscillation at its own frequency (a center pair member; out-of-plane modes).
    Center,
    /// Decays (stable real eigenvalue).
    Stable,
    /// Grows exponentially (unstable real eigenvalue).
    Unstable,
    /// A member of a Floquet block near a bifurcation or a resonance: a basis vector of an
    /// invariant subspace whose exponents are within ~sigma / T of each other (or of zero); it
    /// can grow linearly or be slightly stable or unstable, not one of these alone.
    Degenerate,
}

impl ModeKind {
    /// Lower-case name used by scripts.
    pub fn name(self) -> &'static str {
        match self {
            ModeKind::Periodic => "trivial",
            ModeKind::Drift => "drift",
            ModeKind::Center => "center",
            ModeKind::Stable => "stable",
            ModeKind::Unstable => "unstable",
            ModeKind::Degenerate => "degenerate",
        }
    }
}

/// Six fundamental solutions of a linear relative-motion model about a periodic chief.
///
/// Times are the model's own: seconds for Keplerian chiefs, TU for CR3BP orbits. Relative
/// states are in the model's frame ([`FundamentalSolutions::frame`]).
pub trait FundamentalSolutions: Sync {
    /// Psi(t): column i is mode i + 1 at time t.
    fn psi(&self, t: f64) -> Result<Mat6>;
    /// The epoch t0 of the modes (where the constants of an initial state are taken).
    fn epoch(&self) -> f64;
    /// The chief's period (s or TU).
    fn period(&self) -> f64;
    /// The kind of each mode, in order.
    fn kinds(&self) -> [ModeKind; 6];
    /// A short descriptive name of each mode ("along-track", "teardrop", ...).
    fn names(&self) -> [&'static str; 6];
    /// The frame of the relative state ("LVLH" or "rotating").
    fn frame(&self) -> &'static str;

    /// Characteristic frequencies of the oscillatory modes (rad per time unit), if known.
    fn frequencies(&self) -> Vec<f64> {
        Vec::new()
    }

    /// Eigenvalues (re, im) behind the modes (e.g. Floquet multipliers), if any.
    fn eigenvalues(&self) -> Vec<(f64, f64)> {
        Vec::new()
    }

    /// Modal constants c of the relative state x at time t: Psi(t) c = x.
    fn constants(&self, x: &Vec6, t: f64) -> Result<Vec6> {
        psi_solve(&self.psi(t)?, x, t)
    }

    /// The relative state x(t) = Psi(t) c.
    fn state(&self, c: &Vec6, t: f64) -> Result<Vec6> {
        Ok(self.psi(t)? * c)
    }
}

/// Psi(t)^-1 b (modal constants of a state, or of the columns of a matrix), by the core's
/// checked solve ([`crate::astro::linalg`]): a singular Psi means the modes are not independent.
pub fn psi_solve<const M: usize>(
    psi: &Mat6,
    b: &SMatrix<f64, 6, M>,
    t: f64,
) -> Result<SMatrix<f64, 6, M>> {
    linalg::solve(psi, b, "fundamental-solution matrix")
        .map_err(|e| e.context(format!("Psi(t = {t})")))
}

/// Largest position norm of each mode over one period from the epoch, sampled on `samples`
/// points and refined by golden-section search around the best sample (B&S Eq. 26).
pub fn max_position_norms<F: FundamentalSolutions + ?Sized>(
    modes: &F,
    samples: usize,
) -> Result<Vec6> {
    let (t0, period) = (modes.epoch(), modes.period());
    let n = samples.max(8);
    let norm_of =
        |t: f64, i: usize| -> Result<f64> { Ok(modes.psi(t)?.fixed_view::<3, 1>(0, i).norm()) };
    let mut grid = Vec::with_capacity(n + 1);
    for k in 0..=n {
        let t = t0 + period * k as f64 / n as f64;
        grid.push((t, modes.psi(t)?));
    }
    let mut out = Vec6::zeros();
    for i in 0..6 {
        let (best, _) = grid
            .iter()
            .enumerate()
            .map(|(k, (_, p))| (k, p.fixed_view::<3, 1>(0, i).norm()))
            .fold((0, f64::NEG_INFINITY), |acc, x| if x.1 > acc.1 { x } else { acc });
        // Golden-section refinement of the maximum inside the neighbouring grid cells.
        let dt = period / n as f64;
        let (mut a, mut b) = ((grid[best].0 - dt).max(t0), (grid[best].0 + dt).min(t0 + period));
        let g = 0.5 * (5f64.sqrt() - 1.0);
        let (mut c, mut d) = (b - g * (b - a), a + g * (b - a));
        let (mut fc, mut fd) = (norm_of(c, i)?, norm_of(d, i)?);
        for _ in 0..40 {
            if fc > fd {
                b = d;
                d = c;
                fd = fc;
                c = b - g * (b - a);
                fc = norm_of(c, i)?;
            } else {
                a = c;
                c = d;
                fc = fd;
                d = a + g * (b - a);
                fd = norm_of(d, i)?;
            }
        }
        let sampled =
            grid.iter().map(|(_, p)| p.fixed_view::<3, 1>(0, i).norm()).fold(0.0, f64::max);
        out[i] = sampled.max(fc).max(fd);
    }
    Ok(out)
}

/// Modes scaled so each one's largest position norm over one period from the epoch is 1
/// (B&S Eq. 26). The constants are then in the position unit (km, or LU in the CR3BP).
#[derive(Debug, Clone)]
pub struct Normalized<F> {
    /// The unnormalised modes.
    pub inner: F,
    /// ||psi_i|| of Eq. 26: the factor each mode was divided by.
    pub scale: Vec6,
}

impl<F: FundamentalSolutions> Normalized<F> {
    /// Normalise `inner`; a mode with no position component over the period is an error.
    pub fn new(inner: F) -> Result<Self> {
        let scale = max_position_norms(&inner, 256)?;
        if let Some(i) = scale.iter().position(|s| !(s.is_finite() && *s > 0.0)) {
            return Err(Error::Singular {
                what: "mode normalisation",
                reason: format!("mode {} has no position component over one period", i + 1),
            });
        }
        Ok(Normalized { inner, scale })
    }
}

impl<F: FundamentalSolutions> FundamentalSolutions for Normalized<F> {
    fn psi(&self, t: f64) -> Result<Mat6> {
        let mut p = self.inner.psi(t)?;
        for i in 0..6 {
            let s = self.scale[i];
            p.column_mut(i).unscale_mut(s);
        }
        Ok(p)
    }
    fn epoch(&self) -> f64 {
        self.inner.epoch()
    }
    fn period(&self) -> f64 {
        self.inner.period()
    }
    fn kinds(&self) -> [ModeKind; 6] {
        self.inner.kinds()
    }
    fn names(&self) -> [&'static str; 6] {
        self.inner.names()
    }
    fn frame(&self) -> &'static str {
        self.inner.frame()
    }
    fn frequencies(&self) -> Vec<f64> {
        self.inner.frequencies()
    }
    fn eigenvalues(&self) -> Vec<(f64, f64)> {
        self.inner.eigenvalues()
    }
    /// Eq. 26: c_bar_i = c_i ||psi_i||, from the inner modes' constants.
    fn constants(&self, x: &Vec6, t: f64) -> Result<Vec6> {
        Ok(self.inner.constants(x, t)?.component_mul(&self.scale))
    }
}
