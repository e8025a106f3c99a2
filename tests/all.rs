//! The integration tests, one module per feature (one test binary: `cargo test --release`;
//! one feature: `cargo test --release --test all control::`).

mod common;

mod bad_input;
mod cli;
mod control;
mod core_bindings;
mod cr3bp_bindings;
mod cr3bp_core;
mod cr3bp_families;
mod cr3bp_floquet;
mod docs;
mod export_formats;
mod floquet_configurations;
mod floquet_orbits;
mod fuzz;
mod geometric_elements;
mod integrate;
mod j2_constants;
mod kepler_chiefs;
mod kepler_core;
mod kepler_modes;
mod no_silent_nan;
mod paper_checks;
mod parallel;
mod plot;
mod prelude;
mod repl_terminal;
mod report;
mod roe_modes;
mod script_basics;
mod script_layer;
mod scripts;
