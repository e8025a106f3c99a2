//! CR3BP periodic orbits and families: `em.halo(#{...})`, `em.dro(#{...})`,
//! `em.lyapunov(#{...})`, `em.family(kind, #{...})`, `em.correct(state, period_tu)`; the
//! script types `Orbit` and `Family`; Floquet modes (`orbit.modes()`).
//!
//! Families are built once per system and kept for the session (a few hundred members in
//! well under a second); a progress bar shows on a terminal when a build takes over 1 s.

use super::convert::{Matrix, Vector};
use super::errors::{runtime_error, IntoScript, RhaiResult};
use super::finite::{finite_state, time};
use super::modes::{Modes, Origin};
use super::options::{count, Options, POINTS};
use super::session::Session;
use crate::astro::constants::DAY;
use crate::astro::dynamics::cr3bp::Cr3bpModel;
use crate::astro::modes::floquet::{FloquetModes, FloquetOptions};
use crate::astro::modes::Normalized;
use crate::astro::periodic::corrector::CorrectorOptions;
use crate::astro::periodic::families::{self, Branch, FamilyOptions, Selector};
use crate::astro::periodic::{OrbitKind, PeriodicOrbit};
use crate::figures::orbit::name as orbit_name;
use rhai::{Array, Dynamic, Engine, Map, INT};
use std::io::IsTerminal;
use std::rc::Rc;
use std::time::{Duration, Instant};

/// The script type `Orbit`: a corrected periodic orbit.
#[derive(Debug, Clone)]
pub struct Orbit(pub Rc<PeriodicOrbit>);

/// The script type `Family`.
#[derive(Debug, Clone)]
pub struct Family(pub Rc<families::Family>);

/// Build (or fetch from the session's cache) a family, with a progress bar on a terminal when
/// the build takes more than a second.
pub fn family(
    session: &Session,
    model: &Cr3bpModel,
    kind: OrbitKind,
    l: usize,
    branch: Branch,
) -> RhaiResult<Rc<families::Family>> {
    let south = branch == Branch::South;
    let key = (model.mu().to_bits(), model.lu().to_bits(), model.tu().to_bits(), kind, l, south);
    session.family(key, || {
        if south {
            let north = family(session, model, kind, l, Branch::North)?;
            return Ok(Rc::new(north.mirrored()));
        }
        build_family(model, kind, l)
    })
}

fn build_family(model: &Cr3bpModel, kind: OrbitKind, l: usize) -> RhaiResult<Rc<families::Family>> {
    let opts = FamilyOptions::default();
    let start = Instant::now();
    let bar = indicatif::ProgressBar::hidden();
    let tty = std::io::stderr().is_terminal();
    let mut shown = false;
    let label = format!("{} family", kind.name());
    let mut progress = |n: usize, total: usize| {
        if !shown && tty && start.elapsed() > Duration::from_secs(1) {
            bar.set_length(total as u64);
            bar.set_draw_target(indicatif::ProgressDrawTarget::stderr());
            bar.set_message(label.clone());
            shown = true;
        }
        bar.set_position(n as u64);
    };
    let f = match kind {
        OrbitKind::Halo => families::Family::halo(*model, l, Branch::North, &opts, &mut progress),
        OrbitKind::Lyapunov => families::Family::lyapunov(*model, l, &opts, &mut progress),
        OrbitKind::Dro => families::Family::dro(*model, &opts, &mut progress),
        OrbitKind::Custom => return Err(runtime_error("no family of custom orbits")),
    }
    .script()?;
    bar.finish_and_clear();
    Ok(Rc::new(f))
}

fn parse_kind(kind: &str) -> RhaiResult<OrbitKind> {
    match kind.to_ascii_lowercase().as_str() {
        "halo" | "nrho" => Ok(OrbitKind::Halo),
        "lyapunov" => Ok(OrbitKind::Lyapunov),
        "dro" => Ok(OrbitKind::Dro),
        other => {
            Err(runtime_error(format!("unknown kind \"{other}\" (known: halo, lyapunov, dro)")))
        }
    }
}

