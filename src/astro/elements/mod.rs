//! Relative element sets.
//!
//! | module | element set |
//! |---|---|
//! | [`oe_diff`] | orbit-element differences of a Keplerian deputy |
//! | [`geometric`] | Elliott & Bosanac geometric elements (h, eps, theta) about a CR3BP periodic orbit |

pub mod geometric;
pub mod oe_diff;
