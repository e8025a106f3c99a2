//! Families of symmetric periodic orbits for any mass ratio 0 < mu <= 0.5: planar Lyapunov
//! (L1, L2, L3) from the libration point's linearisation, halo (north and south, through the
//! NRHO range) from its bifurcation with the planar Lyapunov family, vertical Lyapunov from the
//! libration point's out-of-plane oscillation, and DROs from a small retrograde orbit about P2.
//! Each is continued by pseudo-arclength in the system's own scale ([`continuation`]) until a
//! stated end ([`FamilyEnd`]): the surface of a primary (located exactly), the family's return
//! to the plane, a size limit, a fold, a failed correction or the member limit.
//!
//! A [`Family`] holds converged members only, with period, Jacobi constant, stability indices
//! (ordered by continuity along the family), center frequencies, extents and closest
//! approaches, and picks a member by any of these ([`Selector`]): a criterion met by several
//! members is refused with the list of matches unless [`Pick`] chooses one.
//!
//! [`continuation`]: super::continuation

use super::continuation::{pseudo_arclength, root_on_chord, ContinuationOptions, Stop};
use super::corrector::{self, correct, Constraint, Correction, CorrectorOptions, Unknowns};
use super::guesses::{dro_seed, Collinear};
pub use super::Branch;
use super::{EpochRule, Extents, FamilyKind, OrbitKind, PeriodicOrbit};
use crate::astro::constants::DAY;
use crate::astro::dynamics::cr3bp::{Cr3bp, Cr3bpModel};
use crate::astro::monodromy::spectrum;
use crate::astro::{Error, Result, Vec6};
use nalgebra::Complex;
use std::f64::consts::PI;

/// |nu| may exceed 1 by this much and the member still counts as linearly stable: the
/// stability boundaries (nu = +-1) are members of the family, located to this precision.
pub const STABILITY_TOLERANCE: f64 = 1e-7;

/// One member of a family.
#[derive(Debug, Clone)]
pub struct FamilyMember {
    /// The corrector's unknowns (x0, z0, ydot0, T/2) at the continuation's crossing.
    pub u: Unknowns,
    /// Epoch state by the family's [`EpochRule`].
    pub state0: Vec6,
    /// Whether the epoch is the half-period crossing (not the crossing of `u`).
    pub epoch_at_half: bool,
    /// Period, TU.
    pub period: f64,
    /// Jacobi constant.
    pub jacobi: f64,
    /// Stability indices nu = (lambda + 1/lambda) / 2 (see [`spectrum::stability_indices`]),
    /// ordered by continuity along the family: index k follows one multiplier pair.
    pub stability: [Complex<f64>; 2],
    /// Center frequencies arg(lambda) / T of the center pairs ([`spectrum::center_frequencies`]),
    /// decreasing (rad/TU).
    pub frequencies: Vec<f64>,
    /// Smallest distance to P2 (LU).
    pub perilune_radius: f64,
    /// Amplitude (LU): max |z| for halo and vertical orbits, max |y| for planar ones.
    pub amplitude: f64,
    /// Box and closest approaches to both primaries over one period.
    pub extents: Extents,
    /// Scaled arclength along the family from its first member.
    pub arclength: f64,
}

impl FamilyMember {
    /// Whether every non-trivial multiplier is on the unit circle (|nu| <= 1, real), with
    /// [`STABILITY_TOLERANCE`].
    pub fn is_stable(&self) -> bool {
        self.stability.iter().all(|n| n.im.abs() < 1e-12 && n.re.abs() <= 1.0 + STABILITY_TOLERANCE)
    }
}

/// What a member is picked by (lengths in LU, times in TU).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Selector {
    /// Period, TU.
    Period(f64),
    /// Jacobi constant.
    Jacobi(f64),
    /// Amplitude, LU (see [`FamilyMember::amplitude`]).
    Amplitude(f64),
    /// The `index`-th (0-based, decreasing order) center frequency, rad/TU.
    Frequency {
        /// Target frequency.
        value: f64,
        /// Which center frequency.
        index: usize,
    },
    /// The extent max - min along `axis` (0 = x, 1 = y, 2 = z), LU.
    Extent {
        /// 0, 1 or 2.
        axis: usize,
        /// Target extent.
        value: f64,
    },
    /// x of the epoch state, LU.
    X0(f64),
    /// z of the epoch state, LU.
    Z0(f64),
    /// Smallest distance to P2, LU.
    PeriluneRadius(f64),
    /// Stability index `index` (0 or 1, in the family's continuity order), real.
    Stability {
        /// 0 or 1.
        index: usize,
        /// Target index.
        value: f64,
    },
}

impl Selector {
    /// The quantity in words.
    pub fn name(&self) -> &'static str {
        match self {
            Selector::Period(_) => "period",
            Selector::Jacobi(_) => "Jacobi constant",
            Selector::Amplitude(_) => "amplitude",
            Selector::Frequency { .. } => "center frequency",
            Selector::Extent { axis: 0, .. } => "x extent",
            Selector::Extent { axis: 1, .. } => "y extent",
            Selector::Extent { .. } => "z extent",
            Selector::X0(_) => "x0",
            Selector::Z0(_) => "z0",
            Selector::PeriluneRadius(_) => "perilune radius",
            Selector::Stability { .. } => "stability index",
        }
    }
    /// The target value.
    pub fn target(&self) -> f64 {
        match *self {
            Selector::Period(v)
            | Selector::Jacobi(v)
            | Selector::Amplitude(v)
            | Selector::X0(v)
            | Selector::Z0(v)
            | Selector::PeriluneRadius(v) => v,
            Selector::Frequency { value, .. }
            | Selector::Extent { value, .. }
            | Selector::Stability { value, .. } => value,
        }
    }
    /// The member's value of the quantity, if it has one.
    pub fn value(&self, m: &FamilyMember) -> Option<f64> {
        match *self {
            Selector::Period(_) => Some(m.period),
            Selector::Jacobi(_) => Some(m.jacobi),
            Selector::Amplitude(_) => Some(m.amplitude),
            Selector::Frequency { index, .. } => m.frequencies.get(index).copied(),
            Selector::Extent { axis, .. } => (axis < 3).then(|| m.extents.size()[axis]),
            Selector::X0(_) => Some(m.state0[0]),
            Selector::Z0(_) => Some(m.state0[2]),
            Selector::PeriluneRadius(_) => Some(m.perilune_radius),
            Selector::Stability { index, .. } => {
                m.stability.get(index).filter(|n| n.im.abs() < 1e-12).map(|n| n.re)
            }
        }
    }
    /// Whether the quantity changes continuously from member `a` to its neighbour `b`: a
    /// center frequency is not when a multiplier pair enters or leaves the unit circle between
    /// them (the k-th frequency then jumps to another pair), the epoch coordinates are not when
    /// the epoch moves to the other crossing.
    fn continuous(&self, a: &FamilyMember, b: &FamilyMember) -> bool {
        match self {
            Selector::Frequency { .. } => a.frequencies.len() == b.frequencies.len(),
            Selector::X0(_) | Selector::Z0(_) => a.epoch_at_half == b.epoch_at_half,
            _ => true,
        }
    }
    /// The same quantity with another target.
    fn with_target(&self, v: f64) -> Selector {
        let mut s = *self;
        match &mut s {
            Selector::Period(x)
            | Selector::Jacobi(x)
            | Selector::Amplitude(x)
            | Selector::X0(x)
            | Selector::Z0(x)
            | Selector::PeriluneRadius(x) => *x = v,
            Selector::Frequency { value, .. }
            | Selector::Extent { value, .. }
            | Selector::Stability { value, .. } => *value = v,
        }
        s
    }
}

