//! Maneuver plans in scripts: `modes.plan_impulsive(...)`, `modes.two_burn(...)`,
//! `modes.two_burn_scan(...)` and the `ManeuverPlan` type (B&S Section III.B); the LQR of
//! Section III.C is [`super::lqr`]. The numerics are [`crate::astro::control`].

use super::checks::fmt_num;
use super::convert::{finite, floats, vector, Vector};
use super::errors::{runtime_error, IntoScript, RhaiResult};
use super::finite::{finite_components, near_epoch};
use super::modes::{six, BuiltFor, ModalConstants, Modes};
use super::options::{Options, POINTS};
use super::session::Session;
use crate::astro::control::grid;
use crate::astro::control::impulsive::{plan_impulsive, ImpulsiveOptions, ImpulsiveSolution};
use crate::astro::control::plan::{self, Applied, Cr3bpFrame, Cr3bpNonlinear};
use crate::astro::control::two_burn::{two_burn, two_burn_scan, PairCost, TwoBurn};
use crate::astro::dynamics::cr3bp::Cr3bpModel;
use crate::astro::dynamics::relative::{LvlhTruth, TRUTH_TOLERANCE as TRUTH_TOL};
use crate::astro::integrate::{propagate, Options as IntegrationOptions};
use crate::astro::kepler::chief::KeplerChief;
use crate::astro::{linalg, Vec6};
use crate::export::{self, Units};
use rhai::{Array, Dynamic, Engine, Map, INT};
use std::fmt;
use std::rc::Rc;

/// How a plan was found: the solver's own result, which holds the plan.
#[derive(Clone)]
pub enum Solution {
    /// The fuel-optimal impulsive plan with the optimiser's certificate (B&S Eq. 56-63).
    Impulsive(Rc<ImpulsiveSolution>),
    /// Two burns with the conditioning of their 6x6 system.
    TwoBurn(Rc<TwoBurn>),
}

/// The script type `ManeuverPlan`: a solver's plan and the modes it was planned with (for
/// c(t) -> x(t)).
#[derive(Clone)]
pub struct ManeuverPlan {
    /// The solver's result.
    pub solution: Solution,
    /// The modes of the plan.
    pub modes: Modes,
}

impl ManeuverPlan {
    /// The plan.
    pub fn plan(&self) -> &plan::ManeuverPlan {
        match &self.solution {
            Solution::Impulsive(s) => &s.plan,
            Solution::TwoBurn(t) => &t.plan,
        }
    }

    /// The optimiser's certificate, or an error naming `what` for other plans.
    fn certificate(&self, what: &str) -> RhaiResult<&ImpulsiveSolution> {
        match &self.solution {
            Solution::Impulsive(s) => Ok(s),
            _ => Err(runtime_error(format!("`{what}` exists only for plans from plan_impulsive"))),
        }
    }

    fn two_burn(&self) -> Option<&TwoBurn> {
        match &self.solution {
            Solution::TwoBurn(t) => Some(t),
            _ => None,
        }
    }
}

impl ManeuverPlan {
    /// The units of the plan's modes (km, s, km/s or LU, TU, LU/TU).
    pub fn units(&self) -> Units {
        Units::of_length(self.modes.length_unit)
    }

    /// Refuse to fly this plan about the Keplerian `chief` unless its modes were built for it.
    fn require_kepler(&self, chief: &KeplerChief) -> RhaiResult<()> {
        match &self.modes.built_for {
            Some(b) if b.is_kepler(chief) => Ok(()),
            Some(BuiltFor::Kepler(mine)) => Err(runtime_error(format!(
                "this plan was made with the modes of another chief ({}); the given chief is \
                 {}: plan again with `chief.modes()` of the chief you fly",
                chief_line(mine),
                chief_line(chief)
            ))),
            Some(BuiltFor::Orbit(_)) | None => Err(runtime_error(format!(
                "this plan was made with {} ({}), not about a Keplerian chief: apply it with \
                 apply(plan, system, target, #{{...}})",
                self.modes.label, self.modes.length_unit
            ))),
        }
    }

