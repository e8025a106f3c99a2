//! `kepler(#{...})`: a Keplerian (optionally J2-perturbed) chief orbit with its period, states,
//! exact deputies from element differences, and the LVLH linear STM.

use super::checks::fmt_num;
use super::convert::{floats, Matrix, Vector};
use super::errors::{runtime_error, IntoScript, RhaiResult};
use super::modes::Modes;
use super::options::Options;
use super::session::Session;
use crate::astro::constants;
use crate::astro::dynamics::relative::propagate_lvlh_stm;
use crate::astro::elements::oe_diff::{self, deputy_lvlh_at_epoch, DeltaElements};
use crate::astro::integrate::Options as IntegrationOptions;
use crate::astro::kepler::chief::KeplerChief;
use crate::astro::kepler::{Elements, Epoch};
use crate::astro::modes::cartesian::CartesianModes;
use crate::astro::modes::cw::CwModes;
use crate::astro::modes::kepler::{nearby_chief, SphericalModes};
use crate::astro::modes::roe::RoeModes;
use crate::astro::modes::{FundamentalSolutions, Normalized};
use crate::astro::Result;
use rhai::{Dynamic, Engine, Map};
use std::rc::Rc;

fn delta_from(map: &Map) -> RhaiResult<DeltaElements> {
    let o = Options::within(map, "delta", &["da", "de", "di", "draan", "dargp", "df"])?;
    DeltaElements::new(
        o.number_or("da", 0.0)?,
        o.number_or("de", 0.0)?,
        o.number_or("di", 0.0)?,
        o.number_or("draan", 0.0)?,
        o.number_or("dargp", 0.0)?,
        o.number_or("df", 0.0)?,
    )
    .script()
}

/// Largest eccentricity the CW modes accept (their error is O(e)).
pub const CW_MAX_ECCENTRICITY: f64 = 1e-3;

/// The mode families a Keplerian chief offers; the first is the default (why:
/// [`crate::astro::modes::roe`]).
pub const MODE_FAMILIES: [&str; 4] = ["roe", "spherical", "cartesian", "cw"];

/// Build the modes of a chief: `kind` one of [`MODE_FAMILIES`] ("auto" is the default, "roe"),
/// normalised by Eq. 26 unless `normalize` is false; `epsilon` replaces a singular chief by the
/// paper's nearby chief ([`nearby_chief`]). The result carries its conditioning figures and
/// warns when its constants can cancel for this chief.
pub fn chief_modes(
    chief: &KeplerChief,
    kind: &str,
    normalize: bool,
    epsilon: Option<f64>,
) -> RhaiResult<Modes> {
    let mu = chief.body.mu;
    let mut el = chief.elements;
    if let Some(eps) = epsilon {
        el = nearby_chief(&el, eps).script()?;
    }
    let kind = if kind == "auto" { MODE_FAMILIES[0] } else { kind };
    let (inner, what): (Result<Rc<dyn FundamentalSolutions>>, &str) = match kind {
        "roe" => {
            let m = RoeModes::new(&el, mu, 0.0).script()?;
            let inner: Result<Rc<dyn FundamentalSolutions>> = if normalize {
                m.normalized().map(|n| Rc::new(n) as Rc<dyn FundamentalSolutions>)
            } else {
                Ok(Rc::new(m))
            };
            (inner, "relative-orbit-element (ROE) modes")
        }
        "spherical" => {
            if el.e == 0.0 {
                return Err(runtime_error(
                    "modes(\"spherical\"): the chief is circular (e = 0), where the spherical \
                     modes are singular (B&S Eq. 23 needs e sin f0 != 0); use modes(\"roe\") or \
                     modes(\"cw\"), or modes(\"spherical\", #{ epsilon: 1e-6 }) for a nearby \
                     eccentric chief",
                ));
            }
            let m = SphericalModes::new(&el, mu, 0.0).script()?;
            (wrap(m, normalize), "spherical Keplerian modes")
        }
        "cartesian" => {
            let m = CartesianModes::new(&el, mu, 0.0).script()?;
            (wrap(m, normalize), "Cartesian Keplerian modes")
        }
        "cw" => {
            if el.e > CW_MAX_ECCENTRICITY {
                return Err(runtime_error(format!(
                    "modes(\"cw\"): the CW modes need a circular chief \
                     (e <= {CW_MAX_ECCENTRICITY}), got e = {}; use modes(\"roe\"), \
                     modes(\"spherical\") or modes(\"cartesian\")",
                    el.e
                )));
            }
            let m = CwModes::new(el.mean_motion(mu), 0.0).script()?;
            (wrap(m, normalize), "CW modes")
        }
        other => {
            return Err(runtime_error(format!(
                "modes: unknown modes \"{other}\" (known: {})",
                MODE_FAMILIES.join(", ")
            )))
        }
    };
    let label = format!(
        "{what}{}{}",
        if normalize { ", normalised (Eq. 26)" } else { ", unnormalised" },
        if el != chief.elements { ", nearby chief (epsilon)" } else { "" }
    );
    let better = if kind == "roe" { "cartesian" } else { "roe" };
    Modes::new(inner.script()?, label, ("km", "s"), normalize).about_kepler(chief, better).script()
}

