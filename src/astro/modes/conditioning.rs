//! How well a set of fundamental solutions serves as coordinates of relative motion: the
//! figures every `modes()` reports.
//!
//! cond(Psi(t0)) in km, km/s mixes two things: the unit ratio (velocity entries are ~n times
//! the position entries, so even the CW modes have cond ~ 60 / n, 2e5 at a = 26600 km) and the
//! state-space distortion at the epoch. The unit-free figure removes the units: a length unit
//! scales every row alike (cond unchanged), a time unit scales the velocity rows, and the one
//! taken is the time unit that balances the position and velocity rows of Psi(t0) (equal
//! Frobenius norms; equilibrated rows are close to the best diagonal scaling, van der Sluis).
//! 1/n is not that unit near periapsis of an eccentric orbit, where the motion's own rate is
//! the local one (125 n at e = 0.95): scaled by 1/n the default basis exceeded 1e6 there for
//! every e > 0.9, balanced it stays below 3.4e5 for every e <= 0.95 and epoch
//! (`tests/roe_modes.rs`).
//! Neither says whether modal constants cancel; the position Gramian does. With the Eq.
//! 26-normalised modes,
//!
//! ```text
//! G = (1/T) int_t0^(t0+T) P(t)^T P(t) dt,   P = position rows of Psi(t)   (6 x 6, c-space)
//! kappa = 1 / sqrt(lambda_min(G))
//! ```
//!
//! c^T G c is the mean square position of the relative orbit x = Psi c over one orbit, so
//! kappa is the largest ratio |c| / rms|position|: how much larger than the relative motion
//! itself the constants can get by cancelling. It is unit-free and independent of a (B&S's
//! spherical modes at e = 0.001 have kappa = 1.7e3: a 100 m deputy with |c| ~ 140 km; the ROE
//! modes stay below ~41 for e <= 0.95).

use super::FundamentalSolutions;
use crate::astro::{Mat6, Result};

/// Cancellation factor above which a basis is reported as ill-suited to its chief.
pub const CANCELLATION_WARNING: f64 = 100.0;

/// Samples per period of the Gramian's midpoint rule (the integrand is smooth and periodic
/// apart from the drift column's linear growth; 256 points are exact to ~1e-6 relative at
/// e = 0.95).
pub const GRAMIAN_SAMPLES: usize = 256;

/// The conditioning figures of a set of modes at its epoch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Conditioning {
    /// 2-norm cond(Psi(t0)) in the modes' own units (km, km/s or LU, LU/TU).
    pub cond: f64,
    /// 2-norm cond(Psi(t0)) in the time unit that balances its position and velocity rows
    /// (module doc): unit-free.
    pub cond_scaled: f64,
    /// The cancellation factor kappa (module doc).
    pub cancellation: f64,
}

impl Conditioning {
    /// The figures of `modes` (normalised or not: the cancellation factor is computed for the
    /// columns as given, so pass the Eq. 26-normalised modes for the documented meaning).
    pub fn of<F: FundamentalSolutions + ?Sized>(modes: &F) -> Result<Self> {
        let psi0 = modes.psi(modes.epoch())?;
        Ok(Conditioning {
            cond: condition_number(&psi0),
            cond_scaled: balanced_condition_number(&psi0),
            cancellation: cancellation_factor(modes, GRAMIAN_SAMPLES)?,
        })
    }

    /// Whether the constants can cancel by more than [`CANCELLATION_WARNING`].
    pub fn ill_suited(&self) -> bool {
        self.cancellation.is_nan() || self.cancellation > CANCELLATION_WARNING
    }
}

/// 2-norm condition number sigma_max / sigma_min of a 6x6 matrix.
pub fn condition_number(m: &Mat6) -> f64 {
    let sv = m.singular_values();
    sv.max() / sv.min()
}

/// Condition number with the velocity rows multiplied by 1/n: the unit-free figure, which does
/// not grow with the orbit's period the way the km / (km/s) one does.
pub fn scaled_condition_number(m: &Mat6, n: f64) -> f64 {
    let mut s = *m;
    for k in 3..6 {
        s.row_mut(k).unscale_mut(n);
    }
    condition_number(&s)
}

/// Condition number in the time unit that balances the position rows (0..3) and the velocity
/// rows (3..6): the velocity rows divided by |V|_F / |P|_F (module doc).
pub fn balanced_condition_number(m: &Mat6) -> f64 {
    let position = m.fixed_view::<3, 6>(0, 0).norm();
    let velocity = m.fixed_view::<3, 6>(3, 0).norm();
    if !(position > 0.0 && velocity > 0.0 && (velocity / position).is_finite()) {
        return condition_number(m);
    }
    scaled_condition_number(m, velocity / position)
}

/// The position Gramian G over one period from the epoch (module doc), midpoint rule in time
/// on `samples` points.
pub fn position_gramian<F: FundamentalSolutions + ?Sized>(
    modes: &F,
    samples: usize,
) -> Result<Mat6> {
    let (t0, period) = (modes.epoch(), modes.period());
    let n = samples.max(8);
    let mut g = Mat6::zeros();
    for k in 0..n {
        let t = t0 + period * (k as f64 + 0.5) / n as f64;
        let p = modes.psi(t)?.fixed_view::<3, 6>(0, 0).into_owned();
        g += p.transpose() * p;
    }
    Ok(g / n as f64)
}

/// kappa = 1 / sqrt(lambda_min(G)): the cancellation factor of the modes (module doc).
pub fn cancellation_factor<F: FundamentalSolutions + ?Sized>(
    modes: &F,
    samples: usize,
) -> Result<f64> {
    let g = position_gramian(modes, samples)?;
    Ok(1.0 / g.symmetric_eigenvalues().min().max(0.0).sqrt())
}
