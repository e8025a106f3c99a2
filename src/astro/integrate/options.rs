//! Integration settings.

/// Integration settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// Relative tolerance (default 1e-12).
    pub rtol: f64,
    /// Absolute tolerance (default 1e-12).
    pub atol: f64,
    /// Step limit before giving up (default 1_000_000). Counts attempted steps, accepted and
    /// rejected, as Hairer's `NMAX` does.
    pub max_steps: usize,
    /// First step size; chosen automatically when `None`.
    pub h_initial: Option<f64>,
    /// Largest step size magnitude; unbounded when `None`.
    pub h_max: Option<f64>,
}

impl Default for Options {
    fn default() -> Self {
        Options { rtol: 1e-12, atol: 1e-12, max_steps: 1_000_000, h_initial: None, h_max: None }
    }
}

impl Options {
    /// Default options with the given tolerances.
    pub fn with_tol(rtol: f64, atol: f64) -> Self {
        Options { rtol, atol, ..Options::default() }
    }
}