/// Read `l` and `branch` of an option map.
fn l_branch(o: &Options, kind: OrbitKind) -> RhaiResult<(usize, Branch)> {
    let l = if kind == OrbitKind::Dro {
        0
    } else {
        let l = o.number_or("l", 2.0)?;
        if l != 1.0 && l != 2.0 {
            return Err(runtime_error(format!(
                "option `l` = {l}: families are built about L1 or L2"
            )));
        }
        l as usize
    };
    let branch = match o.string_or("branch", "north")?.to_ascii_lowercase().as_str() {
        "north" | "northern" => Branch::North,
        "south" | "southern" => Branch::South,
        b => return Err(runtime_error(format!("option `branch` = \"{b}\": north or south"))),
    };
    Ok((l, branch))
}

const MEMBER_KEYS: [&str; 12] = [
    "l",
    "branch",
    "period",
    "period_tu",
    "jacobi",
    "amplitude",
    "amplitude_lu",
    "frequency",
    "frequency_index",
    "near",
    "near_tu",
    "stable",
];

/// The selector of an option map (exactly one of period, period_tu, jacobi, amplitude,
/// amplitude_lu, frequency).
fn selector(o: &Options, model: &Cr3bpModel) -> RhaiResult<Selector> {
    let mut found = Vec::new();
    if let Some(p) = o.number_opt("period")? {
        found.push(Selector::Period(model.s_to_tu(p)));
    }
    if let Some(p) = o.number_opt("period_tu")? {
        found.push(Selector::Period(p));
    }
    if let Some(c) = o.number_opt("jacobi")? {
        found.push(Selector::Jacobi(c));
    }
    if let Some(a) = o.number_opt("amplitude")? {
        found.push(Selector::Amplitude(model.km_to_lu(a)));
    }
    if let Some(a) = o.number_opt("amplitude_lu")? {
        found.push(Selector::Amplitude(a));
    }
    if let Some(w) = o.number_opt("frequency")? {
        let k = o.count("frequency_index", 1, 1..=2)?;
        found.push(Selector::Frequency { value: w, index: k - 1 });
    }
    match found.len() {
        1 => Ok(found[0]),
        0 => Err(runtime_error(
            "pick a member with one of: period (s, e.g. days(9.504)), period_tu, jacobi, \
             amplitude (km), amplitude_lu, frequency (rad/TU)",
        )),
        _ => Err(runtime_error(
            "give only one of period, period_tu, jacobi, amplitude, amplitude_lu, frequency",
        )),
    }
}

fn member(session: &Session, model: &Cr3bpModel, kind: OrbitKind, opts: &Map) -> RhaiResult<Orbit> {
    let o = Options::new(opts, &MEMBER_KEYS)?;
    let (l, branch) = l_branch(&o, kind)?;
    let sel = selector(&o, model)?;
    let near = match (o.number_opt("near")?, o.number_opt("near_tu")?) {
        (Some(s), _) => Some(model.s_to_tu(s)),
        (None, t) => t,
    };
    let fam = family(session, model, kind, l, branch)?;
    select(&fam, &sel, near)
}

fn select(fam: &families::Family, sel: &Selector, near: Option<f64>) -> RhaiResult<Orbit> {
    fam.select(sel, near).script().map(|o| Orbit(Rc::new(o)))
}

fn describe_orbit(o: &PeriodicOrbit) -> String {
    let s: Vec<String> = o.state0.iter().map(|x| format!("{x:.12}")).collect();
    format!(
        "Orbit {}: T = {:.9} TU = {:.6} d, C = {:.9}, x0 = ({}), closure {:.1e}",
        orbit_name(o),
        o.period,
        o.period_days(),
        o.jacobi(),
        s.join(", "),
        o.closure
    )
}