fn wrap<F: FundamentalSolutions + 'static>(
    m: F,
    normalize: bool,
) -> Result<Rc<dyn FundamentalSolutions>> {
    Ok(if normalize { Rc::new(Normalized::new(m)?) } else { Rc::new(m) })
}

/// The epoch keys of `kepler(#{...})` (at most one).
const EPOCH_KEYS: [&str; 5] = ["f", "m", "E", "ecc_anomaly", "tp"];

/// `kepler(#{...})`.
fn chief_of(map: &Map) -> RhaiResult<KeplerChief> {
    let mut keys = vec!["a", "e", "i", "raan", "argp", "body", "j2", "epoch"];
    keys.extend_from_slice(&EPOCH_KEYS);
    let o = Options::new(map, &keys)?;
    let name = o.string_or("body", "earth")?;
    let body = constants::body(&name).ok_or_else(|| {
        let known: Vec<&str> = constants::BODIES.iter().map(|b| b.name).collect();
        runtime_error(format!("unknown body \"{name}\" (known: {})", known.join(", ")))
    })?;
    let given: Vec<&str> = EPOCH_KEYS.iter().copied().filter(|k| o.has(k)).collect();
    if given.len() > 1 {
        return Err(runtime_error(format!(
            "the epoch is given twice ({}): give exactly one of f (true anomaly), m (mean), E or \
             ecc_anomaly (eccentric), tp (s since periapsis)",
            given.join(", ")
        )));
    }
    let (a, e) = (o.number("a")?, o.number("e")?);
    let epoch = match given.first().copied() {
        None => Epoch::True(0.0),
        Some("f") => Epoch::True(o.number("f")?),
        Some("m") => Epoch::Mean(o.number("m")?),
        Some("tp") => Epoch::SincePeriapsis(o.number("tp")?),
        Some(k) => Epoch::Eccentric(o.number(k)?),
    };
    // Elements::new validates a and e first, so a bad orbit is reported as such.
    let f0 = Elements::new(a, e, o.number("i")?, 0.0, 0.0, 0.0)
        .and_then(|_| epoch.true_anomaly(a, e, body.mu))
        .script()?;
    let elements = Elements::new(
        a,
        e,
        o.number("i")?,
        o.number_or("raan", 0.0)?,
        o.number_or("argp", 0.0)?,
        f0,
    )
    .script()?;
    let periapsis = a * (1.0 - e);
    if periapsis < body.radius {
        eprintln!(
            "warning: kepler: periapsis radius a (1 - e) = {} km is below the radius of {} ({} \
             km): the chief would hit the body",
            fmt_num(periapsis),
            body.name,
            fmt_num(body.radius)
        );
    }
    let chief = KeplerChief::of_body(&elements, body, o.bool_or("j2", false)?).script()?;
    match o.get("epoch") {
        Some(v) => Ok(chief.with_epoch(super::export::epoch_value(v, "option `epoch`")?)),
        None => Ok(chief),
    }
}

/// Option keys of `propagate`.
const PROPAGATE_KEYS: [&str; 3] = ["from", "to", "points"];

