//! E&B single shooting in elements (Eq. 52-57): `g.shoot(#{...})` on a `Geometric` and the
//! `Transfer` type it returns. Nondimensional (LU, TU) as the rest of the CR3BP surface;
//! printing converts to m/s.

use super::convert::{finite, floats, Vector};
use super::elements::{elements_arg, Geometric};
use super::errors::{runtime_error, IntoScript, RhaiResult};
use super::finite::near_epoch;
use super::options::{count, Options, POINTS};
use super::session::Session;
use crate::astro::control::shooting::{self, JacobianMethod, Quantity, ShootingProblem};
use crate::astro::dynamics::cr3bp::Cr3bpModel;
use crate::astro::elements::geometric::Nonsingular;
use crate::astro::integrate::Options as IntegrationOptions;
use rhai::{Array, Dynamic, Engine, Map, INT};
use std::rc::Rc;

/// The script type `Transfer`: a converged two-impulse transfer.
#[derive(Debug, Clone)]
pub struct Transfer {
    /// The transfer.
    pub tr: Rc<shooting::Transfer>,
    /// Units of the system.
    pub model: Cr3bpModel,
}

const SHOOT_KEYS: [&str; 11] = [
    "t0",
    "tof",
    "from",
    "free",
    "guess",
    "constraints",
    "tol",
    "max_iter",
    "jacobian",
    "fd_step",
    "rtol",
];

fn shoot(g: &Geometric, opts: &Map) -> RhaiResult<Transfer> {
    let o = Options::new(opts, &SHOOT_KEYS)?;
    let period = g.ge.period();
    let t0 = near_epoch(o.number_or("t0", 0.0)?, "option `t0`", 0.0, period, "TU")?;
    let tof = o.number("tof")?;
    near_epoch(t0 + tof, "arrival t0 + tof", 0.0, period, "TU")?;
    let from = match o.get("from") {
        Some(v) => elements_arg(v, "option `from`")?,
        None => Nonsingular::default(),
    };
    let free: Vec<Quantity> = match o.get("free") {
        Some(v) => v
            .clone()
            .try_cast::<Array>()
            .ok_or_else(|| runtime_error("`free` must be an array of names"))?
            .iter()
            .map(|n| {
                let s = n.clone().into_string().map_err(|t| {
                    runtime_error(format!("free variable names are strings, got {t}"))
                })?;
                Quantity::parse(&s).script()
            })
            .collect::<RhaiResult<_>>()?,
        None => {
            return Err(runtime_error(
                "missing option `free` (e.g. [\"hdot\", \"epsdot\", \"thetadot\"])",
            ))
        }
    };
    let guess = o.numbers_opt("guess")?.unwrap_or_else(|| vec![0.0; free.len()]);
    let constraints: Vec<(Quantity, f64)> = match o.get("constraints") {
        Some(v) => {
            let m = v.clone().try_cast::<Map>().ok_or_else(|| {
                runtime_error("`constraints` must be a map #{ h: 0.0, eps: ..., epsdot: 0.0 }")
            })?;
            m.iter()
                .map(|(k, v)| {
                    let (q, x) =
                        (Quantity::parse(k).script()?, finite(v, &format!("constraint {k}"))?);
                    if q == Quantity::Eps && x < 0.0 {
                        return Err(runtime_error(format!("constraint eps = {x} is a size: >= 0")));
                    }
                    Ok((q, x))
                })
                .collect::<RhaiResult<_>>()?
        }
        None => return Err(runtime_error("missing option `constraints` (arrival values)")),
    };
    // Defaults are the core's (ShootingProblem::new, JacobianMethod::default,
    // integrate::Options::default); an option replaces one of them.
    let mut p = ShootingProblem::new(t0, tof, from, free, guess, constraints);
    p.tolerance = o.number_or("tol", p.tolerance)?;
    p.max_iterations = o.count("max_iter", p.max_iterations, 0..=1000)?;
    if let Some(rtol) = o.number_opt("rtol")? {
        p.integration = IntegrationOptions { rtol, atol: rtol, ..p.integration };
    }
    let fd_step = o.number_opt("fd_step")?;
    if let Some(h) = fd_step.filter(|h| !(*h > 0.0 && *h < 1.0)) {
        return Err(runtime_error(format!("option `fd_step` = {h} is a relative step in (0, 1)")));
    }
    p.jacobian = match (o.string_opt("jacobian")?.as_deref(), p.jacobian) {
        (
            None | Some("fd" | "finite-difference"),
            JacobianMethod::FiniteDifference { relative_step },
        ) => JacobianMethod::FiniteDifference { relative_step: fd_step.unwrap_or(relative_step) },
        (Some("fd" | "finite-difference"), JacobianMethod::Stm) => {
            let relative_step =
                fd_step.ok_or_else(|| runtime_error("jacobian \"fd\" needs `fd_step`"))?;
            JacobianMethod::FiniteDifference { relative_step }
        }
        (Some("stm" | "analytic"), _) => JacobianMethod::Stm,
        (None, default) => default,
        (Some(other), _) => {
            return Err(runtime_error(format!(
                "jacobian \"{other}\": use \"fd\" (forward differences) or \"stm\""
            )))
        }
    };
    let tr = shooting::shoot(&g.ge, &p).script()?;
    Ok(Transfer { tr: Rc::new(tr), model: g.model })
}

fn describe_transfer(t: &Transfer) -> String {
    let mps = t.model.vu() * 1000.0;
    let burns: Vec<String> =
        t.tr.plan
            .burns
            .iter()
            .map(|b| format!("{:.4} m/s at t = {:.6} TU", b.dv.norm() * mps, b.t))
            .collect();
    format!(
        "Transfer: {} = {:.4} m/s total, {} Newton iterations, |F| = {:.2e}",
        burns.join(" + "),
        t.tr.total_dv * mps,
        t.tr.iterations,
        t.tr.history.last().map_or(f64::NAN, |h| h.norm)
    )
}

