//! Reference frames: the LVLH (Hill) frame of a Keplerian (or J2) chief, and the
//! Elliott & Bosanac LVLH frame of a CR3BP target about P2.

pub mod cr3bp_lvlh;
pub mod lvlh;
