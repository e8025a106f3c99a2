//! Continuation of symmetric periodic orbits into families: natural parameter (step a fixed
//! x0, z0, period or Jacobi constant) and pseudo-arclength (step along the family tangent, the
//! null vector of the crossing Jacobian, and correct on the hyperplane normal to it; this
//! passes turning points of every natural parameter).

use super::corrector::{correct, Constraint, Correction, CorrectorOptions, Unknowns};
use crate::astro::dynamics::cr3bp::Cr3bp;
use crate::astro::{Error, Result};

/// Pseudo-arclength settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContinuationOptions {
    /// Most members to add (the start not counted).
    pub max_members: usize,
    /// First step (in the unknowns' norm: LU, LU/TU and TU mixed).
    pub ds: f64,
    /// Smallest step before the continuation stops.
    pub ds_min: f64,
    /// Largest step.
    pub ds_max: f64,
    /// Corrector settings of each member.
    pub corrector: CorrectorOptions,
}

impl Default for ContinuationOptions {
    fn default() -> Self {
        ContinuationOptions {
            max_members: 200,
            ds: 1e-3,
            ds_min: 1e-7,
            ds_max: 2e-2,
            corrector: CorrectorOptions::default(),
        }
    }
}

/// Why a continuation ended.
#[derive(Debug, Clone, PartialEq)]
pub enum Stop {
    /// `max_members` reached.
    MaxMembers,
    /// The caller's stop condition held.
    Condition,
    /// The step fell below `ds_min`: the last error.
    StepTooSmall(Error),
}

/// Pseudo-arclength continuation from the converged `start` along `direction` (its sign picks
/// the side of the tangent). `keep_going(member)` is asked after each new member (false stops,
/// and the member that failed it is not kept); `progress(n)` after each member.
///
/// Step control: a member found in <= 3 Newton iterations grows the step by 1.5 (up to
/// `ds_max`), one needing >= 6 halves it; a failed correction halves it and retries.
pub fn pseudo_arclength(
    model: &Cr3bp,
    start: &Correction,
    direction: &Unknowns,
    opts: &ContinuationOptions,
    mut keep_going: impl FnMut(&Correction) -> bool,
    mut progress: impl FnMut(usize),
) -> Result<(Vec<Correction>, Stop)> {
    let mut out: Vec<Correction> = Vec::new();
    let mut prev = start.clone();
    let mut tangent = prev.tangent();
    if tangent.dot(direction) < 0.0 {
        tangent = -tangent;
    }
    let mut ds = opts.ds;
    while out.len() < opts.max_members {
        crate::astro::interrupt::check()?;
        let point = prev.u + tangent * ds;
        let constraint = Constraint::Hyperplane { point, normal: tangent };
        match correct(model, point, prev.planar, &constraint, &opts.corrector) {
            Ok(next) => {
                if !keep_going(&next) {
                    return Ok((out, Stop::Condition));
                }
                let mut t = next.tangent();
                if t.dot(&tangent) < 0.0 {
                    t = -t;
                }
                if next.iterations <= 3 {
                    ds = (ds * 1.5).min(opts.ds_max);
                } else if next.iterations >= 6 {
                    ds *= 0.5;
                }
                tangent = t;
                prev = next.clone();
                out.push(next);
                progress(out.len());
            }
            // Stopped work is not a failed correction: no smaller step is tried.
            Err(e @ Error::Stopped(_)) => return Err(e),
            Err(e) => {
                ds *= 0.5;
                if ds < opts.ds_min {
                    return Ok((out, Stop::StepTooSmall(e)));
                }
            }
        }
    }
    Ok((out, Stop::MaxMembers))
}