/// How to choose among several members that meet a criterion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Pick {
    /// Only one may match; several are an error listing them.
    Unique,
    /// The match whose value of this quantity (another criterion, e.g. the Jacobi constant
    /// when selecting by period) is nearest to its target.
    Near(Selector),
    /// The `k`-th match (0-based) in continuation order.
    Index(usize),
}

/// A place where a selector's quantity crosses its target: between members `bracket` and
/// `bracket + 1`, at `fraction` of the way (linear interpolation), with the interpolated
/// period, Jacobi constant and amplitude for the caller's choice.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Match {
    /// The first member of the bracket.
    pub bracket: usize,
    /// Where in the bracket (0 .. 1).
    pub fraction: f64,
    /// Interpolated period, TU.
    pub period: f64,
    /// Interpolated Jacobi constant.
    pub jacobi: f64,
    /// Interpolated amplitude, LU.
    pub amplitude: f64,
}

/// Family settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FamilyOptions {
    /// Continuation settings (members, steps in the system's scale, corrector).
    pub continuation: ContinuationOptions,
    /// A family ends where an orbit comes closer to a primary than its radius times
    /// (1 + `surface_margin`); default 0.036 (1800 km from the Moon's centre).
    pub surface_margin: f64,
}

impl Default for FamilyOptions {
    fn default() -> Self {
        FamilyOptions { continuation: ContinuationOptions::default(), surface_margin: 0.036 }
    }
}

/// How a family starts.
#[derive(Debug, Clone, PartialEq)]
pub enum FamilyStart {
    /// At a bifurcation from another family, where a stability index crosses +1 (located by
    /// root-finding along that family).
    Bifurcation {
        /// The family it branches from.
        from: FamilyKind,
        /// Period of the bifurcation orbit, TU.
        period: f64,
        /// Its Jacobi constant.
        jacobi: f64,
        /// The crossing stability index there (1 up to the root-finding tolerance).
        index: f64,
    },
    /// From the linearisation about a libration point (amplitude in LU).
    LibrationPoint {
        /// Amplitude of the first member, LU.
        amplitude: f64,
    },
    /// From a small retrograde orbit about P2 (radius in LU); `surface` when the first members
    /// were inside P2 and the family starts at the orbit grazing its surface.
    RetrogradeSeed {
        /// Radius of the seed, LU.
        radius: f64,
        /// Whether the family starts at the surface of P2.
        surface: bool,
    },
}

/// Why a family ends.
#[derive(Debug, Clone, PartialEq)]
pub enum FamilyEnd {
    /// The orbits reach the surface of a primary (+ margin): the last member grazes it.
    Surface {
        /// 1 or 2.
        primary: usize,
        /// Its name.
        name: &'static str,
        /// The limit, km from its centre.
        limit_km: f64,
    },
    /// The halo / vertical family returns to the xy-plane (another bifurcation).
    ReturnedToPlane,
    /// A size limit of the family kind (DROs: 0.7 LU from P2).
    SizeLimit(String),
    /// The family turns too sharply to follow (a fold or branch point).
    TurningPoint {
        /// The last step tried (scaled).
        step: f64,
        /// The turn between tangents, rad.
        angle: f64,
    },
    /// No correction converged at the smallest step.
    CorrectionFailed {
        /// The last step tried (scaled).
        step: f64,
        /// The corrector's error.
        error: Error,
    },
    /// The member limit.
    MemberLimit(usize),
}

impl std::fmt::Display for FamilyStart {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            FamilyStart::Bifurcation { from, period, jacobi, index } => write!(
                f,
                "bifurcation from the {} family at T = {period:.6} TU, C = {jacobi:.9} \
                 (crossing index {index:.9})",
                from.name()
            ),
            FamilyStart::LibrationPoint { amplitude } => {
                write!(f, "libration point linearisation (first amplitude {amplitude:.3e} LU)")
            }
            FamilyStart::RetrogradeSeed { radius, surface: false } => {
                write!(f, "retrograde orbit of radius {radius:.3e} LU about P2")
            }
            FamilyStart::RetrogradeSeed { radius, surface: true } => {
                write!(f, "the orbit grazing the surface of P2 (seeded at radius {radius:.3e} LU)")
            }
        }
    }
}

impl std::fmt::Display for FamilyEnd {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            FamilyEnd::Surface { primary, name, limit_km } => write!(
                f,
                "reached the surface of P{primary} ({name}): closest approach {limit_km:.1} km"
            ),
            FamilyEnd::ReturnedToPlane => write!(f, "returned to the xy-plane"),
            FamilyEnd::SizeLimit(what) => write!(f, "size limit: {what}"),
            FamilyEnd::TurningPoint { step, angle } => write!(
                f,
                "turning point: the family turns by {:.1} deg at the smallest step {step:.1e}",
                angle.to_degrees()
            ),
            FamilyEnd::CorrectionFailed { step, error } => {
                write!(f, "correction failed at step {step:.1e}: {error}")
            }
            FamilyEnd::MemberLimit(n) => write!(f, "member limit ({n})"),
        }
    }
}

/// A family of symmetric periodic orbits, members in continuation order.
#[derive(Debug, Clone)]
pub struct Family {
    /// The system.
    pub model: Cr3bpModel,
    /// Kind of orbits.
    pub kind: OrbitKind,
    /// Which family (planar and vertical Lyapunov told apart).
    pub family: FamilyKind,
    /// Libration point (1, 2 or 3; 0 for DROs).
    pub l: usize,
    /// Halo branch (North for the other families).
    pub branch: Branch,
    /// The members (converged, at least 2).
    pub members: Vec<FamilyMember>,
    /// Corrector settings used (also for selections).
    pub corrector: CorrectorOptions,
    /// How the family starts.
    pub start: FamilyStart,
    /// Why it ends.
    pub end: FamilyEnd,
}

