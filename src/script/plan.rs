//! Maneuver plans in scripts: `modes.plan_impulsive(...)`, `modes.two_burn(...)`,
//! `modes.two_burn_scan(...)`, `modes.lqr(...)`, and the `ManeuverPlan` / `LqrResult` types
//! (B&S Section III.B-C). The numerics are [`crate::astro::control`].

use super::convert::{floats, number, vector, Matrix, Vector};
use super::errors::{runtime_error, IntoScript, RhaiResult};
use super::kepler::KeplerChief;
use super::modes::{six, Modes};
use super::options::{Options, POINTS};
use super::session::Session;
use crate::astro::control::grid;
use crate::astro::control::impulsive::{plan_impulsive, ImpulsiveOptions, ImpulsiveSolution};
use crate::astro::control::lqr::{lqr, LqrSolution, LqrWeights};
use crate::astro::control::plan::{
    Applied, Cr3bpFrame, Cr3bpNonlinear, LvlhNonlinear, ManeuverPlan,
};
use crate::astro::control::two_burn::{two_burn, two_burn_scan};
use crate::astro::dynamics::cr3bp::Cr3bpModel;
use crate::astro::dynamics::j2::J2Gravity;
use crate::astro::dynamics::twobody::TwoBody;
use crate::astro::elements::oe_diff::TRUTH_TOL;
use crate::astro::integrate::Options as IntegrationOptions;
use crate::astro::{Mat3, Mat6, Vec3, Vec6};
use rhai::{Array, Dynamic, Engine, Map, INT};
use std::fmt;
use std::rc::Rc;

/// The script type `ManeuverPlan`.
#[derive(Clone)]
pub struct PlanScript {
    /// The plan.
    pub plan: ManeuverPlan,
    /// The modes it was planned with (for c(t) -> x(t)).
    pub modes: Modes,
    /// The optimiser's certificate (impulsive plans only).
    pub certificate: Option<Rc<ImpulsiveSolution>>,
    /// Condition number of a two-burn solve.
    pub condition: Option<f64>,
    /// d(total)/dt1, d(total)/dt2 of a two-burn solve.
    pub sensitivity: Option<[f64; 2]>,
}

impl fmt::Display for PlanScript {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.plan)?;
        if let Some(c) = &self.certificate {
            write!(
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
            )?;
        }
        if let Some(k) = self.condition {
            write!(f, "\n  condition number of [B_c(t1) B_c(t2)]: {k:.3e}")?;
        }
        if let Some([d1, d2]) = self.sensitivity {
            write!(f, "; d(total)/dt1 = {d1:.3e}, d(total)/dt2 = {d2:.3e}")?;
        }
        Ok(())
    }
}

/// The script type `LqrResult`.
#[derive(Clone)]
pub struct LqrScript {
    sol: Rc<LqrSolution>,
    modes: Modes,
    c_ref: Vec6,
}

impl fmt::Display for LqrScript {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let s = &self.sol;
        write!(
            f,
            "LqrResult: cost {:.6e} = {:.6e} terminal + {:.6e} state + {:.6e} control \
             (Riccati prediction {:.6e}); |dc| {:.3e} -> {:.3e}; int |u| dt = {:.6e}",
            s.total_cost(),
            s.terminal_cost,
            s.state_cost,
            s.control_cost,
            s.predicted_cost,
            s.dc.first().map_or(0.0, |d| d.norm()),
            s.dc.last().map_or(0.0, |d| d.norm()),
            s.delta_v
        )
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
        return Ok(times);
    }
    grid(o.number("from")?, o.number("to")?, o.count("points", 100, POINTS)?).script()
}

/// Times from an array / Vec of numbers or `#{ from, to, points }`.
fn times_arg(value: &Dynamic) -> RhaiResult<Vec<f64>> {
    if let Some(map) = value.clone().try_cast::<Map>() {
        return candidates(&Options::within(&map, "times", &["from", "to", "points"])?);
    }
    Ok(vector(value, "times")?.iter().copied().collect())
}