/// Register `g.shoot` and the `Transfer` type.
pub fn register(engine: &mut Engine, _session: &Rc<Session>) {
    engine.register_type_with_name::<Transfer>("Transfer");
    reg!(
        engine,
        "shoot",
        ["g: Geometric", "options: map", "Transfer"],
        "Two-impulse single shooting in elements (E&B Eq. 52-57): #{ t0 (0), tof, from: \
        departure elements (default: the target), free: [\"hdot\", \"epsdot\", \"thetadot\"] or \
        [\"hdot\", \"alphadot\", \"betadot\"], guess: [..], constraints: #{ h: 0, eps: .., \
        epsdot: 0 } at arrival, tol (1e-11), max_iter (25), jacobian: \"fd\" | \"stm\", fd_step \
        (1e-6), rtol (1e-12) }. The second burn puts the chaser on first-order quasi-periodic \
        motion (zero element rates). Non-convergence is an error with the iteration history.",
        |g: &mut Geometric, opts: Map| shoot(g, &opts)
    );
    getter!(
        engine,
        "Transfer",
        "burns",
        "array",
        "The two impulses, as in a ManeuverPlan: [#{ t (TU), dv: Vec (LVLH, LU/TU), dv_norm \
        (LU/TU), dv_mps (m/s), dc: change of the non-singular elements }].",
        |t: &mut Transfer| {
            let mps = t.model.vu() * 1000.0;
            Ok(t.tr
                .plan
                .burns
                .iter()
                .map(|b| {
                    let mut m = Map::new();
                    m.insert("t".into(), Dynamic::from_float(b.t));
                    m.insert("dv".into(), Dynamic::from(Vector::from(&b.dv)));
                    m.insert("dv_norm".into(), Dynamic::from_float(b.dv.norm()));
                    m.insert("dv_mps".into(), Dynamic::from_float(b.dv.norm() * mps));
                    m.insert("dc".into(), Dynamic::from(Vector::from(&b.dc)));
                    Dynamic::from_map(m)
                })
                .collect::<Array>())
        }
    );
    getter!(
        engine,
        "Transfer",
        "total_dv",
        "float",
        "Sum of the burn magnitudes, LU/TU.",
        |t: &mut Transfer| { Ok(t.tr.total_dv) }
    );
    getter!(
        engine,
        "Transfer",
        "total_dv_mps",
        "float",
        "Sum of the burn magnitudes, m/s.",
        |t: &mut Transfer| { Ok(t.tr.total_dv * t.model.vu() * 1000.0) }
    );
    getter!(
        engine,
        "Transfer",
        "iterations",
        "int",
        "Newton updates applied.",
        |t: &mut Transfer| { Ok(t.tr.iterations as INT) }
    );
    getter!(
        engine,
        "Transfer",
        "history",
        "array",
        "Every iterate: [#{ free: [..], constraints: [..], norm }], the guess first.",
        |t: &mut Transfer| {
            Ok(t.tr
                .history
                .iter()
                .map(|h| {
                    let mut m = Map::new();
                    m.insert("free".into(), Dynamic::from_array(floats(h.free.iter().copied())));
                    m.insert(
                        "constraints".into(),
                        Dynamic::from_array(floats(h.constraints.iter().copied())),
                    );
                    m.insert("norm".into(), Dynamic::from_float(h.norm));
                    Dynamic::from_map(m)
                })
                .collect::<Array>())
        }
    );
    getter!(
        engine,
        "Transfer",
        "free",
        "array",
        "The converged free variables.",
        |t: &mut Transfer| { Ok(floats(t.tr.free.iter().copied())) }
    );
    getter!(
        engine,
        "Transfer",
        "departure_state",
        "Vec",
        "LVLH state after the first burn.",
        |t: &mut Transfer| { Ok(Vector::from(&t.tr.departure_state)) }
    );
    getter!(
        engine,
        "Transfer",
        "arrival_state",
        "Vec",
        "LVLH state at arrival, before the second burn.",
        |t: &mut Transfer| { Ok(Vector::from(&t.tr.arrival_state)) }
    );
    getter!(
        engine,
        "Transfer",
        "final_state",
        "Vec",
        "LVLH state after the second burn.",
        |t: &mut Transfer| { Ok(Vector::from(&t.tr.final_state)) }
    );
    getter!(engine, "Transfer", "t0", "float", "Departure time, TU.", |t: &mut Transfer| {
        Ok(t.tr.plan.burns[0].t)
    });
    getter!(engine, "Transfer", "t1", "float", "Arrival time, TU.", |t: &mut Transfer| {
        Ok(t.tr.plan.burns[t.tr.plan.burns.len() - 1].t)
    });
    reg!(
        engine,
        "trajectory",
        ["transfer: Transfer", "points: int", "array"],
        "LVLH relative states at `points` evenly spaced times of the transfer arc.",
        |t: &mut Transfer, points: Dynamic| {
            let points = count(&points, "points", POINTS)?;
            let sol = &t.tr.trajectory;
            let (t0, t1) = (sol.solution.t0(), sol.solution.t1());
            (0..points)
                .map(|k| {
                    let tk = t0 + (t1 - t0) * k as f64 / (points - 1) as f64;
                    sol.relative_at(tk).script().map(|q| Dynamic::from(Vector::from(&q)))
                })
                .collect::<RhaiResult<Array>>()
        }
    );
    reg!(
        engine,
        to_string,
        ["transfer: Transfer", "string"],
        "Readable summary.",
        |t: &mut Transfer| { Ok(describe_transfer(t)) }
    );
}