/// The largest value of `f(state)` over a dense trajectory ([`super::geometry::extremum`]).
pub use super::geometry::extremum;

fn member_of(model: &Cr3bpModel, fk: FamilyKind, c: &Correction) -> Result<FamilyMember> {
    let m = c.monodromy_by_symmetry()?;
    let period = c.period();
    let cr = &model.dynamics;
    let extents = Extents::of(&c.half, cr.primary1(), cr.primary2(), true)?;
    let amplitude =
        if fk.spatial() { extents.max.z.abs().max(extents.min.z.abs()) } else { extents.max.y };
    let (a, b) = (c.state0(), c.half_state());
    let p2 = cr.primary2();
    let dist = |x: &Vec6| (x.fixed_rows::<3>(0) - p2).norm();
    let epoch_at_half = match fk.epoch_rule() {
        EpochRule::FarFromP2 => dist(&b) > dist(&a),
        EpochRule::NearSideOfP2 => a[0] > p2.x && b[0] < p2.x,
        EpochRule::AsGiven => false,
    };
    Ok(FamilyMember {
        u: c.u,
        state0: if epoch_at_half { b } else { a },
        epoch_at_half,
        period,
        jacobi: cr.jacobi(&a),
        stability: spectrum::stability_indices(&m),
        frequencies: spectrum::center_frequencies(&m, period)?,
        perilune_radius: extents.closest[1],
        amplitude,
        extents,
        arclength: 0.0,
    })
}

/// The epoch rule of a kind of orbit (REPRO.md).
pub fn epoch_rule(kind: OrbitKind) -> EpochRule {
    match kind {
        OrbitKind::Halo | OrbitKind::Lyapunov => EpochRule::FarFromP2,
        OrbitKind::Dro => EpochRule::NearSideOfP2,
        OrbitKind::Custom => EpochRule::AsGiven,
    }
}

fn check_l(l: usize) -> Result<()> {
    if (1..=3).contains(&l) {
        Ok(())
    } else {
        Err(Error::invalid(
            "libration point",
            format!("L{l}: families are built about the collinear points L1, L2 or L3"),
        ))
    }
}

/// Corrector settings with the family's scale for the Newton step limit.
fn scaled_corrector(opts: &FamilyOptions, s: &Unknowns) -> CorrectorOptions {
    let mut co = opts.continuation.corrector;
    co.step_scale = *s;
    co.max_step = 0.5;
    co
}

/// Closest approach limits (LU) to P1 and P2: radius (1 + margin), 0 where unknown.
fn surface_limits(model: &Cr3bpModel, opts: &FamilyOptions) -> [f64; 2] {
    [1, 2].map(|k| model.system.radius_lu(k) * (1.0 + opts.surface_margin))
}

/// The first primary (1 or 2) whose limit the member passes inside, if any.
fn below_surface(m: &FamilyMember, limits: &[f64; 2]) -> Option<usize> {
    (1..=2).find(|&k| limits[k - 1] > 0.0 && m.extents.closest[k - 1] < limits[k - 1])
}

/// What [`grow`] does with members inside a primary's limit.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Inside {
    /// The family ends there.
    Ends,
    /// The family has not yet left P2 (DROs from a point-mass seed): drop members until one is
    /// outside, and start at the grazing orbit.
    StartsOutside,
}

/// The members grown by pseudo-arclength from `start` (not included) and the reason it ended;
/// `started_at_surface` when the first member is the orbit grazing P2 ([`Inside::StartsOutside`]).
struct Grown {
    members: Vec<(Correction, FamilyMember)>,
    end: FamilyEnd,
    started_at_surface: bool,
}

#[allow(clippy::too_many_arguments)] // the continuation's problem, its rules and its settings
fn grow(
    model: &Cr3bpModel,
    fk: FamilyKind,
    start: &Correction,
    direction: Unknowns,
    scale: &dyn Fn(&Unknowns) -> Unknowns,
    extra_stop: &dyn Fn(&Correction) -> Option<FamilyEnd>,
    inside: Inside,
    opts: &FamilyOptions,
    progress: &mut dyn FnMut(usize),
) -> Result<Grown> {
    let cr = &model.dynamics;
    let limits = surface_limits(model, opts);
    let mut kept: Vec<(Correction, FamilyMember)> = Vec::new();
    let mut stopped: Option<FamilyEnd> = None;
    let mut surface_hit: Option<usize> = None;
    let mut failure: Option<Error> = None;
    let mut outside = inside == Inside::Ends;
    let mut started_at_surface = false;
    let mut last_inside: Option<Correction> = if outside { None } else { Some(start.clone()) };
    let mut cont = opts.continuation;
    cont.corrector = scaled_corrector(opts, &scale(&start.u));
    let mut keep = |c: &Correction| -> bool {
        if let Some(e) = extra_stop(c) {
            stopped = Some(e);
            return false;
        }
        let m = match member_of(model, fk, c) {
            Ok(m) => m,
            Err(e) => {
                failure = Some(e);
                return false;
            }
        };
        match below_surface(&m, &limits) {
            Some(k) if outside => {
                surface_hit = Some(k);
                false
            }
            Some(_) => {
                last_inside = Some(c.clone());
                true
            }
            None => {
                if !outside {
                    outside = true;
                    // Start at the orbit that grazes the surface.
                    if let Some(prev) = &last_inside {
                        let co = scaled_corrector(opts, &scale(&c.u));
                        let g = |x: &Correction| -> Result<f64> {
                            Ok(member_of(model, fk, x)?.extents.closest[1] - limits[1])
                        };
                        if let Ok((b, _)) = root_on_chord(cr, prev, c, &co, g, 1e-12 * limits[1]) {
                            if let Ok(mb) = member_of(model, fk, &b) {
                                kept.push((b, mb));
                                started_at_surface = true;
                            }
                        }
                    }
                }
                kept.push((c.clone(), m));
                true
            }
        }
    };
    let (_, failed, stop) =
        pseudo_arclength(cr, start, &direction, &cont, scale, &mut keep, progress)?;
    if let Some(e) = failure {
        return Err(e);
    }
    let mut end = match stop {
        Stop::MaxMembers => FamilyEnd::MemberLimit(opts.continuation.max_members),
        Stop::StepTooSmall { step, error } => FamilyEnd::CorrectionFailed { step, error },
        Stop::TurningPoint { step, angle } => FamilyEnd::TurningPoint { step, angle },
        Stop::Condition => stopped.unwrap_or(FamilyEnd::ReturnedToPlane),
    };
    if !outside {
        // Never left P2's surface.
        return Ok(Grown { members: Vec::new(), end, started_at_surface: false });
    }
    if let (Some(k), Some(bad)) = (surface_hit, failed) {
        // The family ends at the orbit that grazes the surface (+ margin): locate it between
        // the last member outside and the first inside.
        let good = kept.last().map(|(c, _)| c.clone()).unwrap_or_else(|| start.clone());
        let co = scaled_corrector(opts, &scale(&good.u));
        let g = |x: &Correction| -> Result<f64> {
            Ok(member_of(model, fk, x)?.extents.closest[k - 1] - limits[k - 1])
        };
        if let Ok((b, _)) = root_on_chord(cr, &good, &bad, &co, g, 1e-12 * limits[k - 1]) {
            let mb = member_of(model, fk, &b)?;
            if below_surface(&mb, &limits.map(|l| l * (1.0 - 1e-9))).is_none() {
                kept.push((b, mb));
            }
        }
        end = FamilyEnd::Surface {
            primary: k,
            name: model.system.primaries[k - 1],
            limit_km: model.lu_to_km(limits[k - 1]),
        };
    }
    Ok(Grown { members: kept, end, started_at_surface })
}