/// Sample counts of `propagate`: each sample holds a state and a 6x6 STM.
pub const PROPAGATE_POINTS: std::ops::RangeInclusive<usize> = 2..=100_000;

const PROPAGATE_DOC: &str = "Nonlinear relative motion of a deputy from its LVLH state x0 \
    [km, km/s] at `from` (default the epoch, 0 s) to `to` (s), in the chief's gravity (two-body \
    or J2): chief and deputy propagated (DOP853, 1e-13), sampled at `points` (400) evenly \
    spaced times. Returns #{ t, states (array of Vec), stm (array of Mat: the linear LVLH STM \
    Phi(t, from) about the true chief), last (the final state), x, y, z, xdot, ydot, zdot \
    (columns for plot) }.";

/// A time argument of the chief: finite and within [`super::finite::MAX_PERIODS`] periods of
/// its epoch (as the modes' times).
pub fn chief_time(c: &KeplerChief, value: &Dynamic, what: &str) -> RhaiResult<f64> {
    super::finite::time(value, what, c.t0, c.elements.period(c.body.mu), "s")
}

/// [`chief_time`] for a number already read (an option's value).
pub fn chief_near_epoch(c: &KeplerChief, t: f64, what: &str) -> RhaiResult<f64> {
    super::finite::near_epoch(t, what, c.t0, c.elements.period(c.body.mu), "s")
}

fn propagate_span(chief: &KeplerChief, x0: &Dynamic, map: &Map) -> RhaiResult<Map> {
    let o = Options::new(map, &PROPAGATE_KEYS)?;
    let from = chief_near_epoch(chief, o.number_or("from", 0.0)?, "option `from`")?;
    let to = o.require("to", "(the end time in s, e.g. to: 10 * chief.period)")?;
    let to = chief_time(chief, to, "option `to`")?;
    let points = o.count("points", 400, PROPAGATE_POINTS)?;
    let x0 = super::modes::six(x0, "x0")?;
    let motion = chief.relative_motion(&x0, from, to, points).script()?;
    let mut m = Map::new();
    m.insert("t".into(), floats(motion.times.iter().copied()).into());
    let states: rhai::Array =
        motion.states.iter().map(|x| Dynamic::from(Vector::from(x))).collect();
    m.insert("states".into(), states.into());
    let stm: rhai::Array = motion.stm.iter().map(|p| Dynamic::from(Matrix::from(p))).collect();
    m.insert("stm".into(), stm.into());
    let last = motion.states.last().copied().unwrap_or(x0);
    m.insert("last".into(), Dynamic::from(Vector::from(&last)));
    for (k, name) in ["x", "y", "z", "xdot", "ydot", "zdot"].iter().enumerate() {
        m.insert((*name).into(), floats(motion.states.iter().map(|s| s[k])).into());
    }
    Ok(m)
}

fn modes_with(chief: &KeplerChief, kind: &str, map: &Map) -> RhaiResult<Modes> {
    let o = Options::new(map, &["normalize", "epsilon"])?;
    chief_modes(chief, kind, o.bool_or("normalize", true)?, o.number_opt("epsilon")?)
}

