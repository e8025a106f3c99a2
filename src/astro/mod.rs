//! The domain core: plain Rust, no rhai, no files, no plots.
//!
//! | module | what it holds |
//! |---|---|
//! | [`constants`] | bodies (Earth mu, R, J2) and CR3BP systems, with sources |
//! | [`integrate`] | DOP853 adaptive integration, dense output, events, STM propagation |
//! | [`kepler`] | Keplerian elements <-> inertial state, anomalies, period |
//! | [`frames`] | LVLH (Hill) frames of a Keplerian chief and of a CR3BP target about P2 |
//! | [`dynamics`] | two-body, J2, CR3BP equations of motion; linearised relative plants |
//! | [`elements`] | relative element sets (orbit-element differences, E&B geometric elements) |
//! | [`modes`] | fundamental solutions (CW, Keplerian, Floquet) behind one interface |
//! | [`control`] | maneuver plans in c-space: fuel-optimal impulsive (SOCP), two-burn, LQR |
//! | [`monodromy`] | monodromy of a periodic chief, its spectrum and classification, Lambda and P(t) |
//! | [`periodic`] | CR3BP periodic orbits: corrector, continuation, halo / Lyapunov / DRO families |

pub mod constants;
pub mod control;
pub mod dynamics;
pub mod elements;
pub mod error;
pub mod frames;
pub mod integrate;
pub mod kepler;
pub mod linalg;
pub mod modes;
pub mod monodromy;
pub mod periodic;

pub use error::{Error, Result};
pub use linalg::{Mat3, Mat6, Vec3, Vec6};