/// Stability indices reordered so that each index follows one multiplier pair along the
/// family: at each member the assignment closer to the linear extrapolation (in arclength)
/// of the two previous members wins. The first member keeps the decreasing |Re nu| order.
fn order_by_continuity(members: &mut [FamilyMember]) {
    for i in 1..members.len() {
        let prev = members[i - 1].stability;
        let pred = if i >= 2 {
            let (s0, s1, s2) =
                (members[i - 2].arclength, members[i - 1].arclength, members[i].arclength);
            let f = if s1 > s0 { (s2 - s1) / (s1 - s0) } else { 0.0 };
            let pp = members[i - 2].stability;
            [prev[0] + (prev[0] - pp[0]) * f, prev[1] + (prev[1] - pp[1]) * f]
        } else {
            prev
        };
        let [a, b] = members[i].stability;
        let keep = (a - pred[0]).norm() + (b - pred[1]).norm();
        let swap = (b - pred[0]).norm() + (a - pred[1]).norm();
        if swap < keep {
            members[i].stability = [b, a];
        }
    }
}

/// Members with their arclength and the stability indices in continuity order.
fn ordered(
    corr: &[(Correction, FamilyMember)],
    scale: &dyn Fn(&Unknowns) -> Unknowns,
) -> Vec<FamilyMember> {
    let mut members = Vec::with_capacity(corr.len());
    let mut s = 0.0;
    for (i, (c, m)) in corr.iter().enumerate() {
        if i > 0 {
            s += (c.u - corr[i - 1].0.u).component_div(&scale(&c.u)).norm();
        }
        let mut m = m.clone();
        m.arclength = s;
        members.push(m);
    }
    order_by_continuity(&mut members);
    members
}

/// Insert a member wherever a (real) stability index crosses +1 or -1 between neighbours:
/// the orbit with |nu| = 1 - 1e-8, on the stable side of the boundary, by root-finding along
/// the chord. The stability changes of a family (the ends of its stable bands, its
/// bifurcations) are then members themselves, not somewhere between two of them.
fn insert_stability_boundaries(
    model: &Cr3bpModel,
    fk: FamilyKind,
    corr: &mut Vec<(Correction, FamilyMember)>,
    scale: &dyn Fn(&Unknowns) -> Unknowns,
    opts: &FamilyOptions,
) -> Result<()> {
    let members = ordered(corr, scale);
    let margin = 1e-8;
    let mut found: Vec<(usize, Correction, FamilyMember)> = Vec::new();
    for i in 0..members.len().saturating_sub(1) {
        for k in 0..2 {
            let (a, b) = (members[i].stability[k], members[i + 1].stability[k]);
            if a.im.abs() > 1e-12 || b.im.abs() > 1e-12 {
                continue;
            }
            for edge in [1.0, -1.0] {
                let (da, db) = (a.re - edge, b.re - edge);
                if da * db >= 0.0 || da.abs() < 1e-7 || db.abs() < 1e-7 {
                    continue;
                }
                // (nu1 - e)(nu2 - e) = nu1 nu2 - e (nu1 + nu2) + e^2 from the traces alone
                // (spectrum::stability_indices): zero where either index equals e, with no
                // labelling of the two.
                let e = edge * (1.0 - margin);
                let g = |c: &Correction| -> Result<f64> {
                    let m = c.monodromy_by_symmetry()?;
                    let sum = 0.5 * (m.trace() - 2.0);
                    let prod = 0.125 * (4.0 * sum * sum - ((m * m).trace() + 2.0));
                    Ok(prod - e * sum + e * e)
                };
                let co = scaled_corrector(opts, &scale(&corr[i].0.u));
                // A bracket where both indices cross, or the other index moves too, leaves no
                // sign change: that boundary stays between members.
                let tol = 1e-10 * (1.0 + a.re.abs().max(b.re.abs()) + (0.5 * (a + b)).norm());
                let Ok((c, _)) =
                    root_on_chord(&model.dynamics, &corr[i].0, &corr[i + 1].0, &co, g, tol)
                else {
                    continue;
                };
                let m = member_of(model, fk, &c)?;
                found.push((i, c, m));
            }
        }
    }
    // Insert from the back, ordered along each bracket by the chord position (arclength
    // from the bracket's first member).
    found.sort_by(|x, y| {
        let dx = (x.1.u - corr[x.0].0.u).norm();
        let dy = (y.1.u - corr[y.0].0.u).norm();
        y.0.cmp(&x.0).then(dy.total_cmp(&dx))
    });
    for (i, c, m) in found {
        corr.insert(i + 1, (c, m));
    }
    Ok(())
}

/// A Lyapunov family (planar or vertical) grown from its first corrected orbit near L`l` in
/// `direction`, every member kept until a surface or `stop`, its start the libration point.
#[allow(clippy::too_many_arguments)]
fn from_libration_point(
    model: Cr3bpModel,
    fk: FamilyKind,
    l: usize,
    start: Correction,
    direction: Unknowns,
    scale: &dyn Fn(&Unknowns) -> Unknowns,
    stop: &dyn Fn(&Correction) -> Option<FamilyEnd>,
    opts: &FamilyOptions,
    mut progress: impl FnMut(usize, usize),
) -> Result<Family> {
    let total = opts.continuation.max_members;
    let grown = grow(&model, fk, &start, direction, scale, stop, Inside::Ends, opts, &mut |n| {
        progress(n, total)
    })?;
    let first = member_of(&model, fk, &start)?;
    let mut corr = vec![(start, first)];
    corr.extend(grown.members);
    let st = FamilyStart::LibrationPoint { amplitude: corr[0].1.amplitude };
    assemble(model, fk, l, corr, scale, opts, st, grown.end)
}