    /// Refuse to fly this plan in the CR3BP `system` about `target` unless the plan's modes
    /// are CR3BP modes whose period the target's orbit has in this system (the one-period
    /// closure of the target within [`TARGET_CLOSURE`] of its state's size).
    fn require_cr3bp(&self, system: &Cr3bpModel, target: &Vec6) -> RhaiResult<()> {
        if matches!(self.modes.built_for, Some(BuiltFor::Kepler(_)))
            || self.modes.length_unit != "LU"
        {
            return Err(runtime_error(format!(
                "this plan was made with {} about a Keplerian chief: apply it with \
                 apply(plan, chief, #{{...}})",
                self.modes.label
            )));
        }
        if let Some(BuiltFor::Orbit(orbit)) = &self.modes.built_for {
            if orbit.model.mu() != system.mu() {
                return Err(runtime_error(format!(
                    "this plan was made about an orbit of the {} system (mu = {}); it cannot \
                     be flown in the {} system (mu = {})",
                    orbit.model.system.name,
                    fmt_num(orbit.model.mu()),
                    system.system.name,
                    fmt_num(system.mu())
                )));
            }
        }
        let period = self.modes.inner.period();
        let opts = IntegrationOptions::default();
        let end = propagate(system, 0.0, *target, period, &opts).script()?;
        let closure = (end.final_state() - target).norm() / target.norm().max(1e-300);
        if closure.is_nan() || closure > TARGET_CLOSURE {
            return Err(runtime_error(format!(
                "the target does not close after the plan's period T = {} TU in the {} system \
                 (relative closure {closure:.1e} > {TARGET_CLOSURE:e}): this plan was made for \
                 another orbit or system",
                fmt_num(period),
                system.system.name
            )));
        }
        Ok(())
    }
}

/// Largest relative one-period closure of the target state of a CR3BP `apply`: periodic
/// orbits close to ~1e-10 (the corrector's tolerance times the largest Floquet multiplier);
/// another orbit or system misses by orders of magnitude more.
pub const TARGET_CLOSURE: f64 = 1e-6;

fn chief_line(c: &KeplerChief) -> String {
    format!(
        "a = {} km, e = {}, i = {} deg, f0 = {} deg about {}",
        fmt_num(c.elements.a),
        fmt_num(c.elements.e),
        fmt_num(c.elements.i.to_degrees()),
        fmt_num(c.elements.f.to_degrees()),
        c.body.name
    )
}

impl fmt::Display for ManeuverPlan {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let u = self.units();
        write!(f, "{}", self.plan().table(u.time, u.speed))?;
        match &self.solution {
            Solution::Impulsive(c) => write!(
                f,
                "\n  J primal {:.9e}, dual {:.9e} (gap {:.1e}); {} active of {} candidate times; \
                 Eq. 63 residual {:.1e}; clarabel {} ({} iterations, {} solve(s))",
                c.cost_primal,
                c.cost_dual,
                c.gap,
                c.active.len(),
                c.times.len(),
                c.eq63_residual,
                c.status,
                c.iterations,
                c.rounds
            ),
            Solution::TwoBurn(t) => {
                let [d1, d2] = t.sensitivity;
                write!(f, "\n  condition number of [B_c(t1) B_c(t2)]: {:.3e}", t.condition)?;
                write!(f, "; d(total)/dt1 = {d1:.3e}, d(total)/dt2 = {d2:.3e}")
            }
        }
    }
}

fn vec_of<const N: usize>(x: &nalgebra::SVector<f64, N>) -> Dynamic {
    Dynamic::from(Vector::from(x))
}

