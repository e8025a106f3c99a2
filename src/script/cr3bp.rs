//! `cr3bp(name)`: a circular restricted three-body system (nondimensional: LU, TU) with its
//! libration points, propagation and Jacobi constant. The script type `Cr3bp` is the core's
//! `Cr3bpModel`, registered as it is.

use super::convert::{finite, Vector};
use super::errors::{runtime_error, IntoScript, RhaiResult};
use super::finite::{finite_state, time};
use super::options::{count, Options, POINTS};
use super::periodic::SYNODIC_PERIOD_TU;
use super::session::Session;
use crate::astro::constants::{CR3BP_SYSTEMS, DAY};
use crate::astro::dynamics::cr3bp::Cr3bpModel;
use crate::astro::integrate::{self, Options as IntegrationOptions};
use rhai::{Array, Dynamic, Engine, Map, INT};
use std::rc::Rc;

const CUSTOM_DOC: &str = "A custom CR3BP system: \
    `cr3bp(#{ mu: 0.0121505856, lu: 384400.0, tu: 375190.25, r1: 6378.1, r2: 1737.4 })` \
    (0 < mu <= 0.5; lu in km, tu in s; r1, r2: radii of P1 and P2 in km for the collision \
    checks of orbits and families, optional, 0 = unknown).";

