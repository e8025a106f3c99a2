//! Continuation of symmetric periodic orbits into families: pseudo-arclength (step along the
//! family tangent, the null vector of the crossing Jacobian, and correct on the hyperplane
//! normal to it; this passes turning points of every natural parameter) and natural parameter
//! (step a fixed x0, z0, period or Jacobi constant).
//!
//! Steps are measured in scaled unknowns w = u ./ s, with s the system's own scale (for a
//! libration-point family s = (gamma, gamma, gamma, pi / lambda): the distance from the nearer
//! primary to the L-point and the linear half period), so that the same step settings serve
//! Earth-Moon (gamma = 0.16 LU) and Mars-Phobos (gamma = 0.0018 LU).

use super::corrector::{correct, Constraint, Correction, CorrectorOptions, Unknowns};
use crate::astro::dynamics::cr3bp::Cr3bp;
use crate::astro::{Error, Result};

/// Pseudo-arclength settings; steps are in scaled unknowns (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContinuationOptions {
    /// Most members to add (the start not counted).
    pub max_members: usize,
    /// First step.
    pub ds: f64,
    /// Smallest step before the continuation stops.
    pub ds_min: f64,
    /// Largest step.
    pub ds_max: f64,
    /// Largest angle (rad) between the tangents of consecutive members; a step that turns
    /// more is retried shorter (so the continuation does not jump onto a crossing family).
    pub max_turn: f64,
    /// Corrector settings of each member.
    pub corrector: CorrectorOptions,
}

impl Default for ContinuationOptions {
    fn default() -> Self {
        ContinuationOptions {
            max_members: 400,
            ds: 0.01,
            ds_min: 1e-6,
            ds_max: 0.03,
            max_turn: 0.2,
            corrector: CorrectorOptions::default(),
        }
    }
}

/// Why a continuation ended.
#[derive(Debug, Clone, PartialEq)]
pub enum Stop {
    /// `max_members` reached.
    MaxMembers,
    /// The caller's stop condition held (the caller knows which).
    Condition,
    /// No correction converged down to `ds_min`: the last step tried and its error.
    StepTooSmall {
        /// The last step tried (scaled).
        step: f64,
        /// The corrector's error there.
        error: Error,
    },
    /// Corrections converged, but the family turned by more than `max_turn` even at `ds_min`
    /// (a sharp fold or a branch point).
    TurningPoint {
        /// The last step tried (scaled).
        step: f64,
        /// The angle between the tangents (rad).
        angle: f64,
    },
}

/// The unit family tangent in scaled unknowns at a converged orbit (the null vector of
/// dG/dw = dG/du diag(s)), oriented along `previous` (scaled) when given.
pub fn scaled_tangent(c: &Correction, scale: &Unknowns, previous: Option<&Unknowns>) -> Unknowns {
    let mut j = c.jacobian;
    for col in 0..4 {
        for row in 0..3 {
            j[(row, col)] *= scale[col];
        }
    }
    let t = super::corrector::null_vector(&j);
    match previous {
        Some(p) if t.dot(p) < 0.0 => -t,
        _ => t,
    }
}