/// Candidate times from `#{ from, to, points }` (100 points) or `#{ times: [...] }`.
fn candidates(o: &Options) -> RhaiResult<Vec<f64>> {
    if let Some(times) = o.numbers_opt("times")? {
        if o.has("from") || o.has("to") || o.has("points") {
            return Err(runtime_error("give either `times` or `from`/`to`/`points`, not both"));
        }
        super::limits::at_most("times", times.len(), super::limits::MAX_CANDIDATES, "times")?;
        return Ok(times);
    }
    let (from, to) = (o.number("from")?, o.number("to")?);
    if !(to - from).is_finite() {
        return Err(runtime_error(format!(
            "the span to - from of from = {} and to = {} overflows",
            fmt_num(from),
            fmt_num(to)
        )));
    }
    grid(from, to, o.count("points", 100, POINTS)?).script()
}

/// Candidate times of `modes`, each within [`super::finite::MAX_PERIODS`] periods of the epoch.
fn modes_candidates(m: &Modes, o: &Options) -> RhaiResult<Vec<f64>> {
    let times = candidates(o)?;
    for &t in &times {
        near_epoch(t, "candidate time", m.inner.epoch(), m.inner.period(), m.time_unit)?;
    }
    Ok(times)
}

/// Times from an array / Vec of numbers or `#{ from, to, points }`.
fn times_arg(value: &Dynamic) -> RhaiResult<Vec<f64>> {
    if let Some(map) = value.clone().try_cast::<Map>() {
        return candidates(&Options::within(&map, "times", &["from", "to", "points"])?);
    }
    let times: Vec<f64> = vector(value, "times")?.iter().copied().collect();
    finite_components(&times, "times")?;
    Ok(times)
}

fn burns_array(p: &plan::ManeuverPlan) -> Array {
    p.burns
        .iter()
        .map(|b| {
            let mut m = Map::new();
            m.insert("t".into(), Dynamic::from_float(b.t));
            m.insert("dv".into(), vec_of(&b.dv));
            m.insert("dv_norm".into(), Dynamic::from_float(b.dv.norm()));
            Dynamic::from(m)
        })
        .collect()
}

fn applied_map(a: &Applied) -> Map {
    let mut m = Map::new();
    m.insert("times".into(), Dynamic::from(floats(a.linear.iter().map(|s| s.t))));
    m.insert(
        "linear".into(),
        Dynamic::from(a.linear.iter().map(|s| vec_of(&s.x)).collect::<Array>()),
    );
    m.insert(
        "nonlinear".into(),
        Dynamic::from(a.nonlinear.iter().map(|s| vec_of(&s.x)).collect::<Array>()),
    );
    m.insert("residual".into(), vec_of(&a.residual));
    m.insert("position_residual".into(), Dynamic::from_float(a.residual.fixed_rows::<3>(0).norm()));
    m.insert("velocity_residual".into(), Dynamic::from_float(a.residual.fixed_rows::<3>(3).norm()));
    m.insert("max_position_error".into(), Dynamic::from_float(a.max_position_error));
    m
}

/// The nonlinear LVLH truth about `chief` over [from, to], in which plans are applied.
fn kepler_truth(
    chief: &KeplerChief,
    from: f64,
    to: f64,
) -> RhaiResult<LvlhTruth<crate::astro::dynamics::gravity::Gravity>> {
    let opts = IntegrationOptions::with_tol(TRUTH_TOL, TRUTH_TOL);
    let x0 = chief.state_at(from).script()?;
    LvlhTruth::new(chief.gravity, x0, from, to, opts).script()
}

/// `#{ from, to, points }` of `apply`, defaulting to [epoch, last burn + one period], 400.
fn apply_span(p: &ManeuverPlan, map: &Map, extra: &[&str]) -> RhaiResult<(f64, f64, Vec<f64>)> {
    let mut known = vec!["from", "to", "points"];
    known.extend_from_slice(extra);
    let o = Options::new(map, &known)?;
    let m = &p.modes.inner;
    let unit = p.modes.time_unit;
    let from = o.number_or("from", m.epoch())?;
    let from = near_epoch(from, "option `from`", m.epoch(), m.period(), unit)?;
    let last = p.plan().burns.last().map_or(from, |b| b.t);
    let to = o.number_or("to", last + m.period())?;
    let to = near_epoch(to, "option `to`", m.epoch(), m.period(), unit)?;
    let times = grid(from, to, o.count("points", 400, POINTS)?).script()?;
    Ok((from, to, times))
}