/// Register `cr3bp(...)` and the `Cr3bp` type.
pub fn register(engine: &mut Engine, _session: &Rc<Session>) {
    engine.register_type_with_name::<Cr3bpModel>("Cr3bp");
    let known: Vec<&str> = CR3BP_SYSTEMS.iter().map(|s| s.name).collect();
    let named_doc = format!(
        "A named CR3BP system: {}. Nondimensional: states in LU and LU/TU, times in TU.",
        known.join(", ")
    );
    reg!(engine, "cr3bp", ["name: string", "Cr3bp"], &named_doc, |name: &str| {
        Cr3bpModel::by_name(name).script()
    });
    reg!(engine, "cr3bp", ["options: map", "Cr3bp"], CUSTOM_DOC, |opts: Map| {
        let o = Options::new(&opts, &["mu", "lu", "tu", "r1", "r2"])?;
        let radii = [o.number_or("r1", 0.0)?, o.number_or("r2", 0.0)?];
        Cr3bpModel::custom_with_radii(o.number("mu")?, o.number("lu")?, o.number("tu")?, radii)
            .script()
    });
    getter!(engine, "Cr3bp", "name", "string", "The system's name.", |s: &mut Cr3bpModel| {
        Ok(s.system.name.to_string())
    });
    getter!(
        engine,
        "Cr3bp",
        "primaries",
        "array",
        "Names of P1 and P2 (\"earth\", \"moon\"; \"P1\", \"P2\" for a custom system).",
        |s: &mut Cr3bpModel| {
            Ok(s.system.primaries.iter().map(|n| Dynamic::from(n.to_string())).collect::<Array>())
        }
    );
    getter!(
        engine,
        "Cr3bp",
        "radii",
        "array",
        "Radii of P1 and P2, km (0 where unknown: no collision check).",
        |s: &mut Cr3bpModel| {
            Ok(s.system.radii.iter().map(|r| Dynamic::from_float(*r)).collect::<Array>())
        }
    );
    getter!(engine, "Cr3bp", "mu", "float", "Mass ratio m2 / (m1 + m2).", |s: &mut Cr3bpModel| {
        Ok(s.mu())
    });
    getter!(engine, "Cr3bp", "lu", "float", "Length unit, km.", |s: &mut Cr3bpModel| {
        Ok(s.lu())
    });
    getter!(engine, "Cr3bp", "tu", "float", "Time unit, s.", |s: &mut Cr3bpModel| Ok(s.tu()));
    getter!(engine, "Cr3bp", "vu", "float", "Velocity unit LU/TU, km/s.", |s: &mut Cr3bpModel| {
        Ok(s.vu())
    });
    reg!(
        engine,
        "lpoint",
        ["system: Cr3bp", "k: int", "Vec"],
        "Libration point L1..L5 (rotating frame, LU).",
        |s: &mut Cr3bpModel, k: INT| {
            if !(1..=5).contains(&k) {
                return Err(runtime_error(format!("k = {k} must be 1..5")));
            }
            Ok(Vector::from(&s.dynamics.libration_point(k as usize).script()?))
        }
    );
    reg!(
        engine,
        "jacobi",
        ["system: Cr3bp", "state: Vec", "float"],
        "Jacobi constant C = 2U - v^2 of a rotating-frame state.",
        |s: &mut Cr3bpModel, x: Dynamic| {
            let x = finite_state(&x, "state")?;
            let c = s.dynamics.jacobi(&x);
            if !c.is_finite() {
                return Err(runtime_error(format!(
                    "state {} is at a primary, where the potential is singular",
                    Vector::from(&x)
                )));
            }
            Ok(c)
        }
    );
    reg!(
        engine,
        "propagate",
        ["system: Cr3bp", "state: Vec", "t: float", "Vec"],
        "Propagate a rotating-frame state by t TU (negative: backward), DOP853 at the default \
         tolerances (rtol = atol = 1e-12).",
        |s: &mut Cr3bpModel, x: Dynamic, t: Dynamic| {
            let x0 = finite_state(&x, "state")?;
            let t = time(&t, "t", 0.0, SYNODIC_PERIOD_TU, "TU")?;
            let opts = IntegrationOptions::default();
            let sol = integrate::propagate(&s.dynamics, 0.0, x0, t, &opts).script()?;
            Ok(Vector::from(sol.final_state()))
        }
    );
    reg!(
        engine,
        "trajectory",
        ["system: Cr3bp", "state: Vec", "t: float", "points: int", "array"],
        "States at `points` evenly spaced times over [0, t] TU (for plotting), from one dense \
         solve.",
        |s: &mut Cr3bpModel, x: Dynamic, t: Dynamic, points: Dynamic| {
            let x0 = finite_state(&x, "state")?;
            let t = time(&t, "t", 0.0, SYNODIC_PERIOD_TU, "TU")?;
            let points = count(&points, "points", POINTS)?;
            let opts = IntegrationOptions::default();
            let sol = integrate::propagate(&s.dynamics, 0.0, x0, t, &opts).script()?;
            (0..points)
                .map(|k| {
                    let tk = t * k as f64 / (points - 1) as f64;
                    Ok(Dynamic::from(Vector::from(&sol.state_at(tk).script()?)))
                })
                .collect::<RhaiResult<Array>>()
        }
    );
    reg!(
        engine,
        "to_km",
        ["system: Cr3bp", "state: Vec", "Vec"],
        "A nondimensional state in km and km/s.",
        |s: &mut Cr3bpModel, x: Dynamic| Ok(Vector::from(
            &s.state_to_km(&finite_state(&x, "state")?)
        ))
    );
    reg!(
        engine,
        "from_km",
        ["system: Cr3bp", "state: Vec", "Vec"],
        "A state in km and km/s made nondimensional.",
        |s: &mut Cr3bpModel, x: Dynamic| Ok(Vector::from(
            &s.state_from_km(&finite_state(&x, "state")?)
        ))
    );
    reg!(
        engine,
        "tu_to_days",
        ["system: Cr3bp", "t: float", "float"],
        "TU to days.",
        |s: &mut Cr3bpModel, t: Dynamic| Ok(s.tu_to_days(finite(&t, "t")?))
    );
    reg!(
        engine,
        "days_to_tu",
        ["system: Cr3bp", "days: float", "float"],
        "Days to TU.",
        |s: &mut Cr3bpModel, d: Dynamic| Ok(s.days_to_tu(finite(&d, "days")?))
    );
    reg!(
        engine,
        to_string,
        ["system: Cr3bp", "string"],
        "Readable summary.",
        |s: &mut Cr3bpModel| { Ok(describe(s)) }
    );
}

fn describe(s: &Cr3bpModel) -> String {
    // `{}` writes every digit of a tiny or huge number (mu = 1e-300 took 300 decimals).
    let short = |x: f64| {
        if x != 0.0 && !(1e-6..1e15).contains(&x.abs()) {
            format!("{x:e}")
        } else {
            format!("{x}")
        }
    };
    format!(
        "Cr3bp {} (mu = {}, LU = {} km, TU = {} s = {:.5} d)",
        s.system.name,
        short(s.mu()),
        short(s.lu()),
        short(s.tu()),
        s.tu() / DAY
    )
}
