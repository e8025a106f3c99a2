#![doc = include_str!("../README.md")]

pub mod astro;
pub mod export;
pub mod figures;
pub mod import;
pub mod memory;
pub mod output;
pub mod plot;
pub mod prelude;
pub mod report;
pub mod script;
