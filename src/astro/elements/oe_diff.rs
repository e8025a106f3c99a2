//! Orbit-element differences: a deputy defined by classical-element offsets from the chief,
//! and its exact (nonlinear) LVLH state at the epoch and at later times with both orbits
//! propagated (two-body analytically, or J2 numerically): the nonlinear truth of relative motion.
//!
//! Reading of B&S Table 1 (REPRO.md): the last difference is delta f (true anomaly), and the
//! deputy state is the exact nonlinear LVLH state, not the linear map of the differences.
//! Times are measured from the epoch (t = 0).

use crate::astro::dynamics::gravity::Gravity;
use crate::astro::dynamics::j2::J2Gravity;
use crate::astro::dynamics::relative::TRUTH_TOLERANCE;
use crate::astro::dynamics::twobody::TwoBody;
use crate::astro::dynamics::GravityModel;
use crate::astro::error::require_finite;
use crate::astro::frames::lvlh::Lvlh;
use crate::astro::integrate::{propagate, Options, Solution};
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

#[derive(Debug, Clone)]
enum Propagation {
    Analytic(TwoBody),
    Numerical(Box<Numerical>),
}

#[derive(Debug, Clone)]
struct Numerical {
    model: J2Gravity,
    chief: Solution<Vec6>,
    deputy: Solution<Vec6>,
}

/// Nonlinear truth of a chief/deputy pair defined by elements + differences at the epoch.
#[derive(Debug, Clone)]
pub struct RelativeTruth {
    chief0: Elements,
    deputy0: Elements,
    propagation: Propagation,
}

impl RelativeTruth {
    /// Two-body truth: both orbits propagated analytically with Kepler's equation (any t).
    pub fn kepler(mu: f64, chief: &Elements, delta: &DeltaElements) -> Result<Self> {
        require_finite("gravitational parameter", mu)?;
        let chief0 = chief.validated()?;
        let deputy0 = delta.deputy_of(&chief0)?;
        Ok(RelativeTruth { chief0, deputy0, propagation: Propagation::Analytic(TwoBody::new(mu)) })
    }

    /// J2 truth: both orbits integrated numerically over [0, t_end] from their osculating
    /// elements at the epoch (truth runs use
    /// [`crate::astro::dynamics::relative::TRUTH_TOLERANCE`]).
    pub fn j2(
        model: J2Gravity,
        chief: &Elements,
        delta: &DeltaElements,
        t_end: f64,
        opts: &Options,
    ) -> Result<Self> {
        require_finite("final time", t_end)?;
        let chief0 = chief.validated()?;
        let deputy0 = delta.deputy_of(&chief0)?;
        let xc = chief0.to_state(model.mu);
        let xd = deputy0.to_state(model.mu);
        let chief_sol = propagate(&model, 0.0, xc, t_end, opts)?;
        let deputy_sol = propagate(&model, 0.0, xd, t_end, opts)?;
        Ok(RelativeTruth {
            chief0,
            deputy0,
            propagation: Propagation::Numerical(Box::new(Numerical {
                model,
                chief: chief_sol,
                deputy: deputy_sol,
            })),
        })
    }

    /// The truth of a chief's deputy offset by `delta`, valid on [0, t_end]: analytic for a
    /// two-body chief, integrated at the truth tolerance with J2.
    pub fn of_chief(chief: &KeplerChief, delta: &DeltaElements, t_end: f64) -> Result<Self> {
        match chief.gravity {
            Gravity::J2(j2) => {
                let opts = Options::with_tol(TRUTH_TOLERANCE, TRUTH_TOLERANCE);
                Self::j2(j2, &chief.elements, delta, t_end, &opts)
            }
            Gravity::TwoBody(_) => Self::kepler(chief.mu(), &chief.elements, delta),
        }
    }

    /// Chief elements at the epoch.
    pub fn chief_elements(&self) -> Elements {
        self.chief0
    }

    /// Deputy elements at the epoch.
    pub fn deputy_elements(&self) -> Elements {
        self.deputy0
    }

    /// The gravity model of the truth (for frames and plants).
    pub fn model(&self) -> &dyn GravityModel {
        match &self.propagation {
            Propagation::Analytic(m) => m,
            Propagation::Numerical(n) => &n.model,
        }
    }

    /// Chief inertial state at time t since the epoch.
    pub fn chief_state_at(&self, t: f64) -> Result<Vec6> {
        match &self.propagation {
            Propagation::Analytic(m) => Ok(self.chief0.propagate(m.mu, t)?.to_state(m.mu)),
            Propagation::Numerical(n) => n.chief.state_at(t),
        }
    }

    /// Deputy inertial state at time t since the epoch.
    pub fn deputy_state_at(&self, t: f64) -> Result<Vec6> {
        match &self.propagation {
            Propagation::Analytic(m) => Ok(self.deputy0.propagate(m.mu, t)?.to_state(m.mu)),
            Propagation::Numerical(n) => n.deputy.state_at(t),
        }
    }

    /// The chief's LVLH frame at time t since the epoch.
    pub fn chief_frame_at(&self, t: f64) -> Result<Lvlh> {
        Lvlh::from_chief(self.model(), &self.chief_state_at(t)?)
    }

    /// Exact deputy LVLH state (rho, rho') at time t since the epoch.
    pub fn deputy_lvlh_at(&self, t: f64) -> Result<Vec6> {
        Ok(self.chief_frame_at(t)?.to_lvlh(&self.deputy_state_at(t)?))
    }
}