fn pair_map(p: &PairCost) -> Dynamic {
    let mut b = Map::new();
    b.insert("t1".into(), Dynamic::from_float(p.t1));
    b.insert("t2".into(), Dynamic::from_float(p.t2));
    b.insert("total_dv".into(), Dynamic::from_float(p.total_dv));
    b.insert("condition".into(), Dynamic::from_float(p.condition));
    Dynamic::from(b)
}

const IMPULSIVE_KEYS: &[&str] = &[
    "from",
    "to",
    "points",
    "times",
    "max_dv",
    "merge",
    "merge_angle",
    "merge_tol",
    "active_tol",
    "working_set",
];

const PLAN_IMPULSIVE_DOC: &str = "\
B&S Eq. 56-63: the fuel-optimal impulsive plan (SOCP, clarabel) from c0 to c_target.
Options: `from`, `to`, `points` (default 100) or `times: [...]` (candidate burn times); \
`max_dv` (per-burn cap);
`merge` (merge burns split across neighbouring grid points, default false), `merge_angle` \
(rad, default 5 deg),
`merge_tol` (1e-3), `active_tol` (1e-4), `working_set` (default true; exact).";

const TWO_BURN_DOC: &str = "Two burns at t1 < t2 from c0 to c_target \
([B_c(t1) B_c(t2)] dv = dc*); `condition` and a warning near singular geometry.";

const TWO_BURN_SCAN_DOC: &str = "Two-burn cost of every pair of times of \
`#{ from, to, points }` or `#{ times }`: #{ best: #{ t1, t2, total_dv, condition }, t1, t2, \
total_dv, condition, singular } (arrays over the pairs that can be solved; `singular` lists \
the pairs #{ t1, t2 } whose system is singular, left out of the arrays; best is () when every \
pair is singular).";

const APPLY_KEPLER_DOC: &str = "\
Apply the burns from x(from) = Psi(from) c0 in the linear model and in nonlinear two-body (or \
J2, as the chief) dynamics.
Options: from (default the epoch), to (default last burn + one period), points (400). Returns \
#{ times, linear, nonlinear, residual (final nonlinear - linear), position_residual, \
velocity_residual, max_position_error }.";

const APPLY_ALL_DOC: &str = "\
Apply the same burns to many deputies, on all cores (`--threads`): each of `deputies` is an \
LVLH state at `from` (a Vec) or modal constants, flown from there as `apply` flies c0. Options \
as `apply`. Returns an array of `apply`'s maps, one per deputy, in order (the same numbers as \
one `apply` each).";

