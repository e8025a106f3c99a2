//! Orbit-element differences: a deputy defined by classical-element offsets from the chief,
//! its exact (nonlinear) LVLH state at the epoch, and the nonlinear truth
//! ([`crate::astro::dynamics::relative::LvlhTruth`]) of such a pair, both orbits propagated
//! (two-body analytically, or J2 numerically).
//!
//! Reading of B&S Table 1 (REPRO.md): the last difference is delta f (true anomaly), and the
//! deputy state is the exact nonlinear LVLH state, not the linear map of the differences.
//! Times are measured from the epoch (t = 0).

use crate::astro::dynamics::gravity::Gravity;
use crate::astro::dynamics::j2::J2Gravity;
use crate::astro::dynamics::relative::{LvlhTruth, TRUTH_TOLERANCE};
use crate::astro::dynamics::GravityModel;
use crate::astro::error::require_finite;
use crate::astro::frames::lvlh::Lvlh;
use crate::astro::integrate::Options;
use crate::astro::kepler::chief::KeplerChief;
use crate::astro::kepler::Elements;
use crate::astro::{Result, Vec6};

/// Classical-element differences deputy - chief (km, rad). `df` is the difference of the
/// *true* anomaly (B&S Table 1 reading, REPRO.md).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DeltaElements {
    /// Semi-major axis difference, km.
    pub da: f64,
    /// Eccentricity difference.
    pub de: f64,
    /// Inclination difference, rad.
    pub di: f64,
    /// Right ascension of the ascending node difference, rad.
    pub draan: f64,
    /// Argument of periapsis difference, rad.
    pub dargp: f64,
    /// True anomaly difference, rad.
    pub df: f64,
}

impl DeltaElements {
    /// Element differences; every field must be finite.
    pub fn new(da: f64, de: f64, di: f64, draan: f64, dargp: f64, df: f64) -> Result<Self> {
        require_finite("delta a", da)?;
        require_finite("delta e", de)?;
        require_finite("delta i", di)?;
        require_finite("delta raan", draan)?;
        require_finite("delta argp", dargp)?;
        require_finite("delta f", df)?;
        Ok(DeltaElements { da, de, di, draan, dargp, df })
    }

    /// The deputy elements chief + delta, validated (e.g. a negative deputy eccentricity is an
    /// error).
    pub fn deputy_of(&self, chief: &Elements) -> Result<Elements> {
        Elements::new(
            chief.a + self.da,
            chief.e + self.de,
            chief.i + self.di,
            chief.raan + self.draan,
            chief.argp + self.dargp,
            chief.f + self.df,
        )
    }
}

/// The exact LVLH state (rho, rho') of the deputy (chief + delta) relative to the chief at the
/// epoch. Elements are osculating with `model.mu()`; the frame rates use `model`'s acceleration
/// (for J2 the frame has omega_r != 0, which changes rho').
pub fn deputy_lvlh_at_epoch<G: GravityModel + ?Sized>(
    model: &G,
    chief: &Elements,
    delta: &DeltaElements,
) -> Result<Vec6> {
    let chief = chief.validated()?;
    let deputy = delta.deputy_of(&chief)?;
    let xc = chief.to_state(model.mu());
    let xd = deputy.to_state(model.mu());
    Ok(Lvlh::from_chief(model, &xc)?.to_lvlh(&xd))
}

/// The two-body truth of the deputy offset by `delta` from `chief` (epoch t = 0): both orbits
/// by Kepler's equation, at any t.
pub fn kepler_truth(
    mu: f64,
    chief: &Elements,
    delta: &DeltaElements,
) -> Result<LvlhTruth<Gravity>> {
    require_finite("gravitational parameter", mu)?;
    let chief = chief.validated()?;
    LvlhTruth::kepler(mu, 0.0, &chief, &delta.deputy_of(&chief)?)
}

/// The J2 truth of the deputy offset by `delta` from `chief` (epoch t = 0): both orbits
/// integrated over [0, t_end] from their osculating elements (truth runs use
/// [`TRUTH_TOLERANCE`]).
pub fn j2_truth(
    model: J2Gravity,
    chief: &Elements,
    delta: &DeltaElements,
    t_end: f64,
    opts: &Options,
) -> Result<LvlhTruth<Gravity>> {
    require_finite("final time", t_end)?;
    let chief = chief.validated()?;
    let deputy = delta.deputy_of(&chief)?;
    let (xc, xd) = (chief.to_state(model.mu), deputy.to_state(model.mu));
    LvlhTruth::new(Gravity::J2(model), xc, 0.0, t_end, *opts)?.with_deputy(&xd)
}

/// The truth of a chief's deputy offset by `delta`, valid on [0, t_end]: [`kepler_truth`] for
/// a two-body chief, [`j2_truth`] at [`TRUTH_TOLERANCE`] with J2.
pub fn truth(chief: &KeplerChief, delta: &DeltaElements, t_end: f64) -> Result<LvlhTruth<Gravity>> {
    match chief.gravity {
        Gravity::J2(j2) => {
            let opts = Options::with_tol(TRUTH_TOLERANCE, TRUTH_TOLERANCE);
            j2_truth(j2, &chief.elements, delta, t_end, &opts)
        }
        Gravity::TwoBody(_) => kepler_truth(chief.mu(), &chief.elements, delta),
    }
}