/// Pseudo-arclength continuation from the converged `start` along `direction` (unscaled: its
/// sign picks the side of the tangent). `scale(u)` gives the scale s of the unknowns at the
/// member with unknowns u; `keep_going(member)` is asked after each new member (false stops; the member that failed
/// it is handed back as the second value of the result so the caller can locate the boundary);
/// `progress(n)` after each member.
///
/// Step control: a member found in <= 3 Newton iterations with a small turn grows the step by
/// 1.5 (up to `ds_max`), one needing >= 6 iterations or turning by more than half of
/// `max_turn` shrinks it by 0.6; a failed correction, a turn above `max_turn` or a corrected
/// point farther than half a step from the predictor halves it and retries.
pub fn pseudo_arclength(
    model: &Cr3bp,
    start: &Correction,
    direction: &Unknowns,
    opts: &ContinuationOptions,
    scale: impl Fn(&Unknowns) -> Unknowns,
    mut keep_going: impl FnMut(&Correction) -> bool,
    mut progress: impl FnMut(usize),
) -> Result<(Vec<Correction>, Option<Correction>, Stop)> {
    let mut out: Vec<Correction> = Vec::new();
    let mut prev = start.clone();
    let mut s = scale(&prev.u);
    let mut tangent = scaled_tangent(&prev, &s, None);
    if tangent.component_mul(&s).dot(direction) < 0.0 {
        tangent = -tangent;
    }
    let mut ds = opts.ds;
    while out.len() < opts.max_members {
        crate::astro::interrupt::check()?;
        let step_u = tangent.component_mul(&s);
        let point = prev.u + step_u * ds;
        // t . ((u - u_prev) ./ s) = ds, i.e. the hyperplane through the predictor with normal
        // t ./ s in the unscaled unknowns.
        let normal = tangent.component_div(&s);
        let constraint = Constraint::Hyperplane { point, normal };
        let mut co = opts.corrector;
        co.step_scale = s;
        let reject = |ds: &mut f64, why: Stop| -> Option<Stop> {
            *ds *= 0.5;
            if *ds < opts.ds_min {
                Some(why)
            } else {
                None
            }
        };
        match correct(model, point, prev.planar, &constraint, &co) {
            Ok(next) => {
                let s_next = scale(&next.u);
                let t = scaled_tangent(&next, &s_next, Some(&tangent));
                let angle = t.dot(&tangent).clamp(-1.0, 1.0).acos();
                let drift = (next.u - point).component_div(&s).norm();
                if angle > opts.max_turn || drift > 0.5 * ds.max(opts.ds_min) {
                    let step = ds;
                    if let Some(stop) = reject(&mut ds, Stop::TurningPoint { step, angle }) {
                        return Ok((out, None, stop));
                    }
                    continue;
                }
                if !keep_going(&next) {
                    return Ok((out, Some(next), Stop::Condition));
                }
                if next.iterations <= 3 && angle < 0.5 * opts.max_turn {
                    ds = (ds * 1.5).min(opts.ds_max);
                } else if next.iterations >= 6 || angle > 0.5 * opts.max_turn {
                    ds = (ds * 0.6).max(opts.ds_min);
                }
                tangent = t;
                s = s_next;
                prev = next.clone();
                out.push(next);
                progress(out.len());
            }
            // Stopped work is not a failed correction: no smaller step is tried.
            Err(e @ Error::Stopped(_)) => return Err(e),
            Err(e) => {
                let step = ds;
                if let Some(stop) = reject(&mut ds, Stop::StepTooSmall { step, error: e }) {
                    return Ok((out, None, stop));
                }
            }
        }
    }
    Ok((out, None, Stop::MaxMembers))
}

/// A root of `g` along the chord from member `a` to member `b` of a family (g(a) and g(b) of
/// opposite signs): regula falsi (Illinois) on the chord parameter, each point corrected on
/// the hyperplane through it normal to the chord. Returns the orbit with |g| <= `tol` (or the
/// best found when the bracket has shrunk to 1e-14) and its value of g.
pub fn root_on_chord(
    model: &Cr3bp,
    a: &Correction,
    b: &Correction,
    opts: &CorrectorOptions,
    mut g: impl FnMut(&Correction) -> Result<f64>,
    tol: f64,
) -> Result<(Correction, f64)> {
    let chord = b.u - a.u;
    let at = |s: f64| a.u + chord * s;
    let (mut lo, mut flo) = (0.0, g(a)?);
    let (mut hi, mut fhi) = (1.0, g(b)?);
    if flo == 0.0 {
        return Ok((a.clone(), 0.0));
    }
    if fhi == 0.0 {
        return Ok((b.clone(), 0.0));
    }
    if flo * fhi > 0.0 {
        return Err(Error::invalid(
            "bracket",
            format!("the function has the same sign at both members ({flo:e}, {fhi:e})"),
        ));
    }
    let mut side = 0;
    let mut best: Option<(Correction, f64)> = None;
    for _ in 0..80 {
        let s = ((lo * fhi - hi * flo) / (fhi - flo)).clamp(lo, hi);
        let c = correct(
            model,
            at(s),
            a.planar,
            &Constraint::Hyperplane { point: at(s), normal: chord },
            opts,
        )?;
        let fs = g(&c)?;
        let done = fs.abs() <= tol || (hi - lo).abs() < 1e-14;
        let better = match &best {
            Some((_, fb)) => fs.abs() < fb.abs(),
            None => true,
        };
        if better {
            best = Some((c, fs));
        }
        if done {
            break;
        }
        if fs * fhi > 0.0 {
            hi = s;
            fhi = fs;
            if side == -1 {
                flo *= 0.5;
            }
            side = -1;
        } else {
            lo = s;
            flo = fs;
            if side == 1 {
                fhi *= 0.5;
            }
            side = 1;
        }
    }
    best.ok_or(Error::NoConvergence {
        what: "root along a family",
        iterations: 80,
        residual: f64::NAN,
    })
}