const APPLY_CR3BP_DOC: &str = "\
Apply the burns in the nonlinear CR3BP about a target whose rotating-frame state at `from` is \
`target`.
Options: from (default the epoch), to, points (as for Kepler chiefs), frame (\"rotating\" \
default, or \"lvlh\": the modes' relative-state frame).";

const TO_CSV_DOC: &str = "Write the burns as CSV into the output folder; returns the path. \
Header t_s,dv_x_km_s,dv_y_km_s,dv_z_km_s,dv_km_s,dc1_km..dc6_km (t_tu, .._lu_tu, .._lu for a \
CR3BP plan), one row per burn, numbers at full precision; the rest is in the JSON form.";

const TO_JSON_DOC: &str = "Write the plan as JSON (burns, constants, total, warnings, and the \
optimiser's certificate) into the output folder.";

/// Register the plan functions and types.
pub fn register(engine: &mut Engine, session: &Rc<Session>) {
    engine.register_type_with_name::<ManeuverPlan>("ManeuverPlan");

    reg!(
        engine,
        "plan_impulsive",
        [
            "modes: Modes",
            "c0: ModalConstants|Vec",
            "c_target: ModalConstants|Vec",
            "options: Map",
            "ManeuverPlan"
        ],
        PLAN_IMPULSIVE_DOC,
        |m: &mut Modes, c0: Dynamic, c1: Dynamic, map: Map| {
            let o = Options::new(&map, IMPULSIVE_KEYS)?;
            let mut opts = ImpulsiveOptions::on(modes_candidates(m, &o)?);
            opts.max_dv = o.number_opt("max_dv")?.or(opts.max_dv);
            opts.merge = o.bool_or("merge", opts.merge)?;
            opts.merge_angle = o.number_or("merge_angle", opts.merge_angle)?;
            opts.merge_tol = o.number_or("merge_tol", opts.merge_tol)?;
            opts.active_tol = o.number_or("active_tol", opts.active_tol)?;
            opts.working_set = o.bool_or("working_set", opts.working_set)?;
            let (c0, c1) = (six(&c0, "c0")?, six(&c1, "c_target")?);
            let sol = plan_impulsive(m.inner.as_ref(), &c0, &c1, &opts).script()?;
            Ok(ManeuverPlan { solution: Solution::Impulsive(Rc::new(sol)), modes: m.clone() })
        }
    );
    reg!(
        engine,
        "two_burn",
        [
            "modes: Modes",
            "c0: ModalConstants|Vec",
            "c_target: ModalConstants|Vec",
            "t1: float",
            "t2: float",
            "ManeuverPlan"
        ],
        TWO_BURN_DOC,
        |m: &mut Modes, c0: Dynamic, c1: Dynamic, t1: Dynamic, t2: Dynamic| {
            let (c0, c1) = (six(&c0, "c0")?, six(&c1, "c_target")?);
            let (t1, t2) = (m.time(&t1, "t1")?, m.time(&t2, "t2")?);
            let tb = two_burn(m.inner.as_ref(), &c0, &c1, t1, t2).script()?;
            Ok(ManeuverPlan { solution: Solution::TwoBurn(Rc::new(tb)), modes: m.clone() })
        }
    );
    reg!(
        engine,
        "two_burn_scan",
        [
            "modes: Modes",
            "c0: ModalConstants|Vec",
            "c_target: ModalConstants|Vec",
            "options: Map",
            "map"
        ],
        TWO_BURN_SCAN_DOC,
        |m: &mut Modes, c0: Dynamic, c1: Dynamic, map: Map| {
            let o = Options::new(&map, &["from", "to", "points", "times"])?;
            let times = modes_candidates(m, &o)?;
            super::limits::scan_pairs(times.len())?;
            let (c0, c1) = (six(&c0, "c0")?, six(&c1, "c_target")?);
            let (all, best) = two_burn_scan(m.inner.as_ref(), &c0, &c1, &times).script()?;
            // Singular pairs carry no cost: listed apart so every number returned is finite.
            let (pairs, singular): (Vec<PairCost>, Vec<PairCost>) =
                all.into_iter().partition(|p| p.total_dv.is_finite() && p.condition.is_finite());
            let column = |f: fn(&PairCost) -> f64| Dynamic::from(floats(pairs.iter().map(f)));
            let mut out = Map::new();
            out.insert("best".into(), best.as_ref().map_or(Dynamic::UNIT, pair_map));
            out.insert("t1".into(), column(|p| p.t1));
            out.insert("t2".into(), column(|p| p.t2));
            out.insert("total_dv".into(), column(|p| p.total_dv));
            out.insert("condition".into(), column(|p| p.condition));
            let singular: Array = singular
                .iter()
                .map(|p| {
                    let mut b = Map::new();
                    b.insert("t1".into(), Dynamic::from_float(p.t1));
                    b.insert("t2".into(), Dynamic::from_float(p.t2));
                    Dynamic::from(b)
                })
                .collect();
            out.insert("singular".into(), Dynamic::from(singular));
            Ok(out)
        }
    );
    register_plan(engine, session);
}

/// The getters and methods of `ManeuverPlan`.
fn register_plan(engine: &mut Engine, session: &Rc<Session>) {
    macro_rules! plan_getter {
        ($prop:literal, $ret:literal, $doc:literal, |$p:ident| $body:expr) => {
            getter!(engine, "ManeuverPlan", $prop, $ret, $doc, |$p: &mut ManeuverPlan| $body);
        };
    }
    plan_getter!(
        "burns",
        "array",
        "The burns: array of #{ t, dv (Vec, modes' frame), dv_norm }.",
        |p| { Ok(burns_array(p.plan())) }
    );
    plan_getter!("total_dv", "float", "Sum of the burn magnitudes (km/s, or LU/TU).", |p| {
        Ok(p.plan().total_dv())
    });
    plan_getter!(
        "total_dv_mps",
        "float",
        "Sum of the burn magnitudes in m/s (Keplerian plans; a CR3BP plan needs its system: \
        total_dv_mps(plan, system)).",
        |p| {
            if p.units() != Units::KEPLER {
                return Err(runtime_error(
                    "a CR3BP plan's dv is in LU/TU: use total_dv_mps(plan, system)",
                ));
            }
            Ok(p.plan().total_dv() * 1000.0)
        }
    );
    plan_getter!("count", "int", "Number of burns.", |p| Ok(p.plan().count() as INT));
    plan_getter!(
        "warnings",
        "array",
        "What the solver noticed (inexact status, near-singular geometry, merges).",
        |p| Ok(p.plan().warnings.iter().map(|w| Dynamic::from(w.clone())).collect::<Array>())
    );
    plan_getter!("c0", "ModalConstants", "Constants before the burns.", |p| {
        Ok(p.modes.wrap(p.plan().c0))
    });
    plan_getter!("c_target", "ModalConstants", "The requested constants.", |p| {
        Ok(p.modes.wrap(p.plan().c_target))
    });
    plan_getter!("c_final", "ModalConstants", "Constants after all burns (linear model).", |p| {
        Ok(p.modes.wrap(p.plan().final_constants()))
    });
    plan_getter!("target_error", "float", "|c_final - c_target| / |c_target - c0|.", |p| {
        Ok(p.plan().target_error())
    });
    plan_getter!(
        "condition",
        "float",
        "Condition number of a two-burn solve (NaN for other plans).",
        |p| Ok(p.two_burn().map_or(f64::NAN, |t| t.condition))
    );
    plan_getter!(
        "sensitivity",
        "array",
        "Two-burn plans: [d(total)/dt1, d(total)/dt2] (empty for other plans).",
        |p| Ok(p.two_burn().map_or_else(Array::new, |t| floats(t.sensitivity)))
    );
    plan_getter!(
        "cost_primal",
        "float",
        "Primal optimum sum |dv| on the candidate grid (Eq. 57).",
        |p| { Ok(p.certificate("cost_primal")?.cost_primal) }
    );
    plan_getter!(
        "cost_dual",
        "float",
        "Dual optimum eta^T dc* (Eq. 61; with a cap, minus the cap term).",
        |p| Ok(p.certificate("cost_dual")?.cost_dual)
    );
    plan_getter!("gap", "float", "|primal - dual| / primal.", |p| Ok(p.certificate("gap")?.gap));
    plan_getter!("eta", "Vec", "The dual vector eta of Eq. 61.", |p| {
        Ok(Vector::from(&p.certificate("eta")?.eta))
    });
    plan_getter!("candidate_times", "array", "The candidate burn times.", |p| {
        Ok(floats(p.certificate("candidate_times")?.times.iter().copied()))
    });
    plan_getter!(
        "switching",
        "array",
        "|B_c(t)^T eta| at each candidate time (1 where burns are optimal).",
        |p| Ok(floats(p.certificate("switching")?.switching.iter().copied()))
    );
    plan_getter!(
        "active_times",
        "array",
        "Candidate times where |B_c^T eta| = 1 (within active_tol).",
        |p| {
            let c = p.certificate("active_times")?;
            Ok(floats(c.active.iter().map(|&j| c.times[j])))
        }
    );
    plan_getter!(
        "eq63_residual",
        "float",
        "Relative residual of Eq. 63 on the active times.",
        |p| { Ok(p.certificate("eq63_residual")?.eq63_residual) }
    );
    plan_getter!(
        "eq63_magnitudes",
        "array",
        "The burn magnitudes solving Eq. 63 on the active times.",
        |p| Ok(floats(p.certificate("eq63_magnitudes")?.eq63_magnitudes.iter().copied()))
    );
    plan_getter!("status", "string", "Clarabel's status.", |p| {
        Ok(p.certificate("status")?.status.clone())
    });
    plan_getter!(
        "grid_total_dv",
        "float",
        "Total of the plan on the grid, before any merge.",
        |p| { Ok(p.certificate("grid_total_dv")?.grid_plan.total_dv()) }
    );
    reg!(
        engine,
        "constants_at",
        ["plan: ManeuverPlan", "t: float", "ModalConstants"],
        "c(t): piecewise constant, a burn at t_j counted from t_j on (Eq. 56).",
        |p: &mut ManeuverPlan, t: Dynamic| Ok(p
            .modes
            .wrap(p.plan().constants_at(finite(&t, "t")?)))
    );
    reg!(
        engine,
        "history",
        ["plan: ManeuverPlan", "times: array|Map", "array"],
        "c(t) on times (an array, or #{ from, to, points }): array of ModalConstants.",
        |p: &mut ManeuverPlan, times: Dynamic| {
            let history = p.plan().history(&times_arg(&times)?);
            Ok(history.into_iter().map(|(_, c)| Dynamic::from(p.modes.wrap(c))).collect::<Array>())
        }
    );
    reg!(
        engine,
        "states",
        ["plan: ManeuverPlan", "times: array|Map", "array"],
        "The controlled trajectory of the linear model x(t) = Psi(t) c(t) on times: array of Vec.",
        |p: &mut ManeuverPlan, times: Dynamic| {
            let xs = p.plan().linear(p.modes.inner.as_ref(), &times_arg(&times)?).script()?;
            Ok(xs.iter().map(|s| vec_of(&s.x)).collect::<Array>())
        }
    );
    reg!(
        engine,
        "apply",
        ["plan: ManeuverPlan", "chief: Kepler", "options: Map", "map"],
        APPLY_KEPLER_DOC,
        |p: &mut ManeuverPlan, chief: KeplerChief, map: Map| {
            p.require_kepler(&chief)?;
            let (from, to, times) = apply_span(p, &map, &[])?;
            let model = kepler_truth(&chief, from, to)?;
            let applied =
                p.plan().apply(p.modes.inner.as_ref(), &model, from, to, &times).script()?;
            Ok(applied_map(&applied))
        }
    );
    reg!(
        engine,
        "apply_all",
        ["plan: ManeuverPlan", "chief: Kepler", "deputies: array", "options: Map", "array"],
        APPLY_ALL_DOC,
        |p: &mut ManeuverPlan, chief: KeplerChief, deputies: Array, map: Map| {
            p.require_kepler(&chief)?;
            let (from, to, times) = apply_span(p, &map, &[])?;
            let modes = p.modes.inner.as_ref();
            let psi_from = modes.psi(from).script()?;
            let starts = deputies
                .iter()
                .enumerate()
                .map(|(i, d)| {
                    let what = format!("deputies[{i}]");
                    match d.clone().try_cast::<ModalConstants>() {
                        Some(c) => Ok(c.c),
                        None => {
                            let x = six(d, &what)?;
                            linalg::solve(&psi_from, &x, "Psi(from)").script()
                        }
                    }
                })
                .collect::<RhaiResult<Vec<Vec6>>>()?;
            let model = kepler_truth(&chief, from, to)?;
            let applied = p.plan().apply_many(modes, &model, &starts, from, to, &times).script()?;
            Ok(applied.iter().map(|a| Dynamic::from(applied_map(a))).collect::<Array>())
        }
    );
    reg!(
        engine,
        "apply",
        ["plan: ManeuverPlan", "system: Cr3bp", "target: Vec", "options: Map", "map"],
        APPLY_CR3BP_DOC,
        |p: &mut ManeuverPlan, system: Cr3bpModel, target: Dynamic, map: Map| {
            let (from, to, times) = apply_span(p, &map, &["frame"])?;
            let o = Options::new(&map, &["from", "to", "points", "frame"])?;
            let frame = match o.string_or("frame", "rotating")?.as_str() {
                "rotating" => Cr3bpFrame::Rotating,
                "lvlh" | "LVLH" => Cr3bpFrame::Lvlh,
                other => {
                    let why = format!("frame \"{other}\" must be \"rotating\" or \"lvlh\"");
                    return Err(runtime_error(why));
                }
            };
            let target0 = six(&target, "target")?;
            p.require_cr3bp(&system, &target0)?;
            let opts = IntegrationOptions::with_tol(TRUTH_TOL, TRUTH_TOL);
            let model =
                Cr3bpNonlinear::new(system.mu(), target0, from, to, frame, opts).script()?;
            let modes = p.modes.inner.as_ref();
            Ok(applied_map(&p.plan().apply(modes, &model, from, to, &times).script()?))
        }
    );
    reg!(
        engine,
        "total_dv_mps",
        ["plan: ManeuverPlan", "system: Cr3bp", "float"],
        "Sum of the burn magnitudes in m/s of a CR3BP plan (LU/TU times the system's velocity \
        unit).",
        |p: &mut ManeuverPlan, system: Cr3bpModel| {
            if p.units() != Units::CR3BP {
                return Err(runtime_error("a Keplerian plan is in km/s: use plan.total_dv_mps"));
            }
            Ok(p.plan().total_dv() * system.vu() * 1000.0)
        }
    );
    for (csv_name, json_name) in [("to_csv", "to_json"), ("write_csv", "write_json")] {
        register_plan_files(engine, session, csv_name, json_name);
    }
    reg!(
        engine,
        to_string,
        ["plan: ManeuverPlan", "string"],
        "The burns as a table.",
        |p: &mut ManeuverPlan| { Ok(p.to_string()) }
    );
}

/// The plan as JSON: [`export::plan_json`] and the optimiser's certificate or the two-burn
/// condition.
fn plan_json(p: &ManeuverPlan) -> serde_json::Value {
    let mut json = export::plan_json(p.plan(), &p.units());
    if let Solution::Impulsive(c) = &p.solution {
        let active: Vec<f64> = c.active.iter().map(|&j| c.times[j]).collect();
        json["certificate"] = serde_json::json!({
            "cost_primal": c.cost_primal, "cost_dual": c.cost_dual, "gap": c.gap,
            "eta": c.eta.iter().copied().collect::<Vec<f64>>(),
            "active_times": active,
            "eq63_residual": c.eq63_residual, "status": c.status,
            "iterations": c.iterations,
        });
    }
    if let Some(t) = p.two_burn() {
        json["condition"] = serde_json::json!(t.condition);
    }
    json
}

/// `plan.to_csv(file)` / `plan.to_json(file)` and their `write_` names (one body each).
fn register_plan_files(
    engine: &mut Engine,
    session: &Rc<Session>,
    csv_name: &'static str,
    json_name: &'static str,
) {
    let s = session.clone();
    rhai::FuncRegistration::new(csv_name)
        .with_params_info(["plan: ManeuverPlan", "file: string", "string"])
        .with_comments(crate::script::doc_comments(TO_CSV_DOC))
        .register_into_engine(engine, move |p: &mut ManeuverPlan, file: &str| {
            crate::script::errors::guard(csv_name, || {
                s.write_output(file, "csv", export::plan_csv(p.plan(), &p.units()).as_bytes())
            })
        });
    let s = session.clone();
    rhai::FuncRegistration::new(json_name)
        .with_params_info(["plan: ManeuverPlan", "file: string", "string"])
        .with_comments(crate::script::doc_comments(TO_JSON_DOC))
        .register_into_engine(engine, move |p: &mut ManeuverPlan, file: &str| {
            crate::script::errors::guard(json_name, || {
                let text = serde_json::to_string_pretty(&plan_json(p))
                    .map_err(|e| runtime_error(e.to_string()))?;
                s.write_output(file, "json", text.as_bytes())
            })
        });
}