/// Assemble a family: stability boundaries, arclength, continuity order of the stability
/// indices, at least two members.
#[allow(clippy::too_many_arguments)] // a family's parts
fn assemble(
    model: Cr3bpModel,
    fk: FamilyKind,
    l: usize,
    mut corr: Vec<(Correction, FamilyMember)>,
    scale: &dyn Fn(&Unknowns) -> Unknowns,
    opts: &FamilyOptions,
    start: FamilyStart,
    end: FamilyEnd,
) -> Result<Family> {
    insert_stability_boundaries(&model, fk, &mut corr, scale, opts)?;
    let members = ordered(&corr, scale);
    let corrector = opts.continuation.corrector;
    let label = match fk {
        FamilyKind::Dro => "the DRO family".to_string(),
        _ => format!("the L{l} {} family", fk.name()),
    };
    if members.len() < 2 {
        return Err(Error::invalid(
            "family",
            format!(
                "{label} of {} has {} converged member(s), fewer than 2 (the continuation \
                 ended: {end})",
                model.system.name,
                members.len()
            ),
        ));
    }
    Ok(Family {
        model,
        kind: fk.orbit_kind(),
        family: fk,
        l,
        branch: Branch::North,
        members,
        corrector,
        start,
        end,
    })
}

/// The planar Lyapunov orbit about L`l` with x-amplitude `ax` from the linearisation, as the
/// unknowns at the crossing on P2's side, corrected with x0 fixed.
fn lyapunov_seed(cr: &Cr3bp, l: usize, ax: f64, co: &CorrectorOptions) -> Result<Correction> {
    let u0 = Collinear::new(cr, l)?.linear_lyapunov(ax);
    correct(cr, u0, true, &Constraint::X0(u0[0]), co)
}

/// Where the halo family branches off the planar Lyapunov family about L`l`: the first
/// orbit along that family where c = dzdot(T/2)/dz0 vanishes (then the out-of-plane stability
/// index is 1 + 2 b c = 1, b = dz(T/2)/dzdot0, and (0, 1, 0, 0) joins the null space of the
/// spatial crossing Jacobian). Returns the orbit and the Lyapunov members before it.
fn halo_bifurcation(
    model: &Cr3bpModel,
    l: usize,
    opts: &FamilyOptions,
    progress: &mut dyn FnMut(usize),
) -> Result<(Correction, Vec<Correction>)> {
    let cr = &model.dynamics;
    let p = Collinear::new(cr, l)?;
    let scale = |u: &Unknowns| p.scale(u);
    let co = scaled_corrector(opts, &p.scale(&Unknowns::zeros()));
    let start = lyapunov_seed(cr, l, 0.005 * p.gamma, &co)?;
    let c_of = |c: &Correction| c.half_stm()[(5, 2)];
    let sign0 = c_of(&start).signum();
    let limits = surface_limits(model, opts);
    let mut cont = opts.continuation;
    cont.corrector = co;
    let mut seen: Vec<Correction> = Vec::new();
    let mut surface = false;
    let keep = |c: &Correction| -> bool {
        if c_of(c).signum() != sign0 {
            return false;
        }
        if let Ok(m) = member_of(model, FamilyKind::PlanarLyapunov, c) {
            if below_surface(&m, &limits).is_some() {
                surface = true;
                return false;
            }
        }
        seen.push(c.clone());
        true
    };
    let dir = Unknowns::new(Collinear::toward_p2(l), 0.0, 0.0, 0.0);
    let (_, after, stop) = pseudo_arclength(cr, &start, &dir, &cont, scale, keep, progress)?;
    let why = match (&stop, surface) {
        (Stop::Condition, false) => None,
        (Stop::Condition, true) => Some("reached the surface of a primary".to_string()),
        (Stop::MaxMembers, _) => Some(format!("reached {} members", cont.max_members)),
        (Stop::StepTooSmall { step, error }, _) => {
            Some(format!("failed at step {step:.1e}: {error}"))
        }
        (Stop::TurningPoint { step, angle }, _) => {
            Some(format!("turned by {:.1} deg at step {step:.1e}", angle.to_degrees()))
        }
    };
    let (Some(after), None) = (after, why.clone()) else {
        return Err(Error::invalid(
            "halo family",
            format!(
                "no halo bifurcation on the L{l} planar Lyapunov family of {}: the family {} \
                 before its out-of-plane stability index reached +1",
                model.system.name,
                why.unwrap_or_default()
            ),
        ));
    };
    let before = seen.last().cloned().unwrap_or_else(|| start.clone());
    let co = scaled_corrector(opts, &p.scale(&before.u));
    let (bif, _) = root_on_chord(cr, &before, &after, &co, |c| Ok(c_of(c)), 1e-12)?;
    let mut lyap = vec![start];
    lyap.extend(seen);
    Ok((bif, lyap))
}

impl Family {
    /// Member `i` as an orbit: re-corrected from its state and period (the corrector's
    /// settings of the family), with its monodromy from a full period.
    pub fn orbit(&self, i: usize) -> Result<PeriodicOrbit> {
        let n = self.members.len();
        let m = self
            .members
            .get(i)
            .ok_or_else(|| Error::invalid("family member", format!("{i} out of range 0..{n}")))?;
        let mut o = PeriodicOrbit::correct_guess(self.model, &m.state0, m.period, &self.corrector)?;
        o.kind = self.kind;
        o.family = Some((self.family, self.l));
        if self.family == FamilyKind::VerticalLyapunov {
            o.branch = None;
        }
        Ok(o)
    }

    /// [`Family::orbit`] of each of `indices`, on all cores (each member as it is alone: the
    /// serial results bit for bit), in the order given.
    pub fn orbits(&self, indices: &[usize]) -> Result<Vec<PeriodicOrbit>> {
        crate::astro::interrupt::par_map(indices, |&i| self.orbit(i))?.into_iter().collect()
    }

