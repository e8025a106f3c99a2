//! The rhai binding.