fn mat6_weight(value: &Dynamic, what: &str) -> RhaiResult<Mat6> {
    if let Ok(x) = number(value, what) {
        return Ok(Mat6::identity() * x);
    }
    if let Some(m) = value.clone().try_cast::<Matrix>() {
        if m.0.shape() == (6, 6) {
            return Ok(Mat6::from_fn(|i, j| m.0[(i, j)]));
        }
        return Err(runtime_error(format!("{what} must be 6x6")));
    }
    let d = six(value, what)?;
    Ok(Mat6::from_diagonal(&d))
}

fn mat3_weight(value: &Dynamic, what: &str) -> RhaiResult<Mat3> {
    if let Ok(x) = number(value, what) {
        return Ok(Mat3::identity() * x);
    }
    if let Some(m) = value.clone().try_cast::<Matrix>() {
        if m.0.shape() == (3, 3) {
            return Ok(Mat3::from_fn(|i, j| m.0[(i, j)]));
        }
        return Err(runtime_error(format!("{what} must be 3x3")));
    }
    let d = vector(value, what)?;
    if d.len() != 3 {
        return Err(runtime_error(format!("{what}: a diagonal needs 3 numbers")));
    }
    Ok(Mat3::from_diagonal(&Vec3::new(d[0], d[1], d[2])))
}

