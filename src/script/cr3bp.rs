//! `cr3bp(name)`: a circular restricted three-body system (nondimensional: LU, TU) with its
//! libration points, propagation and Jacobi constant.

use super::args::{fixed, number, Options};
use super::errors::{runtime_error, IntoScript, RhaiResult};
use super::vecmat::Vector;
use crate::astro::constants::CR3BP_SYSTEMS;
use crate::astro::dynamics::cr3bp::Cr3bpModel;
use crate::astro::integrate::{self, Options as IntegrationOptions};
use crate::astro::Vec6;
use rhai::{Array, Dynamic, Engine, Map, INT};

/// The script type `Cr3bp`.
pub type System = Cr3bpModel;

fn state_arg(value: &Dynamic, what: &str) -> RhaiResult<Vec6> {
    fixed::<6>(value, what)
}

/// Register `cr3bp(...)` and the `Cr3bp` type.
pub fn register(engine: &mut Engine, _session: &std::rc::Rc<super::session::Session>) {
    engine.register_type_with_name::<System>("Cr3bp");
    let known: Vec<&str> = CR3BP_SYSTEMS.iter().map(|s| s.name).collect();
    let names = known.join(", ");
    rhai::FuncRegistration::new("cr3bp")
        .with_params_info(["name: string", "Cr3bp"])
        .with_comments([format!("/// A named CR3BP system: {names}. Nondimensional: states in LU and LU/TU, times in TU.")])
        .register_into_engine(engine, move |name: &str| {
            super::errors::guard("cr3bp", || {
                Cr3bpModel::by_name(name).script()
            })
        });
    reg!(engine, "cr3bp", ["options: map", "Cr3bp"],
        "A custom CR3BP system: `cr3bp(#{ mu: 0.0121505856, lu: 384400.0, tu: 375190.25 })` (lu in km, tu in s).",
        |opts: Map| {
            let o = Options::new(&opts, "cr3bp", &["mu", "lu", "tu"])?;
            Cr3bpModel::custom(o.number("mu")?, o.number("lu")?, o.number("tu")?).script()
        });
    getter!(engine, "Cr3bp", "name", "string", "The system's name.", |s: &mut System| {
        Ok(s.system.name.to_string())
    });
    getter!(engine, "Cr3bp", "mu", "float", "Mass ratio m2 / (m1 + m2).", |s: &mut System| {
        Ok(s.mu())
    });
    getter!(engine, "Cr3bp", "lu", "float", "Length unit, km.", |s: &mut System| { Ok(s.lu()) });
    getter!(engine, "Cr3bp", "tu", "float", "Time unit, s.", |s: &mut System| { Ok(s.tu()) });
    getter!(engine, "Cr3bp", "vu", "float", "Velocity unit LU/TU, km/s.", |s: &mut System| {
        Ok(s.vu())
    });
    reg!(
        engine,
        "lpoint",
        ["system: Cr3bp", "k: int", "Vec"],
        "Libration point L1..L5 (rotating frame, LU).",
        |s: &mut System, k: INT| {
            if !(1..=5).contains(&k) {
                return Err(runtime_error(format!("lpoint: k = {k} must be 1..5")));
            }
            let p = s.dynamics.libration_point(k as usize).script()?;
            Ok(Vector::from_slice(p.as_slice()))
        }
    );
    reg!(
        engine,
        "jacobi",
        ["system: Cr3bp", "state: Vec", "float"],
        "Jacobi constant C = 2U - v^2 of a rotating-frame state.",
        |s: &mut System, x: Dynamic| { Ok(s.dynamics.jacobi(&state_arg(&x, "jacobi: state")?)) }
    );
    reg!(engine, "propagate", ["system: Cr3bp", "state: Vec", "t: float", "Vec"],
        "Propagate a rotating-frame state by t TU (negative: backward), DOP853 at rtol = atol = 1e-12.",
        |s: &mut System, x: Dynamic, t: Dynamic| {
            let x0 = state_arg(&x, "propagate: state")?;
            let t = number(&t, "propagate: t")?;
            let sol = integrate::propagate(&s.dynamics, 0.0, x0, t, &IntegrationOptions::default()).script()?;
            Ok(Vector::from_slice(sol.final_state().as_slice()))
        });
    reg!(engine, "trajectory", ["system: Cr3bp", "state: Vec", "t: float", "points: int", "array"],
        "States at `points` evenly spaced times over [0, t] TU (for plotting), from one dense solve.",
        |s: &mut System, x: Dynamic, t: Dynamic, points: INT| {
            let x0 = state_arg(&x, "trajectory: state")?;
            let t = number(&t, "trajectory: t")?;
            if points < 2 {
                return Err(runtime_error(format!("trajectory: points = {points} must be >= 2")));
            }
            let sol = integrate::propagate(&s.dynamics, 0.0, x0, t, &IntegrationOptions::default()).script()?;
            (0..points)
                .map(|k| {
                    let tk = t * k as f64 / (points - 1) as f64;
                    sol.state_at(tk).script().map(|x| Dynamic::from(Vector::from_slice(x.as_slice())))
                })
                .collect::<RhaiResult<Array>>()
        });
    reg!(
        engine,
        "to_km",
        ["system: Cr3bp", "state: Vec", "Vec"],
        "A nondimensional state in km and km/s.",
        |s: &mut System, x: Dynamic| {
            Ok(Vector::from_slice(s.state_to_km(&state_arg(&x, "to_km: state")?).as_slice()))
        }
    );
    reg!(
        engine,
        "from_km",
        ["system: Cr3bp", "state: Vec", "Vec"],
        "A state in km and km/s made nondimensional.",
        |s: &mut System, x: Dynamic| {
            Ok(Vector::from_slice(s.state_from_km(&state_arg(&x, "from_km: state")?).as_slice()))
        }
    );
    reg!(
        engine,
        "tu_to_days",
        ["system: Cr3bp", "t: float", "float"],
        "TU to days.",
        |s: &mut System, t: Dynamic| { Ok(s.tu_to_days(number(&t, "tu_to_days")?)) }
    );
    reg!(
        engine,
        "days_to_tu",
        ["system: Cr3bp", "days: float", "float"],
        "Days to TU.",
        |s: &mut System, d: Dynamic| { Ok(s.days_to_tu(number(&d, "days_to_tu")?)) }
    );
    reg!(
        engine,
        "to_string",
        ["system: Cr3bp", "string"],
        "Readable summary.",
        |s: &mut System| { Ok(describe(s)) }
    );
    reg!(engine, "to_debug", ["system: Cr3bp", "string"], "Readable summary.", |s: &mut System| {
        Ok(describe(s))
    });
}

fn describe(s: &System) -> String {
    format!(
        "Cr3bp {} (mu = {}, LU = {} km, TU = {} s = {:.5} d)",
        s.system.name,
        s.mu(),
        s.lu(),
        s.tu(),
        s.tu() / crate::astro::constants::DAY
    )
}