    /// The halo family about L`l` (1, 2 or 3): started at its bifurcation from the planar
    /// Lyapunov family (located by root-finding where the out-of-plane stability index crosses
    /// +1), switched onto the new branch along the new null direction z0 (a member at
    /// z0 = 0.01 gamma), and continued by pseudo-arclength through the NRHO range to the end of
    /// the family: the surface of a primary (+ margin), the return to the plane, or another
    /// stated end. The first member is the bifurcation orbit itself (planar, z-amplitude 0).
    /// The southern branch is the mirror image z -> -z of the northern.
    pub fn halo(
        model: Cr3bpModel,
        l: usize,
        branch: Branch,
        opts: &FamilyOptions,
        mut progress: impl FnMut(usize, usize),
    ) -> Result<Family> {
        check_l(l)?;
        let cr = model.dynamics;
        let p = Collinear::new(&cr, l)?;
        let scale = |u: &Unknowns| p.scale(u);
        let total = opts.continuation.max_members;
        let (bif, _) = halo_bifurcation(&model, l, opts, &mut |n| progress(n, total))?;
        let s = p.scale(&bif.u);
        let co = scaled_corrector(opts, &s);
        // Branch switch: the spatial crossing Jacobian at the bifurcation has the extra null
        // vector (0, 1, 0, 0); step along it and correct with z0 held.
        let mut first = None;
        let mut last_err = None;
        for h in [0.01, 0.003, 0.03] {
            let z0 = h * p.gamma;
            let guess = bif.u + Unknowns::new(0.0, z0, 0.0, 0.0);
            match correct(&cr, guess, false, &Constraint::Z0(z0), &co) {
                Ok(c) if (c.u - guess).component_div(&s).amax() < 0.5 => {
                    first = Some(c);
                    break;
                }
                Ok(c) => {
                    last_err = Some(Error::invalid(
                        "halo branch switch",
                        format!("the correction at z0 = {z0:e} LU moved to u = {:?}", c.u),
                    ))
                }
                Err(e) => last_err = Some(e),
            }
        }
        let Some(first) = first else {
            return Err(last_err.unwrap_or(Error::invalid("halo branch switch", "no step")));
        };
        let nb = 1;
        let grown = grow(
            &model,
            FamilyKind::Halo,
            &first,
            Unknowns::new(0.0, 1.0, 0.0, 0.0),
            &scale,
            &|c| (c.u[1] <= 0.0).then_some(FamilyEnd::ReturnedToPlane),
            Inside::Ends,
            opts,
            &mut |n| progress(nb + n, total),
        )?;
        let bm = bif.monodromy_by_symmetry()?;
        let start = FamilyStart::Bifurcation {
            from: FamilyKind::PlanarLyapunov,
            period: bif.period(),
            jacobi: cr.jacobi(&bif.state0()),
            index: 0.5 * (bm[(2, 2)] + bm[(5, 5)]),
        };
        let mut corr = vec![
            (bif.clone(), member_of(&model, FamilyKind::Halo, &bif)?),
            (first.clone(), member_of(&model, FamilyKind::Halo, &first)?),
        ];
        corr.extend(grown.members);
        let mut fam = assemble(model, FamilyKind::Halo, l, corr, &scale, opts, start, grown.end)?;
        // The branch is named by the sign of z at the epoch (apolune) crossing.
        let spatial = fam.members.iter().filter(|m| m.state0[2] != 0.0);
        let (n, north) =
            spatial.fold((0, 0), |(n, k), m| (n + 1, k + (m.state0[2] > 0.0) as usize));
        fam.branch = if north * 2 > n { Branch::North } else { Branch::South };
        Ok(if fam.branch == branch { fam } else { fam.mirrored() })
    }

    /// The planar Lyapunov family about L`l` (1, 2 or 3) from the linearisation (x-amplitude
    /// 0.005 gamma), continued until the orbits reach a primary's surface (+ margin) or
    /// another stated end.
    pub fn lyapunov(
        model: Cr3bpModel,
        l: usize,
        opts: &FamilyOptions,
        progress: impl FnMut(usize, usize),
    ) -> Result<Family> {
        check_l(l)?;
        let cr = model.dynamics;
        let p = Collinear::new(&cr, l)?;
        let scale = |u: &Unknowns| p.scale(u);
        let co = scaled_corrector(opts, &p.scale(&Unknowns::zeros()));
        let ax = 0.005 * p.gamma;
        let start = lyapunov_seed(&cr, l, ax, &co)?;
        let toward_p2 = Unknowns::new(Collinear::toward_p2(l), 0.0, 0.0, 0.0);
        let kind = FamilyKind::PlanarLyapunov;
        from_libration_point(model, kind, l, start, toward_p2, &scale, &|_| None, opts, progress)
    }

    /// The vertical Lyapunov (figure-eight) family about L`l` (1, 2 or 3) from the linear
    /// out-of-plane oscillation z = Az cos(sqrt(c2) t) at the point (Az = 0.01 gamma, corrected
    /// with z0 held), continued until a primary's surface, the return to the plane or another
    /// stated end. Epoch at the z > 0 crossing.
    pub fn vertical(
        model: Cr3bpModel,
        l: usize,
        opts: &FamilyOptions,
        progress: impl FnMut(usize, usize),
    ) -> Result<Family> {
        check_l(l)?;
        let cr = model.dynamics;
        let p = Collinear::new(&cr, l)?;
        let th = PI / p.c2.sqrt();
        let scale = |u: &Unknowns| Unknowns::new(p.gamma, p.gamma, p.gamma.max(u[2].abs()), th);
        let co = scaled_corrector(opts, &scale(&Unknowns::zeros()));
        let u0 = p.linear_vertical(0.01 * p.gamma);
        let start = correct(&cr, u0, false, &Constraint::Z0(u0[1]), &co)?;
        let up = Unknowns::new(0.0, 1.0, 0.0, 0.0);
        let returned = |c: &Correction| (c.u[1] <= 0.0).then_some(FamilyEnd::ReturnedToPlane);
        let kind = FamilyKind::VerticalLyapunov;
        from_libration_point(model, kind, l, start, up, &scale, &returned, opts, progress)
    }

