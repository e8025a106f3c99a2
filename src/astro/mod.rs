//! The domain core: plain Rust, no rhai, no files, no text formats.
//!
//! The modules follow the two papers: B&S is Burnett & Schaub (fundamental solutions of
//! relative motion, modal constants, control), E&B is Elliott & Bosanac (relative motion in
//! the CR3BP, geometric relative elements, shooting). In the order a reader meets them:
//!
//! | module | papers | what it holds |
//! |---|---|---|
//! | [`constants`], [`error`], [`linalg`] | | bodies and CR3BP systems with sources; the error type; the aliases, `skew`, and the one checked solve with its conditioning rule |
//! | [`integrate`] | | DOP853 with dense output and events; the one state + STM trajectory |
//! | [`interrupt`] | | the budget long native loops poll: a Ctrl-C flag, a time and an operation limit |
//! | [`kepler`] | B&S II.A | Keplerian elements and Kepler's equation; the Keplerian chief (`kepler::chief`) |
//! | [`dynamics`] | B&S Eq. 12, 64-66; E&B Eq. 1-3, 14-20 | two-body, J2 ([`dynamics::gravity::Gravity`]) and CR3BP models; LVLH plants and STMs; the nonlinear LVLH truth |
//! | [`frames`] | B&S Eq. 12-13; E&B Eq. 7-13 | the LVLH frame of a Keplerian chief and of a CR3BP target |
//! | [`monodromy`] | B&S II.C, Eq. 2-7 | a periodic chief's monodromy, its spectrum and the classification of its multipliers, Lambda and P(t) |
//! | [`periodic`] | B&S V; E&B examples | CR3BP periodic orbits: corrector, continuation, halo / Lyapunov / DRO families |
//! | [`modes`] | B&S II.A-C, Eq. 8-46; II.B, III.A, IV.B, Eq. 27-51 | fundamental solutions (CW, Keplerian, Floquet) behind one interface; modal constants as osculating states (`modes::osculating`) |
//! | [`elements`] | B&S Table 1; E&B Eq. 18-51 | orbit-element differences; E&B geometric relative elements |
//! | [`control`] | B&S III.B-C, Eq. 52-63; E&B Eq. 52-57 | maneuver plans in c-space (impulsive SOCP, two-burn, LQR); single shooting in geometric elements |

pub mod constants;
pub mod control;
pub mod dynamics;
pub mod elements;
pub mod error;
pub mod frames;
pub mod integrate;
pub mod interrupt;
pub mod kepler;
pub mod linalg;
pub mod modes;
pub mod monodromy;
pub mod periodic;

pub use error::{Error, Result};
pub use linalg::{Mat3, Mat6, Vec3, Vec6};