fn burns_array(plan: &ManeuverPlan) -> Array {
    plan.burns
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

/// `#{ from, to, points }` of `apply`, defaulting to [epoch, last burn + one period], 400.
fn apply_span(p: &PlanScript, map: &Map, extra: &[&str]) -> RhaiResult<(f64, f64, Vec<f64>)> {
    let mut known = vec!["from", "to", "points"];
    known.extend_from_slice(extra);
    let o = Options::new(map, &known)?;
    let m = &p.modes.inner;
    let from = o.number_or("from", m.epoch())?;
    let last = p.plan.burns.last().map_or(from, |b| b.t);
    let to = o.number_or("to", last + m.period())?;
    let times = grid(from, to, o.count("points", 400, POINTS)?).script()?;
    Ok((from, to, times))
}

/// Register the plan functions and types.
pub fn register(engine: &mut Engine, session: &Rc<Session>) {
    engine.register_type_with_name::<PlanScript>("ManeuverPlan");
    engine.register_type_with_name::<LqrScript>("LqrResult");

    reg!(engine, "plan_impulsive", ["modes: Modes", "c0: ModalConstants|Vec", "c_target: ModalConstants|Vec", "options: Map", "ManeuverPlan"],
        "B&S Eq. 56-63: the fuel-optimal impulsive plan (SOCP, clarabel) from c0 to c_target.
/// Options: `from`, `to`, `points` (default 100) or `times: [...]` (candidate burn times); `max_dv` (per-burn cap);
/// `merge` (merge burns split across neighbouring grid points, default false), `merge_angle` (rad, default 5 deg),
/// `merge_tol` (1e-3), `active_tol` (1e-4), `working_set` (default true; exact).",
        |m: &mut Modes, c0: Dynamic, c1: Dynamic, map: Map| {
            let o = Options::new(&map, &["from", "to", "points", "times", "max_dv", "merge", "merge_angle", "merge_tol", "active_tol", "working_set"])?;
            let mut opts = ImpulsiveOptions::on(candidates(&o)?);
            opts.max_dv = o.number_opt("max_dv")?.or(opts.max_dv);
            opts.merge = o.bool_or("merge", opts.merge)?;
            opts.merge_angle = o.number_or("merge_angle", opts.merge_angle)?;
            opts.merge_tol = o.number_or("merge_tol", opts.merge_tol)?;
            opts.active_tol = o.number_or("active_tol", opts.active_tol)?;
            opts.working_set = o.bool_or("working_set", opts.working_set)?;
            let c0 = six(&c0, "c0")?;
            let c1 = six(&c1, "c_target")?;
            let sol = plan_impulsive(m.inner.as_ref(), &c0, &c1, &opts).script()?;
            Ok(PlanScript { plan: sol.plan.clone(), modes: m.clone(), certificate: Some(Rc::new(sol)), condition: None, sensitivity: None })
        });
    reg!(engine, "two_burn", ["modes: Modes", "c0: ModalConstants|Vec", "c_target: ModalConstants|Vec", "t1: float", "t2: float", "ManeuverPlan"],
        "Two burns at t1 < t2 from c0 to c_target ([B_c(t1) B_c(t2)] dv = dc*); `condition` and a warning near singular geometry.",
        |m: &mut Modes, c0: Dynamic, c1: Dynamic, t1: Dynamic, t2: Dynamic| {
            let c0 = six(&c0, "c0")?;
            let c1 = six(&c1, "c_target")?;
            let tb = two_burn(m.inner.as_ref(), &c0, &c1, number(&t1, "t1")?, number(&t2, "t2")?).script()?;
            Ok(PlanScript { plan: tb.plan, modes: m.clone(), certificate: None, condition: Some(tb.condition), sensitivity: Some(tb.sensitivity) })
        });
    reg!(engine, "two_burn_scan", ["modes: Modes", "c0: ModalConstants|Vec", "c_target: ModalConstants|Vec", "options: Map", "map"],
        "Two-burn cost of every pair of times of `#{ from, to, points }` or `#{ times }`: #{ best: #{ t1, t2, total_dv, condition }, t1, t2, total_dv, condition } (arrays over the pairs; NaN where singular).",
        |m: &mut Modes, c0: Dynamic, c1: Dynamic, map: Map| {
            let o = Options::new(&map, &["from", "to", "points", "times"])?;
            let times = candidates(&o)?;
            let c0 = six(&c0, "c0")?;
            let c1 = six(&c1, "c_target")?;
            let (pairs, best) = two_burn_scan(m.inner.as_ref(), &c0, &c1, &times).script()?;
            let mut out = Map::new();
            let pair_map = |p: &crate::astro::control::two_burn::PairCost| {
                let mut b = Map::new();
                b.insert("t1".into(), Dynamic::from_float(p.t1));
                b.insert("t2".into(), Dynamic::from_float(p.t2));
                b.insert("total_dv".into(), Dynamic::from_float(p.total_dv));
                b.insert("condition".into(), Dynamic::from_float(p.condition));
                Dynamic::from(b)
            };
            out.insert("best".into(), best.as_ref().map_or(Dynamic::UNIT, pair_map));
            out.insert("t1".into(), Dynamic::from(floats(pairs.iter().map(|p| p.t1))));
            out.insert("t2".into(), Dynamic::from(floats(pairs.iter().map(|p| p.t2))));
            out.insert("total_dv".into(), Dynamic::from(floats(pairs.iter().map(|p| p.total_dv))));
            out.insert("condition".into(), Dynamic::from(floats(pairs.iter().map(|p| p.condition))));
            Ok(out)
        });
    reg!(engine, "lqr", ["modes: Modes", "c0: ModalConstants|Vec", "c_ref: ModalConstants|Vec", "options: Map", "LqrResult"],
        "B&S Eq. 52-55: LQR in c-space tracking the natural reference c_ref from c0 over [from, to].
/// Options: `from`, `to` (required), `q`, `s` (number = multiple of I, 6 numbers = diagonal, or a 6x6 Mat; default q 0, s 0),
/// `r` (number, 3 numbers or 3x3 Mat; required), `samples` (default 401).",
        |m: &mut Modes, c0: Dynamic, c1: Dynamic, map: Map| {
            let o = Options::new(&map, &["from", "to", "q", "r", "s", "samples"])?;
            let q = o.get("q").map_or(Ok(Mat6::zeros()), |v| mat6_weight(v, "q"))?;
            let s = o.get("s").map_or(Ok(Mat6::zeros()), |v| mat6_weight(v, "s"))?;
            let r = mat3_weight(o.require("r", "(control weight)")?, "r")?;
            let samples = o.count("samples", 401, POINTS)?;
            let c0 = six(&c0, "c0")?;
            let c1 = six(&c1, "c_ref")?;
            let sol = lqr(m.inner.as_ref(), &c0, &c1, o.number("from")?, o.number("to")?, &LqrWeights { q, r, s }, samples).script()?;
            Ok(LqrScript { sol: Rc::new(sol), modes: m.clone(), c_ref: c1 })
        });

    // ManeuverPlan.
    getter!(
        engine,
        "ManeuverPlan",
        "burns",
        "array",
        "The burns: array of #{ t, dv (Vec, modes' frame), dv_norm }.",
        |p: &mut PlanScript| { Ok(burns_array(&p.plan)) }
    );
    getter!(
        engine,
        "ManeuverPlan",
        "total_dv",
        "float",
        "Sum of the burn magnitudes (km/s, or LU/TU).",
        |p: &mut PlanScript| { Ok(p.plan.total_dv()) }
    );
    getter!(engine, "ManeuverPlan", "count", "int", "Number of burns.", |p: &mut PlanScript| {
        Ok(p.plan.count() as INT)
    });
    getter!(
        engine,
        "ManeuverPlan",
        "warnings",
        "array",
        "What the solver noticed (inexact status, near-singular geometry, merges).",
        |p: &mut PlanScript| {
            Ok(p.plan.warnings.iter().map(|w| Dynamic::from(w.clone())).collect::<Array>())
        }
    );
    getter!(
        engine,
        "ManeuverPlan",
        "c0",
        "ModalConstants",
        "Constants before the burns.",
        |p: &mut PlanScript| { Ok(p.modes.wrap(p.plan.c0)) }
    );
    getter!(
        engine,
        "ManeuverPlan",
        "c_target",
        "ModalConstants",
        "The requested constants.",
        |p: &mut PlanScript| { Ok(p.modes.wrap(p.plan.c_target)) }
    );
    getter!(
        engine,
        "ManeuverPlan",
        "c_final",
        "ModalConstants",
        "Constants after all burns (linear model).",
        |p: &mut PlanScript| { Ok(p.modes.wrap(p.plan.final_constants())) }
    );
    getter!(
        engine,
        "ManeuverPlan",
        "target_error",
        "float",
        "|c_final - c_target| / |c_target - c0|.",
        |p: &mut PlanScript| { Ok(p.plan.target_error()) }
    );
    getter!(
        engine,
        "ManeuverPlan",
        "condition",
        "float",
        "Condition number of a two-burn solve (NaN for other plans).",
        |p: &mut PlanScript| { Ok(p.condition.unwrap_or(f64::NAN)) }
    );
    getter!(
        engine,
        "ManeuverPlan",
        "sensitivity",
        "array",
        "Two-burn plans: [d(total)/dt1, d(total)/dt2] (empty for other plans).",
        |p: &mut PlanScript| { Ok(p.sensitivity.map_or_else(Array::new, floats)) }
    );
    let cert = |p: &PlanScript, what: &str| -> RhaiResult<Rc<ImpulsiveSolution>> {
        p.certificate.clone().ok_or_else(|| {
            runtime_error(format!("`{what}` exists only for plans from plan_impulsive"))
        })
    };
    getter!(
        engine,
        "ManeuverPlan",
        "cost_primal",
        "float",
        "Primal optimum sum |dv| on the candidate grid (Eq. 57).",
        |p: &mut PlanScript| { Ok(cert(p, "cost_primal")?.cost_primal) }
    );
    getter!(
        engine,
        "ManeuverPlan",
        "cost_dual",
        "float",
        "Dual optimum eta^T dc* (Eq. 61; with a cap, minus the cap term).",
        |p: &mut PlanScript| { Ok(cert(p, "cost_dual")?.cost_dual) }
    );
    getter!(
        engine,
        "ManeuverPlan",
        "gap",
        "float",
        "|primal - dual| / primal.",
        |p: &mut PlanScript| { Ok(cert(p, "gap")?.gap) }
    );
    getter!(
        engine,
        "ManeuverPlan",
        "eta",
        "Vec",
        "The dual vector eta of Eq. 61.",
        |p: &mut PlanScript| { Ok(Vector::from(&cert(p, "eta")?.eta)) }
    );
    getter!(
        engine,
        "ManeuverPlan",
        "candidate_times",
        "array",
        "The candidate burn times.",
        |p: &mut PlanScript| { Ok(floats(cert(p, "candidate_times")?.times.iter().copied())) }
    );
    getter!(
        engine,
        "ManeuverPlan",
        "switching",
        "array",
        "|B_c(t)^T eta| at each candidate time (1 where burns are optimal).",
        |p: &mut PlanScript| { Ok(floats(cert(p, "switching")?.switching.iter().copied())) }
    );
    getter!(
        engine,
        "ManeuverPlan",
        "active_times",
        "array",
        "Candidate times where |B_c^T eta| = 1 (within active_tol).",
        |p: &mut PlanScript| {
            let c = cert(p, "active_times")?;
            Ok(floats(c.active.iter().map(|&j| c.times[j])))
        }
    );
    getter!(
        engine,
        "ManeuverPlan",
        "eq63_residual",
        "float",
        "Relative residual of Eq. 63 on the active times.",
        |p: &mut PlanScript| { Ok(cert(p, "eq63_residual")?.eq63_residual) }
    );
    getter!(
        engine,
        "ManeuverPlan",
        "eq63_magnitudes",
        "array",
        "The burn magnitudes solving Eq. 63 on the active times.",
        |p: &mut PlanScript| {
            Ok(floats(cert(p, "eq63_magnitudes")?.eq63_magnitudes.iter().copied()))
        }
    );
    getter!(
        engine,
        "ManeuverPlan",
        "status",
        "string",
        "Clarabel's status.",
        |p: &mut PlanScript| { Ok(cert(p, "status")?.status.clone()) }
    );
    getter!(
        engine,
        "ManeuverPlan",
        "grid_total_dv",
        "float",
        "Total of the plan on the grid, before any merge.",
        |p: &mut PlanScript| { Ok(cert(p, "grid_total_dv")?.grid_plan.total_dv()) }
    );
    reg!(
        engine,
        "constants_at",
        ["plan: ManeuverPlan", "t: float", "ModalConstants"],
        "c(t): piecewise constant, a burn at t_j counted from t_j on (Eq. 56).",
        |p: &mut PlanScript, t: Dynamic| {
            Ok(p.modes.wrap(p.plan.constants_at(number(&t, "t")?)))
        }
    );
    reg!(
        engine,
        "history",
        ["plan: ManeuverPlan", "times: array|Map", "array"],
        "c(t) on times (an array, or #{ from, to, points }): array of ModalConstants.",
        |p: &mut PlanScript, times: Dynamic| {
            let ts = times_arg(&times)?;
            Ok(p.plan
                .history(&ts)
                .into_iter()
                .map(|(_, c)| Dynamic::from(p.modes.wrap(c)))
                .collect::<Array>())
        }
    );
    reg!(
        engine,
        "states",
        ["plan: ManeuverPlan", "times: array|Map", "array"],
        "The controlled trajectory of the linear model x(t) = Psi(t) c(t) on times: array of Vec.",
        |p: &mut PlanScript, times: Dynamic| {
            let ts = times_arg(&times)?;
            let xs = p.plan.linear(p.modes.inner.as_ref(), &ts).script()?;
            Ok(xs.iter().map(|s| vec_of(&s.x)).collect::<Array>())
        }
    );
    reg!(engine, "apply", ["plan: ManeuverPlan", "chief: Kepler", "options: Map", "map"],
        "Apply the burns from x(from) = Psi(from) c0 in the linear model and in nonlinear two-body (or J2, as the chief) dynamics.
/// Options: from (default the epoch), to (default last burn + one period), points (400). Returns #{ times, linear, nonlinear, residual (final nonlinear - linear), position_residual, velocity_residual, max_position_error }.",
        |p: &mut PlanScript, chief: KeplerChief, map: Map| {
            let (from, to, times) = apply_span(p, &map, &[])?;
            let opts = IntegrationOptions::with_tol(TRUTH_TOL, TRUTH_TOL);
            let x0 = chief.state_at(from).script()?;
            let modes = p.modes.inner.as_ref();
            let applied = if chief.j2 {
                let model = LvlhNonlinear::new(J2Gravity::of_body(&chief.body), x0, from, to, opts).script()?;
                p.plan.apply(modes, &model, from, to, &times)
            } else {
                let model = LvlhNonlinear::new(TwoBody::new(chief.body.mu), x0, from, to, opts).script()?;
                p.plan.apply(modes, &model, from, to, &times)
            }
            .script()?;
            Ok(applied_map(&applied))
        });
    reg!(engine, "apply", ["plan: ManeuverPlan", "system: Cr3bp", "target: Vec", "options: Map", "map"],
        "Apply the burns in the nonlinear CR3BP about a target whose rotating-frame state at `from` is `target`.
/// Options: from (default the epoch), to, points (as for Kepler chiefs), frame (\"rotating\" default, or \"lvlh\": the modes' relative-state frame).",
        |p: &mut PlanScript, system: Cr3bpModel, target: Dynamic, map: Map| {
            let (from, to, times) = apply_span(p, &map, &["frame"])?;
            let o = Options::new(&map, &["from", "to", "points", "frame"])?;
            let frame = match o.string_or("frame", "rotating")?.as_str() {
                "rotating" => Cr3bpFrame::Rotating,
                "lvlh" | "LVLH" => Cr3bpFrame::Lvlh,
                other => return Err(runtime_error(format!("frame \"{other}\" must be \"rotating\" or \"lvlh\""))),
            };
            let target0 = six(&target, "target")?;
            let model = Cr3bpNonlinear::new(system.mu(), target0, from, to, frame, IntegrationOptions::with_tol(TRUTH_TOL, TRUTH_TOL)).script()?;
            let applied = p.plan.apply(p.modes.inner.as_ref(), &model, from, to, &times).script()?;
            Ok(applied_map(&applied))
        });
    reg!(engine, "to_csv", ["plan: ManeuverPlan", "file: string", "string"],
        "Write the burns as CSV (t, dv_x, dv_y, dv_z, dv, dc1..dc6) into the output folder; returns the path.",
        session, |p: &mut PlanScript, file: &str| { session.write_output(file, "csv", p.plan.to_csv().as_bytes()) });
    reg!(engine, "to_json", ["plan: ManeuverPlan", "file: string", "string"],
        "Write the plan as JSON (burns, constants, total, warnings, and the optimiser's certificate) into the output folder.",
        session, |p: &mut PlanScript, file: &str| {
            let mut json = p.plan.to_json();
            if let Some(c) = &p.certificate {
                json["certificate"] = serde_json::json!({
                    "cost_primal": c.cost_primal, "cost_dual": c.cost_dual, "gap": c.gap,
                    "eta": c.eta.iter().copied().collect::<Vec<f64>>(),
                    "active_times": c.active.iter().map(|&j| c.times[j]).collect::<Vec<f64>>(),
                    "eq63_residual": c.eq63_residual, "status": c.status, "iterations": c.iterations,
                });
            }
            if let Some(k) = p.condition {
                json["condition"] = serde_json::json!(k);
            }
            let text = serde_json::to_string_pretty(&json).map_err(|e| runtime_error(e.to_string()))?;
            session.write_output(file, "json", text.as_bytes())
        });
    reg!(
        engine,
        "to_string",
        ["plan: ManeuverPlan", "string"],
        "The burns as a table.",
        |p: &mut PlanScript| { Ok(p.to_string()) }
    );
    reg!(
        engine,
        "to_debug",
        ["plan: ManeuverPlan", "string"],
        "The burns as a table.",
        |p: &mut PlanScript| { Ok(p.to_string()) }
    );

    // LqrResult.
    getter!(engine, "LqrResult", "times", "array", "Sample times.", |l: &mut LqrScript| {
        Ok(floats(l.sol.times.iter().copied()))
    });
    getter!(
        engine,
        "LqrResult",
        "dc",
        "array",
        "dc(t) = c(t) - c_ref on the samples: array of ModalConstants.",
        |l: &mut LqrScript| {
            Ok(l.sol.dc.iter().map(|d| Dynamic::from(l.modes.wrap(*d))).collect::<Array>())
        }
    );
    getter!(
        engine,
        "LqrResult",
        "u",
        "array",
        "Control acceleration on the samples: array of Vec.",
        |l: &mut LqrScript| { Ok(l.sol.u.iter().map(vec_of).collect::<Array>()) }
    );
    getter!(
        engine,
        "LqrResult",
        "terminal_cost",
        "float",
        "1/2 dc(tf)^T S dc(tf).",
        |l: &mut LqrScript| { Ok(l.sol.terminal_cost) }
    );
    getter!(
        engine,
        "LqrResult",
        "state_cost",
        "float",
        "1/2 int dc^T Q dc dt.",
        |l: &mut LqrScript| { Ok(l.sol.state_cost) }
    );
    getter!(
        engine,
        "LqrResult",
        "control_cost",
        "float",
        "1/2 int u^T R u dt.",
        |l: &mut LqrScript| { Ok(l.sol.control_cost) }
    );
    getter!(
        engine,
        "LqrResult",
        "total_cost",
        "float",
        "The simulated cost (Eq. 53).",
        |l: &mut LqrScript| { Ok(l.sol.total_cost()) }
    );
    getter!(
        engine,
        "LqrResult",
        "predicted_cost",
        "float",
        "1/2 dc0^T K(t0) dc0 from the Riccati solution.",
        |l: &mut LqrScript| { Ok(l.sol.predicted_cost) }
    );
    getter!(engine, "LqrResult", "delta_v", "float", "int |u| dt.", |l: &mut LqrScript| {
        Ok(l.sol.delta_v)
    });
    getter!(
        engine,
        "LqrResult",
        "k0",
        "Mat",
        "The Riccati solution K(t0).",
        |l: &mut LqrScript| { Ok(Matrix::from(&l.sol.k0)) }
    );
    reg!(
        engine,
        "gain",
        ["lqr: LqrResult", "t: float", "Mat"],
        "K(t) of the backward Riccati solution (Eq. 55).",
        |l: &mut LqrScript, t: Dynamic| {
            Ok(Matrix::from(&l.sol.gain_at(number(&t, "t")?).script()?))
        }
    );
    reg!(
        engine,
        "states",
        ["lqr: LqrResult", "array"],
        "The controlled x(t) = Psi(t) (c_ref + dc(t)) on the samples.",
        |l: &mut LqrScript| {
            l.sol
                .times
                .iter()
                .zip(&l.sol.dc)
                .map(|(&t, d)| Ok(vec_of(&(l.modes.inner.psi(t).script()? * (l.c_ref + d)))))
                .collect::<RhaiResult<Array>>()
        }
    );
    reg!(
        engine,
        "reference",
        ["lqr: LqrResult", "array"],
        "The natural reference x_r(t) = Psi(t) c_ref on the samples.",
        |l: &mut LqrScript| {
            l.sol
                .times
                .iter()
                .map(|&t| Ok(vec_of(&(l.modes.inner.psi(t).script()? * l.c_ref))))
                .collect::<RhaiResult<Array>>()
        }
    );
    reg!(
        engine,
        "to_string",
        ["lqr: LqrResult", "string"],
        "Cost breakdown.",
        |l: &mut LqrScript| { Ok(l.to_string()) }
    );
    reg!(
        engine,
        "to_debug",
        ["lqr: LqrResult", "string"],
        "Cost breakdown.",
        |l: &mut LqrScript| { Ok(l.to_string()) }
    );
}
