//! The types most Rust programs against relmo need, in one `use relmo::prelude::*;`.
//! `tests/prelude.rs` builds a Keplerian chief and the Floquet modes of a halo from it alone.

pub use crate::astro::constants::{Body, EARTH};
pub use crate::astro::control::impulsive::{plan_impulsive, ImpulsiveOptions};
pub use crate::astro::control::lqr::{lqr, LqrWeights};
pub use crate::astro::control::plan::ManeuverPlan;
pub use crate::astro::control::two_burn::two_burn;
pub use crate::astro::dynamics::cr3bp::Cr3bpModel;
pub use crate::astro::dynamics::gravity::Gravity;
pub use crate::astro::elements::geometric::GeometricElements;
pub use crate::astro::integrate::Options as IntegrationOptions;
pub use crate::astro::kepler::chief::KeplerChief;
pub use crate::astro::kepler::Elements;
pub use crate::astro::modes::floquet::{FloquetModes, FloquetOptions};
pub use crate::astro::modes::{FundamentalSolutions, ModeKind, Normalized};
pub use crate::astro::monodromy::monodromy;
pub use crate::astro::periodic::families::{Branch, Family, FamilyOptions, Selector};
pub use crate::astro::periodic::PeriodicOrbit;
pub use crate::astro::{Error, Mat6, Result, Vec6};
pub use crate::script::Relmo;
