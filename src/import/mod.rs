//! Files read into relmo's types: the JPL three-body periodic-orbit catalogue ([`jpl`]).
//!
//! Reading is a file format, so it lives here, not in the domain core; the script layer
//! resolves the file name (inside the script's folder) and turns the rows into orbits.

pub mod jpl;