fn modes_of(orbit: &Orbit, opts: &Map) -> RhaiResult<Modes> {
    let o = orbit.0.as_ref();
    let op = Options::new(opts, &["v1_sign", "normalized"])?;
    let sign = op.number_or("v1_sign", 1.0)?;
    let fo = FloquetOptions { v1_sign: sign, ..FloquetOptions::default() };
    let fm = FloquetModes::new(o, &fo).script()?;
    let base =
        format!("Floquet modes of the {} orbit, T = {:.6} d", orbit_name(o), o.period_days());
    let modes = if op.bool_or("normalized", false)? {
        let n = Normalized::new(fm).script()?;
        Modes::new(Rc::new(n), format!("{base}, normalised"), ("LU", "TU"), true)
    } else {
        Modes::new(Rc::new(fm), base, ("LU", "TU"), false)
    };
    Ok(modes.with_origin(Origin::Orbit(orbit.0.clone())))
}

/// The primaries' period in TU: the time scale of a CR3BP system ([`time`]'s period for
/// times that belong to no orbit).
pub const SYNODIC_PERIOD_TU: f64 = std::f64::consts::TAU;

fn complex_map(re: f64, im: f64) -> Dynamic {
    let mut m = Map::new();
    m.insert("re".into(), Dynamic::from_float(re));
    m.insert("im".into(), Dynamic::from_float(im));
    Dynamic::from_map(m)
}

