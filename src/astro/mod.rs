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
//! | [`floquet`] | monodromy, multipliers, eigenvectors, Lambda and P(t) of a periodic chief |
//! | [`periodic`] | CR3BP periodic orbits: corrector, continuation, halo / Lyapunov / DRO families |
//! | [`perturb`] | modal constants as osculating states: variation of parameters (J2), first-order expansion |

pub mod constants;
pub mod control;
pub mod dynamics;
pub mod elements;
pub mod error;
pub mod floquet;
pub mod frames;
pub mod integrate;
pub mod kepler;
pub mod modes;
pub mod periodic;
pub mod perturb;

pub use error::{Error, Result};

use nalgebra::{SMatrix, SVector};

/// A 3-vector (km, km/s, or nondimensional in the CR3BP).
pub type Vec3 = SVector<f64, 3>;
/// A 6-state (position, velocity).
pub type Vec6 = SVector<f64, 6>;
/// A 3x3 matrix.
pub type Mat3 = SMatrix<f64, 3, 3>;
/// A 6x6 matrix (STM, plant, fundamental-solution matrix).
pub type Mat6 = SMatrix<f64, 6, 6>;