    /// The DRO family from a small retrograde circular orbit about P2 (radius 0.1 of the Hill
    /// radius (mu / 3)^(1/3), ydot = sqrt(mu / d) + d at the crossing between L1 and P2),
    /// continued outward in steps relative to the orbit's size (its distance from P2). Members inside P2's surface
    /// (+ margin) are dropped: the family then starts at the orbit that grazes it. It ends
    /// where the crossing between P1 and P2 is 0.7 LU from P2, or at another stated end.
    pub fn dro(
        model: Cr3bpModel,
        opts: &FamilyOptions,
        mut progress: impl FnMut(usize, usize),
    ) -> Result<Family> {
        let cr = model.dynamics;
        let p2x = 1.0 - cr.mu;
        let (x0, ydot) = dro_seed(cr.mu);
        let d = p2x - x0;
        // Steps relative to the orbit's size (the family spans four orders of magnitude in
        // size from its seed); DROs change shape slowly, so a unit of scale is 2.5 sizes.
        let scale = move |u: &Unknowns| -> Unknowns {
            let size = 2.5 * (p2x - u[0]).abs().max(1e-3 * d);
            Unknowns::new(size, size, 2.5 * u[2].abs().max(size), 2.5 * u[3])
        };
        let guess_state = Vec6::new(x0, 0.0, 0.0, 0.0, ydot, 0.0);
        let co0 = opts.continuation.corrector;
        let th = corrector::half_period(&cr, &guess_state, 10.0, &co0.integration)?;
        let u0 = Unknowns::new(x0, 0.0, ydot, th);
        let co = scaled_corrector(opts, &scale(&u0));
        let start = correct(&cr, u0, true, &Constraint::X0(x0), &co)?;
        let limits = surface_limits(&model, opts);
        let m0 = member_of(&model, FamilyKind::Dro, &start)?;
        let inside0 = below_surface(&m0, &limits) == Some(2);
        let total = opts.continuation.max_members;
        let d_max = 0.7;
        let grown = grow(
            &model,
            FamilyKind::Dro,
            &start,
            Unknowns::new(-1.0, 0.0, 0.0, 0.0),
            &scale,
            &|c| {
                (p2x - c.u[0] >= d_max).then(|| {
                    FamilyEnd::SizeLimit(format!(
                        "the crossing between P1 and P2 is {d_max} LU from P2"
                    ))
                })
            },
            if inside0 { Inside::StartsOutside } else { Inside::Ends },
            opts,
            &mut |n| progress(n, total),
        )?;
        let mut corr = Vec::new();
        if !inside0 {
            corr.push((start.clone(), m0));
        }
        corr.extend(grown.members);
        let st = FamilyStart::RetrogradeSeed { radius: d, surface: grown.started_at_surface };
        assemble(model, FamilyKind::Dro, 0, corr, &scale, opts, st, grown.end)
    }

    /// The mirror image z -> -z (the other halo branch).
    pub fn mirrored(&self) -> Family {
        let mut f = self.clone();
        for m in &mut f.members {
            m.u[1] = -m.u[1];
            m.state0[2] = -m.state0[2];
            m.state0[5] = -m.state0[5];
            m.extents = m.extents.mirrored();
        }
        f.branch = match self.branch {
            Branch::North => Branch::South,
            Branch::South => Branch::North,
        };
        f
    }

    /// Whether the members are planar.
    pub fn planar(&self) -> bool {
        !self.family.spatial()
    }

