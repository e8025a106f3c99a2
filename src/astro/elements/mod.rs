//! Relative element sets.

pub mod oe_diff;