/// Register `kepler(...)` and the `Kepler` type.
pub fn register(engine: &mut Engine, _session: &Rc<Session>) {
    engine.register_type_with_name::<KeplerChief>("Kepler");
    reg!(
        engine,
        "kepler",
        ["elements: map", "Kepler"],
        "A chief orbit from elements: `kepler(#{ a: 8600.0, e: 0.2, i: deg(25), raan: 0, argp: \
        deg(270.001), f: deg(90) })` (km, rad; raan, argp, f default 0). Options: `body: \
        \"earth\"` (or \"moon\"), `j2: true` for J2-perturbed motion. The epoch is given by \
        exactly one of `f` (true anomaly), `m` (mean), `E` or `ecc_anomaly` (eccentric) or `tp` \
        (s since periapsis); default f = 0. `epoch: epoch(\"2027-03-01T12:00:00 UTC\")` gives \
        the calendar instant of t = 0 (for write_oem); times stay seconds from it. A periapsis \
        below the body's radius is warned.",
        |map: Map| chief_of(&map)
    );
    getter!(
        engine,
        "Kepler",
        "period",
        "float",
        "Orbital period, s (of the osculating epoch elements).",
        |c: &mut KeplerChief| { Ok(c.elements.period(c.body.mu)) }
    );
    getter!(
        engine,
        "Kepler",
        "mean_motion",
        "float",
        "Mean motion, rad/s.",
        |c: &mut KeplerChief| { Ok(c.elements.mean_motion(c.body.mu)) }
    );
    getter!(engine, "Kepler", "a", "float", "Semi-major axis, km.", |c: &mut KeplerChief| {
        Ok(c.elements.a)
    });
    getter!(engine, "Kepler", "e", "float", "Eccentricity.", |c: &mut KeplerChief| {
        Ok(c.elements.e)
    });
    getter!(engine, "Kepler", "i", "float", "Inclination, rad.", |c: &mut KeplerChief| {
        Ok(c.elements.i)
    });
    getter!(
        engine,
        "Kepler",
        "raan",
        "float",
        "Right ascension of the ascending node, rad.",
        |c: &mut KeplerChief| { Ok(c.elements.raan) }
    );
    getter!(
        engine,
        "Kepler",
        "argp",
        "float",
        "Argument of periapsis, rad.",
        |c: &mut KeplerChief| { Ok(c.elements.argp) }
    );
    getter!(
        engine,
        "Kepler",
        "f",
        "float",
        "True anomaly at the epoch, rad.",
        |c: &mut KeplerChief| { Ok(c.elements.f) }
    );
    getter!(
        engine,
        "Kepler",
        "mu",
        "float",
        "Gravitational parameter of the body, km^3/s^2.",
        |c: &mut KeplerChief| { Ok(c.body.mu) }
    );
    getter!(
        engine,
        "Kepler",
        "j2",
        "bool",
        "Whether J2 perturbs the chief.",
        |c: &mut KeplerChief| { Ok(c.gravity.is_j2()) }
    );
    getter!(
        engine,
        "Kepler",
        "state0",
        "Vec",
        "Inertial state at the epoch [km, km/s].",
        |c: &mut KeplerChief| { Ok(Vector::from(&c.elements.to_state(c.body.mu))) }
    );
    reg!(
        engine,
        "state_at",
        ["chief: Kepler", "t: float", "Vec"],
        "Inertial chief state t seconds after the epoch (Kepler's equation, or DOP853 with J2).",
        |c: &mut KeplerChief, t: Dynamic| {
            c.state_at(chief_time(c, &t, "t")?).script().map(Vector::from)
        }
    );
    reg!(
        engine,
        "deputy",
        ["chief: Kepler", "delta: map", "Vec"],
        "Exact (nonlinear) LVLH state [km, km/s] of a deputy whose elements differ by `#{ da, \
        de, di, draan, dargp, df }` (df: true anomaly), at the epoch.",
        |c: &mut KeplerChief, delta: Map| {
            let d = delta_from(&delta)?;
            deputy_lvlh_at_epoch(&c.gravity, &c.elements, &d).script().map(Vector::from)
        }
    );
    reg!(
        engine,
        "deputy",
        ["chief: Kepler", "delta: map", "t: float", "Vec"],
        "Exact LVLH state of the deputy t seconds after the epoch, both orbits propagated \
        (two-body or J2).",
        |c: &mut KeplerChief, delta: Map, t: Dynamic| {
            let d = delta_from(&delta)?;
            let t = chief_time(c, &t, "t")?;
            oe_diff::truth(c, &d, t)
                .and_then(|truth| truth.relative_at(t))
                .script()
                .map(Vector::from)
        }
    );
    reg!(
        engine,
        "propagate",
        ["chief: Kepler", "x0: Vec", "options: map", "map"],
        PROPAGATE_DOC,
        |c: &mut KeplerChief, x0: Dynamic, options: Map| propagate_span(c, &x0, &options)
    );
    reg!(
        engine,
        "propagate",
        ["chief: Kepler", "x0: Vec", "t: float", "map"],
        "Nonlinear relative motion of a deputy from its LVLH state x0 at the epoch to time t \
        (s), in the chief's gravity: #{ t, state (Vec, LVLH at t), stm (Mat, the linear STM \
        Phi(t, 0)) } (the sampled form: propagate(chief, x0, #{ from, to, points })).",
        |c: &mut KeplerChief, x0: Dynamic, t: Dynamic| {
            let t = chief_time(c, &t, "t")?;
            let x0 = super::modes::six(&x0, "x0")?;
            let motion = c.relative_motion(&x0, 0.0, t, 2).script()?;
            let mut m = Map::new();
            m.insert("t".into(), Dynamic::from_float(t));
            m.insert("state".into(), Dynamic::from(Vector::from(&motion.states[1])));
            m.insert("stm".into(), Dynamic::from(Matrix::from(&motion.stm[1])));
            Ok(m)
        }
    );
    reg!(
        engine,
        "stm",
        ["chief: Kepler", "t0: float", "t: float", "Mat"],
        "The LVLH linear state transition matrix Phi(t, t0) of relative motion about this chief \
        (with J2 if the chief has it).",
        |c: &mut KeplerChief, t0: Dynamic, t: Dynamic| {
            let (t0, t) = (chief_time(c, &t0, "t0")?, chief_time(c, &t, "t")?);
            let chief0 = c.state_at(t0).script()?;
            let stm =
                propagate_lvlh_stm(&c.gravity, t0, &chief0, t, &IntegrationOptions::default())
                    .script()?;
            Ok(Matrix::from(&stm.final_stm()))
        }
    );
    reg!(
        engine,
        "modes",
        ["chief: Kepler", "Modes"],
        "The chief's modes, normalised (B&S Eq. 26): the relative-orbit-element (ROE) modes, \
        well conditioned for every e in [0, 1) and every epoch, the CW modes' span at e = 0 \
        (the paper's are one option away: modes(\"spherical\"), \"cartesian\", \"cw\"). \
        `cond`, `cond_scaled` and `cancellation` report the conditioning.",
        |c: &mut KeplerChief| chief_modes(c, "auto", true, None)
    );
    reg!(
        engine,
        "modes",
        ["chief: Kepler", "kind: string", "Modes"],
        "The chief's modes of one family: \"roe\" (the default: relative orbit elements da, \
        dlambda, dex, dey, dix, diy), \"spherical\" (B&S Eq. 17-25), \"cartesian\" (Fig. 5) or \
        \"cw\" (Eq. 15), normalised (Eq. 26).",
        |c: &mut KeplerChief, kind: &str| chief_modes(c, kind, true, None)
    );
    reg!(
        engine,
        "modes",
        ["chief: Kepler", "kind: string", "options: map", "Modes"],
        "Modes with options: `normalize: false` for the unnormalised modes; `epsilon: 1e-6` \
        replaces a singular chief (e sin f0 = 0, or e = 0) by the paper's nearby chief (|e sin \
        f0| = epsilon, theta0 kept).",
        |c: &mut KeplerChief, kind: &str, options: Map| modes_with(c, kind, &options)
    );
    reg!(
        engine,
        to_string,
        ["chief: Kepler", "string"],
        "Readable summary.",
        |c: &mut KeplerChief| { Ok(describe(c)) }
    );
}

fn describe(c: &KeplerChief) -> String {
    let el = &c.elements;
    format!(
        "Kepler chief about {}{}: a = {} km, e = {}, i = {} deg, raan = {} deg, argp = {} deg, \
         f = {} deg; period = {} s",
        c.body.name,
        if c.gravity.is_j2() { " with J2" } else { "" },
        fmt_num(el.a),
        fmt_num(el.e),
        fmt_num(el.i.to_degrees()),
        fmt_num(el.raan.to_degrees()),
        fmt_num(el.argp.to_degrees()),
        fmt_num(el.f.to_degrees()),
        fmt_num(el.period(c.body.mu)),
    ) + c
        .epoch
        .map(|e| format!("; epoch {}", crate::export::epoch::text(e)))
        .unwrap_or_default()
        .as_str()
}