    /// (min, max) of the selector's quantity over the members that have it.
    pub fn range(&self, sel: &Selector) -> Option<(f64, f64)> {
        let vals: Vec<f64> = self.members.iter().filter_map(|m| sel.value(m)).collect();
        if vals.is_empty() {
            return None;
        }
        Some(
            vals.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v))),
        )
    }

    /// A value of the selector's quantity in words, with its units.
    fn describe_value(&self, sel: &Selector, v: f64) -> String {
        let (lu, tu) = (self.model.lu(), self.model.tu());
        match sel {
            Selector::Period(_) => format!("{v:.6} TU ({:.4} d)", v * tu / DAY),
            Selector::Amplitude(_)
            | Selector::Extent { .. }
            | Selector::X0(_)
            | Selector::Z0(_)
            | Selector::PeriluneRadius(_) => format!("{v:.6} LU ({:.1} km)", v * lu),
            Selector::Frequency { .. } => format!("{v} rad/TU"),
            _ => format!("{v}"),
        }
    }

    fn describe_range(&self, sel: &Selector) -> String {
        let what = format!("{} family", self.name());
        match self.range(sel) {
            None => format!("no member of the {what} has a {}", sel.name()),
            Some((a, b)) => match sel {
                Selector::Period(_) => format!(
                    "the {what} spans periods {a:.6} to {b:.6} TU ({:.4} to {:.4} d)",
                    a * self.model.tu() / DAY,
                    b * self.model.tu() / DAY
                ),
                Selector::Amplitude(_) => format!(
                    "the {what} spans amplitudes {a:.6} to {b:.6} LU ({:.1} to {:.1} km)",
                    a * self.model.lu(),
                    b * self.model.lu()
                ),
                _ => format!(
                    "the {what} spans {} {} to {}",
                    sel.name(),
                    self.describe_value(sel, a),
                    self.describe_value(sel, b)
                ),
            },
        }
    }

    /// Kind and label, e.g. "halo L2 north", "dro" (no trailing space for DROs).
    pub fn name(&self) -> String {
        format!("{} {}", self.kind.name(), self.label()).trim_end().to_string()
    }

    /// "L2 north", "L1", "L1 vertical", "" (DRO).
    pub fn label(&self) -> String {
        match (self.family, self.l) {
            (FamilyKind::Dro, _) => String::new(),
            (FamilyKind::Halo, l) => format!("L{l} {}", self.branch.name()),
            (FamilyKind::VerticalLyapunov, l) => format!("L{l} vertical"),
            (FamilyKind::PlanarLyapunov, l) => format!("L{l}"),
        }
    }

    /// Brackets (i, i + 1) of consecutive members between which the selector's quantity
    /// crosses its target continuously (a jump of the quantity is not a crossing).
    pub fn brackets(&self, sel: &Selector) -> Vec<usize> {
        self.matches(sel).iter().map(|m| m.bracket).collect()
    }

    /// Every place along the family where the selector's quantity crosses its target, in
    /// continuation order.
    pub fn matches(&self, sel: &Selector) -> Vec<Match> {
        let target = sel.target();
        let mut out = Vec::new();
        for i in 0..self.members.len().saturating_sub(1) {
            let (ma, mb) = (&self.members[i], &self.members[i + 1]);
            let (Some(a), Some(b)) = (sel.value(ma), sel.value(mb)) else { continue };
            if !sel.continuous(ma, mb) || a == b {
                continue;
            }
            let crosses =
                (a - target) * (b - target) < 0.0 || b == target || (i == 0 && a == target);
            if !crosses {
                continue;
            }
            let f = (target - a) / (b - a);
            let lerp = |x: f64, y: f64| x + f * (y - x);
            out.push(Match {
                bracket: i,
                fraction: f,
                period: lerp(ma.period, mb.period),
                jacobi: lerp(ma.jacobi, mb.jacobi),
                amplitude: lerp(ma.amplitude, mb.amplitude),
            });
        }
        out
    }

    /// The member picked by `sel`, with `near` (a period, TU) choosing among several matches
    /// ([`Family::select_with`] with [`Pick::Near`] of that period, or [`Pick::Unique`]).
    pub fn select(&self, sel: &Selector, near: Option<f64>) -> Result<PeriodicOrbit> {
        let pick = match near {
            Some(t) => Pick::Near(Selector::Period(t)),
            None => Pick::Unique,
        };
        self.select_with(sel, pick)
    }

    fn describe_match(&self, k: usize, m: &Match) -> String {
        format!(
            "[{k}] T = {:.4} d, C = {:.6}, amplitude {:.1} km",
            m.period * self.model.tu() / DAY,
            m.jacobi,
            m.amplitude * self.model.lu()
        )
    }

    /// The member picked by `sel`, interpolated between the bracketing members and
    /// re-corrected (period and Jacobi constant: with that constraint; the other quantities:
    /// regula falsi along the chord between the two members, each point corrected on the
    /// hyperplane normal to the chord). A target met at several places is refused with the
    /// list of matches unless `pick` chooses one; a target outside the family says what the
    /// family's range is.
    pub fn select_with(&self, sel: &Selector, pick: Pick) -> Result<PeriodicOrbit> {
        let all = self.matches(sel);
        let shown = self.describe_value(sel, sel.target());
        if all.is_empty() {
            return Err(Error::invalid(
                "family member",
                format!(
                    "{} = {shown} is outside the family: {}",
                    sel.name(),
                    self.describe_range(sel)
                ),
            ));
        }
        let list = || {
            all.iter()
                .enumerate()
                .map(|(k, m)| self.describe_match(k, m))
                .collect::<Vec<_>>()
                .join("; ")
        };
        let what = format!("{} family", self.name());
        let chosen = match pick {
            Pick::Unique if all.len() == 1 => all[0],
            Pick::Unique => {
                return Err(Error::invalid(
                    "family member",
                    format!(
                        "{} = {shown} matches {} members of the {what}: {}; pick one with near \
                         (another quantity) or index (0..{})",
                        sel.name(),
                        all.len(),
                        list(),
                        all.len() - 1
                    ),
                ))
            }
            Pick::Index(k) => *all.get(k).ok_or_else(|| {
                Error::invalid(
                    "family member",
                    format!(
                        "index {k} is out of range: {} = {shown} has {} match(es) in the {what}: {}",
                        sel.name(),
                        all.len(),
                        list()
                    ),
                )
            })?,
            Pick::Near(q) => {
                let dist = |m: &Match| -> f64 {
                    let (a, b) = (&self.members[m.bracket], &self.members[m.bracket + 1]);
                    match (q.value(a), q.value(b)) {
                        (Some(x), Some(y)) => (x + m.fraction * (y - x) - q.target()).abs(),
                        _ => f64::INFINITY,
                    }
                };
                let mut order: Vec<(f64, Match)> = all.iter().map(|m| (dist(m), *m)).collect();
                order.sort_by(|a, b| a.0.total_cmp(&b.0));
                if !order[0].0.is_finite() {
                    return Err(Error::invalid(
                        "family member",
                        format!("near: no match has a {}: {}", q.name(), list()),
                    ));
                }
                if order.len() > 1 {
                    let scale = q.target().abs().max(1e-12);
                    if (order[1].0 - order[0].0).abs() <= 1e-9 * scale {
                        return Err(Error::invalid(
                            "family member",
                            format!(
                                "near {} = {} does not tell the matches apart (they share it): \
                                 {}; give near in another quantity, or index",
                                q.name(),
                                self.describe_value(&q, q.target()),
                                list()
                            ),
                        ));
                    }
                }
                order[0].1
            }
        };
        let c = self.refine(sel, chosen.bracket)?;
        let mut o = PeriodicOrbit::from_correction(
            self.model,
            self.kind,
            &c,
            self.family.epoch_rule(),
            &self.corrector.integration,
        )?;
        o.family = Some((self.family, self.l));
        if self.family == FamilyKind::VerticalLyapunov {
            o.branch = None;
        }
        Ok(o)
    }

    /// The orbit where the selector's quantity meets its target between members `i` and
    /// `i + 1`.
    fn refine(&self, sel: &Selector, i: usize) -> Result<Correction> {
        let (ma, mb) = (&self.members[i], &self.members[i + 1]);
        let cr = self.model.dynamics;
        let planar = self.planar();
        let target = sel.target();
        let (va, vb) = (sel.value(ma).unwrap_or(f64::NAN), sel.value(mb).unwrap_or(f64::NAN));
        let chord = mb.u - ma.u;
        let at = |s: f64| ma.u + chord * s;
        let s_lin = if vb != va { (target - va) / (vb - va) } else { 0.5 };
        let fixed = match sel {
            Selector::Period(t) => Some(Constraint::Period(*t)),
            Selector::Jacobi(cj) => Some(Constraint::Jacobi(*cj)),
            _ => None,
        };
        if let Some(k) = fixed {
            let c = correct(&cr, at(s_lin), planar, &k, &self.corrector)?;
            return Ok(corrector::polish(&cr, c, &k, &self.corrector));
        }
        let ends = |u: &Unknowns| -> Result<Correction> {
            correct(
                &cr,
                *u,
                planar,
                &Constraint::Hyperplane { point: *u, normal: chord },
                &self.corrector,
            )
        };
        let (ca, cb) = (ends(&ma.u)?, ends(&mb.u)?);
        let fk = self.family;
        let model = self.model;
        let mid = match sel {
            Selector::Stability { index, .. } => {
                let k = (*index).min(1);
                Some(0.5 * (ma.stability[k] + mb.stability[k]))
            }
            _ => None,
        };
        let g = |c: &Correction| -> Result<f64> {
            let mut m = member_of(&model, fk, c)?;
            if let (Some(mid), Selector::Stability { index, .. }) = (mid, sel) {
                // Label the two indices of this orbit by nearness to the bracket's index.
                let [a, b] = m.stability;
                let k = (*index).min(1);
                let own = if (a - mid).norm() <= (b - mid).norm() { a } else { b };
                m.stability[k] = own;
            }
            let v = sel.with_target(target).value(&m).ok_or_else(|| {
                Error::invalid("family member", format!("lost the {} between members", sel.name()))
            })?;
            Ok(v - target)
        };
        let tol = 1e-13 * target.abs().max(1.0);
        let (c, _) = root_on_chord(&cr, &ca, &cb, &self.corrector, g, tol)?;
        let k = Constraint::Hyperplane { point: c.u, normal: chord };
        Ok(corrector::polish(&cr, c, &k, &self.corrector))
    }
}
