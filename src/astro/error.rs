//! Errors of the domain core. Each variant says what went wrong with the numbers that matter;
//! the script layer adds the script position.

/// An error of the domain core.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A parameter outside its domain, e.g. `eccentricity e = 1.2 must satisfy 0 <= e < 1`.
    #[error("invalid {name}: {reason}")]
    InvalidInput {
        /// The parameter, in words ("eccentricity", "semi-major axis").
        name: &'static str,
        /// What is wrong, with the offending value.
        reason: String,
    },
    /// The integrator could not proceed (step size underflow, too many steps, non-finite state).
    #[error("integration failed at t = {t}: {reason}")]
    Integration {
        /// Time reached when the integrator stopped.
        t: f64,
        /// Why it stopped.
        reason: String,
    },
    /// A dense-output query outside the solved span.
    #[error("time {t} is outside the trajectory span [{t0}, {t1}]")]
    OutOfSpan {
        /// Requested time.
        t: f64,
        /// Start of the span.
        t0: f64,
        /// End of the span.
        t1: f64,
    },
    /// An iterative method did not converge.
    #[error("{what} did not converge in {iterations} iterations, residual {residual:.3e}")]
    NoConvergence {
        /// The method ("periodic-orbit corrector").
        what: &'static str,
        /// Iterations used.
        iterations: usize,
        /// Final residual.
        residual: f64,
    },
    /// A singular matrix or geometry.
    #[error("singular {what}: {reason}")]
    Singular {
        /// What is singular ("matrix", "element set").
        what: &'static str,
        /// Why, and what to do instead.
        reason: String,
    },
    /// A problem with no solution (a target outside the reachable set, a Dv cap too small).
    #[error("infeasible {what}: {reason}")]
    Infeasible {
        /// The problem ("impulsive plan").
        what: &'static str,
        /// Why, with the numbers that matter, and what to change.
        reason: String,
    },
    /// The work was stopped from outside: interrupted, or past its time or operation limit.
    #[error("{0}")]
    Stopped(super::interrupt::Stop),
}

impl From<super::interrupt::Stop> for Error {
    fn from(stop: super::interrupt::Stop) -> Self {
        Error::Stopped(stop)
    }
}

/// Result of the domain core.
pub type Result<T> = std::result::Result<T, Error>;

impl Error {
    /// Shorthand for [`Error::InvalidInput`].
    pub fn invalid(name: &'static str, reason: impl Into<String>) -> Self {
        Error::InvalidInput { name, reason: reason.into() }
    }

    /// The same error with `context` ("Psi(t = 3.2)") put before its reason.
    pub fn context(self, context: impl std::fmt::Display) -> Self {
        match self {
            Error::InvalidInput { name, reason } => {
                Error::InvalidInput { name, reason: format!("{context}: {reason}") }
            }
            Error::Integration { t, reason } => {
                Error::Integration { t, reason: format!("{context}: {reason}") }
            }
            Error::Singular { what, reason } => {
                Error::Singular { what, reason: format!("{context}: {reason}") }
            }
            Error::Infeasible { what, reason } => {
                Error::Infeasible { what, reason: format!("{context}: {reason}") }
            }
            other => other,
        }
    }
}

/// Reject NaN and infinities in an input parameter.
pub fn require_finite(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(Error::invalid(name, format!("{value} is not a finite number")))
    }
}