/// Register `Orbit`, `Family` and the periodic-orbit functions of `Cr3bp`.
pub fn register(engine: &mut Engine, session: &Rc<Session>) {
    engine.register_type_with_name::<Orbit>("Orbit");
    engine.register_type_with_name::<Family>("Family");

    reg!(
        engine,
        "halo",
        ["system: Cr3bp", "options: map", "Orbit"],
        "Halo orbit (L1/L2, north/south, through the NRHO range): #{ l: 2, branch: \"north\", \
        period: days(9.504) } or period_tu, jacobi, amplitude (km, max |z|), amplitude_lu, \
        frequency (rad/TU, with frequency_index 1..); near: a period (s) to choose among \
        several matches.",
        session,
        |s: &mut Cr3bpModel, opts: Map| { member(&session, s, OrbitKind::Halo, &opts) }
    );
    reg!(
        engine,
        "dro",
        ["system: Cr3bp", "options: map", "Orbit"],
        "Distant retrograde orbit about P2: #{ period: days(4.8) } (or period_tu, jacobi, \
        amplitude (km, max |y|), frequency). Epoch on the x-axis between L1 and P2, ydot > 0.",
        session,
        |s: &mut Cr3bpModel, opts: Map| { member(&session, s, OrbitKind::Dro, &opts) }
    );
    reg!(
        engine,
        "lyapunov",
        ["system: Cr3bp", "options: map", "Orbit"],
        "Planar Lyapunov orbit: #{ l: 1, period: days(12.0) } (or period_tu, jacobi, amplitude \
        (km, max |y|), frequency).",
        session,
        |s: &mut Cr3bpModel, opts: Map| { member(&session, s, OrbitKind::Lyapunov, &opts) }
    );
    reg!(
        engine,
        "family",
        ["system: Cr3bp", "kind: string", "options: map", "Family"],
        "A family by continuation: family(\"halo\", #{ l: 2, branch: \"north\" }), \
        family(\"lyapunov\", #{ l: 1 }), family(\"dro\", #{}).",
        session,
        |s: &mut Cr3bpModel, kind: &str, opts: Map| {
            let k = parse_kind(kind)?;
            let o = Options::new(&opts, &["l", "branch"])?;
            let (l, branch) = l_branch(&o, k)?;
            Ok(Family(family(&session, s, k, l, branch)?))
        }
    );
    reg!(
        engine,
        "correct",
        ["system: Cr3bp", "state: Vec", "period_tu: float", "Orbit"],
        "Correct a guess on the xz-plane (y = xdot = zdot = 0) with its period in TU held \
        fixed; the guess's crossing stays the epoch.",
        |s: &mut Cr3bpModel, x: Dynamic, t: Dynamic| {
            let x0 = finite_state(&x, "state")?;
            let t = time(&t, "period_tu", 0.0, SYNODIC_PERIOD_TU, "TU")?;
            PeriodicOrbit::correct_guess(*s, &x0, t, &CorrectorOptions::default())
                .script()
                .map(|o| Orbit(Rc::new(o)))
        }
    );

    getter!(engine, "Orbit", "period", "float", "Period, TU.", |o: &mut Orbit| { Ok(o.0.period) });
    getter!(engine, "Orbit", "period_days", "float", "Period, days.", |o: &mut Orbit| {
        Ok(o.0.period_days())
    });
    getter!(engine, "Orbit", "period_s", "float", "Period, s.", |o: &mut Orbit| {
        Ok(o.0.model.tu_to_s(o.0.period))
    });
    getter!(
        engine,
        "Orbit",
        "state0",
        "Vec",
        "State at the epoch (rotating frame, LU, LU/TU).",
        |o: &mut Orbit| { Ok(Vector::from(&o.0.state0)) }
    );
    getter!(engine, "Orbit", "jacobi", "float", "Jacobi constant.", |o: &mut Orbit| {
        Ok(o.0.jacobi())
    });
    getter!(
        engine,
        "Orbit",
        "closure",
        "float",
        "Max-norm of x(T) - x(0) after one period (LU, LU/TU).",
        |o: &mut Orbit| { Ok(o.0.closure) }
    );
    getter!(
        engine,
        "Orbit",
        "kind",
        "string",
        "halo, lyapunov, dro or custom.",
        |o: &mut Orbit| { Ok(o.0.kind.name().to_string()) }
    );
    getter!(
        engine,
        "Orbit",
        "stability",
        "array",
        "The two stability indices nu = (lambda + 1/lambda)/2 (|nu| <= 1: center pair).",
        |o: &mut Orbit| {
            Ok(o.0.stability_indices().iter().map(|n| Dynamic::from_float(n.re)).collect::<Array>())
        }
    );
    getter!(
        engine,
        "Orbit",
        "eigenvalues",
        "array",
        "Monodromy eigenvalues (Floquet multipliers) as #{ re, im }.",
        |o: &mut Orbit| {
            Ok(o.0
                .multipliers()
                .script()?
                .iter()
                .map(|z| complex_map(z.re, z.im))
                .collect::<Array>())
        }
    );
    getter!(
        engine,
        "Orbit",
        "perilune",
        "float",
        "Smallest distance to P2 over one period, km.",
        |o: &mut Orbit| { Ok(o.0.model.lu_to_km(o.0.perilune_radius().script()?)) }
    );
    reg!(
        engine,
        "monodromy",
        ["orbit: Orbit", "Mat"],
        "Monodromy matrix Phi(T, 0).",
        |o: &mut Orbit| { Ok(Matrix::from(&o.0.monodromy)) }
    );
    reg!(
        engine,
        "modes",
        ["orbit: Orbit", "Modes"],
        "Floquet modes (B&S Eq. 35-46): trivial, drift, center..., stable, unstable; v1 = \
        +f(x0)/|f(x0)|.",
        |o: &mut Orbit| { modes_of(o, &Map::new()) }
    );
    reg!(
        engine,
        "modes",
        ["orbit: Orbit", "options: map", "Modes"],
        "Floquet modes with options: #{ v1_sign: -1 } (B&S Table 2's sign of v1), #{ \
        normalized: true } (Eq. 26).",
        |o: &mut Orbit, opts: Map| { modes_of(o, &opts) }
    );
    reg!(
        engine,
        "trajectory",
        ["orbit: Orbit", "points: int", "array"],
        "States at `points` evenly spaced times over one period from the epoch.",
        |o: &mut Orbit, points: Dynamic| {
            let points = count(&points, "points", POINTS)?;
            let states = o.0.trajectory(points).script()?;
            Ok(states.iter().map(|(_, x)| Dynamic::from(Vector::from(x))).collect::<Array>())
        }
    );
    reg!(engine, to_string, ["orbit: Orbit", "string"], "Readable summary.", |o: &mut Orbit| {
        Ok(describe_orbit(&o.0))
    });

    getter!(engine, "Family", "len", "int", "Number of members.", |f: &mut Family| {
        Ok(f.0.members.len() as INT)
    });
    macro_rules! column {
        ($name:literal, $doc:literal, |$m:ident, $fam:ident| $e:expr) => {
            getter!(engine, "Family", $name, "array", $doc, |f: &mut Family| {
                let $fam = &f.0;
                Ok($fam.members.iter().map(|$m| Dynamic::from($e)).collect::<Array>())
            });
        };
    }
    column!("periods", "Member periods, TU.", |m, _f| m.period);
    column!("periods_days", "Member periods, days.", |m, f| m.period * f.model.tu() / DAY);
    column!("jacobis", "Member Jacobi constants.", |m, _f| m.jacobi);
    column!("perilunes", "Member perilune radii, km.", |m, f| m.perilune_radius * f.model.lu());
    column!(
        "amplitudes",
        "Member amplitudes (max |z| of halos, max |y| of planar orbits), km.",
        |m, f| m.amplitude * f.model.lu()
    );
    column!("stable", "Whether each member is linearly stable (both |nu| <= 1).", |m, _f| m
        .is_stable());
    column!("stability", "The two stability indices [nu1, nu2] of each member.", |m, _f| {
        m.stability.iter().map(|n| Dynamic::from_float(n.re)).collect::<Array>()
    });
    column!("frequencies", "Center frequencies (rad/TU, decreasing) of each member.", |m, _f| {
        m.frequencies.iter().map(|w| Dynamic::from_float(*w)).collect::<Array>()
    });
    column!("states", "Epoch state of each member.", |m, _f| Vector::from(&m.state0));
    reg!(
        engine,
        "member",
        ["family: Family", "options: map", "Orbit"],
        "Pick a member: #{ period | period_tu | jacobi | amplitude | amplitude_lu | frequency \
        (+ frequency_index), near }.",
        |f: &mut Family, opts: Map| {
            let o = Options::new(&opts, &MEMBER_KEYS[2..])?;
            let sel = selector(&o, &f.0.model)?;
            let near = match (o.number_opt("near")?, o.number_opt("near_tu")?) {
                (Some(s), _) => Some(f.0.model.s_to_tu(s)),
                (None, t) => t,
            };
            select(&f.0, &sel, near)
        }
    );
    reg!(
        engine,
        "at",
        ["family: Family", "i: int", "Orbit"],
        "Member i (0-based) as an orbit (monodromy from a full period).",
        |f: &mut Family, i: INT| {
            let n = f.0.members.len();
            if i < 0 || i as usize >= n {
                return Err(runtime_error(format!("family member {i} out of range 0..{n}")));
            }
            let m = &f.0.members[i as usize];
            PeriodicOrbit::correct_guess(f.0.model, &m.state0, m.period, &f.0.corrector)
                .script()
                .map(|mut o| {
                    o.kind = f.0.kind;
                    Orbit(Rc::new(o))
                })
        }
    );
    reg!(engine, to_string, ["family: Family", "string"], "Readable summary.", |f: &mut Family| {
        Ok(describe_family(&f.0))
    });

    getter!(
        engine,
        "Modes",
        "eigenvalues",
        "array",
        "Eigenvalues behind the modes (Floquet multipliers) as #{ re, im }.",
        |m: &mut Modes| {
            Ok(m.inner
                .eigenvalues()
                .into_iter()
                .map(|(re, im)| complex_map(re, im))
                .collect::<Array>())
        }
    );
}

fn describe_family(f: &families::Family) -> String {
    let tu = f.model.tu() / DAY;
    let (a, b) = f
        .members
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), m| (a.min(m.period), b.max(m.period)));
    let stable = f.members.iter().filter(|m| m.is_stable()).count();
    format!(
        "Family {} {}: {} members, periods {:.4} to {:.4} d, {} stable",
        f.kind.name(),
        f.label(),
        f.members.len(),
        a * tu,
        b * tu,
        stable
    )
}
