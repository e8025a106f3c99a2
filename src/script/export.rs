//! Results out and catalogues in: calendar epochs (`epoch("2027-03-01T12:00:00 UTC")`, the
//! `Epoch` type), trajectories with their frame (`Ephemeris`: `chief.ephemeris`,
//! `chief.ephemerides`, `orbit.ephemeris`), their writers (`write_oem`, `write_csv`,
//! `write_json`; also for families, arrays of maps and any value) and the JPL periodic-orbit
//! catalogue (`jpl_orbits`). The formats are [`crate::export`] and [`crate::import`]; every
//! file is written by [`Session::write_output`] (atomic, inside `--out`) and read by the
//! rules of `import` ([`resolver::data_file`]).

use super::convert::{floats, Matrix, Vector};
use super::errors::{runtime_error, IntoScript, RhaiResult};
use super::kepler::{chief_near_epoch, chief_time, PROPAGATE_POINTS};
use super::options::{Options, POINTS};
use super::periodic::{self, Family, Orbit};
use super::resolver::{self, ScriptPlace};
use super::session::Session;
use crate::astro::dynamics::cr3bp::Cr3bpModel;
use crate::astro::kepler::chief::{KeplerChief, Tracks};
use crate::astro::periodic::corrector::CorrectorOptions;
use crate::astro::periodic::{Hold, PeriodicOrbit, Sampling};
use crate::astro::Vec6;
use crate::export::ephemeris::{Ephemeris, Frame};
use crate::export::oem::{oem, OemMeta};
use crate::export::{self, epoch, table, Units};
use crate::import::jpl;
use hifitime::Epoch;
use rhai::{Array, Dynamic, Engine, Map, INT};
use std::cell::RefCell;
use std::rc::Rc;

/// The script type `Ephemeris`.
#[derive(Debug, Clone)]
pub struct Ephem(pub Rc<Ephemeris>);

/// An epoch from a script value: an `Epoch`, or its text (`"2027-03-01T12:00:00 UTC"`).
pub fn epoch_value(value: &Dynamic, what: &str) -> RhaiResult<Epoch> {
    if let Some(e) = value.clone().try_cast::<Epoch>() {
        return Ok(e);
    }
    if let Ok(s) = value.clone().into_immutable_string() {
        return epoch::parse(&s).map_err(|e| runtime_error(format!("{what}: {e}")));
    }
    Err(runtime_error(format!(
        "{what}: expected an Epoch (epoch(\"2027-03-01T12:00:00 UTC\")) or its text, got {}",
        value.type_name()
    )))
}

/// The inertial frame of a Keplerian chief's states: EME2000 about the Earth; about another
/// body its own (non-standard) name, since relmo's elements there are in that body's axes.
fn inertial_frame(chief: &KeplerChief) -> Frame {
    let center = chief.body.name.to_ascii_uppercase();
    let name = if chief.body.name == "earth" {
        "EME2000".into()
    } else {
        format!("RELMO_{center}_INERTIAL")
    };
    Frame::Inertial { name, center }
}

/// Option keys of the Keplerian ephemerides (those of `propagate`).
const SPAN_KEYS: [&str; 3] = ["from", "to", "points"];

fn kepler_tracks(chief: &KeplerChief, x0: &Vec6, map: &Map) -> RhaiResult<Tracks> {
    let o = Options::new(map, &SPAN_KEYS)?;
    let from = chief_near_epoch(chief, o.number_or("from", 0.0)?, "option `from`")?;
    let to = o.require("to", "(the end time in s, e.g. to: chief.period)")?;
    let to = chief_time(chief, to, "option `to`")?;
    if to <= from {
        return Err(runtime_error(format!(
            "option `to` = {to} s must be after `from` = {from} s (an ephemeris runs forward)"
        )));
    }
    let points = o.count("points", 400, PROPAGATE_POINTS)?;
    chief.tracks(x0, from, to, points).script()
}

fn ephem(
    object: &str,
    t: &[f64],
    s: Vec<Vec6>,
    units: Units,
    frame: Frame,
    e: Option<Epoch>,
) -> Ephem {
    Ephem(Rc::new(Ephemeris {
        object: object.to_string(),
        times: t.to_vec(),
        states: s,
        units,
        frame,
        epoch: e,
    }))
}

const EPHEMERIDES_DOC: &str = "The chief and a deputy with LVLH state x0 [km, km/s] at `from`, \
    propagated together in the chief's gravity (as `propagate`: DOP853, 1e-13) over #{ from \
    (default 0), to (s, required), points (400) }: #{ chief, deputy (both inertial: EME2000 \
    about the Earth, km, km/s), relative (the deputy in the chief's LVLH frame) }, each an \
    Ephemeris carrying the chief's epoch.";

fn orbit_ephemeris(o: &Orbit, map: &Map) -> RhaiResult<Ephem> {
    let op = Options::new(map, &["points", "epoch"])?;
    let points = op.count("points", 200, POINTS)?;
    let e = op.get("epoch").map(|v| epoch_value(v, "option `epoch`")).transpose()?;
    let orbit = &o.0;
    let samples = orbit.samples(points, Sampling::UniformTime).script()?;
    let m = &orbit.model;
    let frame = Frame::Rotating {
        system: m.system.name.to_string(),
        primaries: m.system.primaries.map(str::to_string),
        mu: m.mu(),
        lu_km: m.lu(),
        tu_s: m.tu(),
    };
    let t: Vec<f64> = samples.iter().map(|(t, _)| *t).collect();
    let s: Vec<Vec6> = samples.iter().map(|(_, x)| *x).collect();
    Ok(ephem(&orbit.label(), &t, s, Units::CR3BP, frame, e))
}

/// A JSON value of a script value: numbers (finite), strings, booleans, arrays, maps, `Vec`,
/// `Mat` (rows), `Epoch` (its text), `()` (null). `place` names where a refused value sits.
pub fn json_of(value: &Dynamic, place: &str, depth: usize) -> RhaiResult<serde_json::Value> {
    use serde_json::Value;
    if depth > 32 {
        return Err(runtime_error(format!("{place}: nested too deeply for JSON")));
    }
    let finite = |x: f64, place: &str| -> RhaiResult<Value> {
        if x.is_finite() {
            Ok(x.into())
        } else {
            Err(runtime_error(format!("{place} = {x}: JSON has no NaN or infinity")))
        }
    };
    if value.is_unit() {
        return Ok(Value::Null);
    }
    if let Ok(x) = value.as_float() {
        return finite(x, place);
    }
    if let Ok(i) = value.as_int() {
        return Ok(i.into());
    }
    if let Ok(b) = value.as_bool() {
        return Ok(b.into());
    }
    if value.is_string() {
        return Ok(value.clone().into_string().unwrap_or_default().into());
    }
    if let Some(a) = value.read_lock::<Array>() {
        return a
            .iter()
            .enumerate()
            .map(|(k, v)| json_of(v, &format!("{place}[{k}]"), depth + 1))
            .collect::<RhaiResult<Vec<_>>>()
            .map(Value::Array);
    }
    if let Some(m) = value.read_lock::<Map>() {
        let mut out = serde_json::Map::new();
        for (k, v) in m.iter() {
            out.insert(k.to_string(), json_of(v, &format!("{place}.{k}"), depth + 1)?);
        }
        return Ok(Value::Object(out));
    }
    if let Some(v) = value.read_lock::<Vector>() {
        return v
            .0
            .iter()
            .enumerate()
            .map(|(k, x)| finite(*x, &format!("{place}[{k}]")))
            .collect::<RhaiResult<Vec<_>>>()
            .map(Value::Array);
    }
    if let Some(m) = value.read_lock::<Matrix>() {
        return (0..m.0.nrows())
            .map(|i| {
                (0..m.0.ncols())
                    .map(|j| finite(m.0[(i, j)], &format!("{place}[{i}][{j}]")))
                    .collect::<RhaiResult<Vec<_>>>()
                    .map(Value::Array)
            })
            .collect::<RhaiResult<Vec<_>>>()
            .map(Value::Array);
    }
    if let Some(e) = value.read_lock::<Epoch>() {
        return Ok(epoch::text(*e).into());
    }
    Err(runtime_error(format!(
        "{place}: a {} cannot be written as JSON (numbers, strings, booleans, arrays, maps, Vec, \
         Mat, Epoch can; write a Family or Ephemeris with its own write_json)",
        value.type_name()
    )))
}

/// A CSV cell of a script value: a number ([`table::number`]), an integer, a boolean (1 or 0)
/// or a string.
fn cell(value: &Dynamic, place: &str) -> RhaiResult<String> {
    if let Ok(x) = value.as_float() {
        if !x.is_finite() {
            return Err(runtime_error(format!("{place} = {x}: not finite")));
        }
        return Ok(table::number(x));
    }
    if let Ok(i) = value.as_int() {
        return Ok(i.to_string());
    }
    if let Ok(b) = value.as_bool() {
        return Ok(if b { "1" } else { "0" }.into());
    }
    if value.is_string() {
        return Ok(value.clone().into_string().unwrap_or_default());
    }
    Err(runtime_error(format!(
        "{place}: a {} is not a CSV cell (numbers, integers, booleans and strings are)",
        value.type_name()
    )))
}

/// CSV of an array of maps with the same keys: the columns are `columns` when given, else the
/// first map's keys (sorted, as rhai keeps them).
fn rows_csv(rows: &Array, columns: Option<Vec<String>>) -> RhaiResult<String> {
    let first = rows
        .first()
        .ok_or_else(|| runtime_error("the array is empty: a CSV needs at least one row"))?;
    let first = first.read_lock::<Map>().ok_or_else(|| {
        runtime_error(format!("row 0 is a {}: write_csv takes an array of maps", first.type_name()))
    })?;
    let header: Vec<String> =
        columns.unwrap_or_else(|| first.keys().map(|k| k.to_string()).collect());
    drop(first);
    if header.is_empty() {
        return Err(runtime_error("no columns: the maps have no keys"));
    }
    let mut out = Vec::with_capacity(rows.len());
    for (r, row) in rows.iter().enumerate() {
        let map = row.read_lock::<Map>().ok_or_else(|| {
            runtime_error(format!(
                "row {r} is a {}: write_csv takes an array of maps",
                row.type_name()
            ))
        })?;
        if map.len() != header.len() {
            let keys: Vec<&str> = map.keys().map(|k| k.as_str()).collect();
            return Err(runtime_error(format!(
                "row {r} has the keys [{}], not the {} columns [{}]",
                keys.join(", "),
                header.len(),
                header.join(", ")
            )));
        }
        let cells = header
            .iter()
            .map(|k| {
                let v = map.get(k.as_str()).ok_or_else(|| {
                    runtime_error(format!(
                        "row {r} has no key `{k}` (columns: {})",
                        header.join(", ")
                    ))
                })?;
                cell(v, &format!("row {r}, `{k}`"))
            })
            .collect::<RhaiResult<Vec<_>>>()?;
        out.push(cells);
    }
    Ok(table::csv_cells(&header, out))
}

fn pretty(j: &serde_json::Value) -> RhaiResult<String> {
    serde_json::to_string_pretty(j).map_err(|e| runtime_error(e.to_string()))
}

fn strings(value: &Dynamic, what: &str) -> RhaiResult<Vec<String>> {
    if value.is_string() {
        return Ok(vec![value.clone().into_string().unwrap_or_default()]);
    }
    let a = value.read_lock::<Array>().ok_or_else(|| {
        runtime_error(format!("{what}: expected a string or an array of strings"))
    })?;
    a.iter()
        .map(|v| {
            v.clone().into_string().map_err(|_| {
                runtime_error(format!("{what}: expected strings, got a {}", v.type_name()))
            })
        })
        .collect()
}

const OEM_KEYS: [&str; 8] = [
    "object_name",
    "object_id",
    "center",
    "frame",
    "originator",
    "epoch",
    "comment",
    "creation_date",
];

const OEM_DOC: &str = "Write a CCSDS OEM (KVN, version 2.0) of the ephemeris into the output \
    folder (`.oem` added if missing); returns the path. Options: object_name (default the \
    ephemeris's object), object_id (default object_name), center (CENTER_NAME), frame \
    (REF_FRAME), originator (\"relmo\"), epoch (of t = 0 when the ephemeris has none), comment \
    (a string or an array of header COMMENT lines), creation_date (default now, UTC). Data \
    lines are `epoch x y z vx vy vz` in km and km/s, epochs in the epoch's TIME_SYSTEM. \
    Frames: Keplerian states in EME2000 centred on EARTH; relative motion in RELMO_LVLH \
    centred on the chief and CR3BP states in RELMO_CR3BP_ROTATING centred on the barycentre \
    (dimensional with the system's LU and TU), both stated in COMMENT lines as not CCSDS \
    frames, with their definitions. An empty ephemeris or one without an epoch is refused.";

fn write_oem(session: &Session, e: &Ephemeris, file: &str, map: &Map) -> RhaiResult<String> {
    let o = Options::new(map, &OEM_KEYS)?;
    let object_name = o.string_opt("object_name")?.unwrap_or_else(|| e.object.clone());
    let object_id = o.string_opt("object_id")?.unwrap_or_else(|| object_name.clone());
    let creation = match o.get("creation_date") {
        Some(v) => epoch_value(v, "option `creation_date`")?,
        None => Epoch::now().map_err(|e| runtime_error(format!("the clock: {e}")))?,
    };
    let meta = OemMeta {
        object_name,
        object_id,
        center_name: o.string_opt("center")?,
        ref_frame: o.string_opt("frame")?,
        originator: o.string_or("originator", "relmo")?,
        creation,
        epoch: o.get("epoch").map(|v| epoch_value(v, "option `epoch`")).transpose()?,
        comments: o
            .get("comment")
            .map(|v| strings(v, "option `comment`"))
            .transpose()?
            .unwrap_or_default(),
    };
    let text = oem(e, &meta).map_err(|err| runtime_error(err.to_string()))?;
    session.write_output(file, "oem", text.as_bytes())
}

/// The known system whose mu, LU and TU match the catalogue's (so that its primaries and radii
/// are known), else a custom one with the catalogue's units and P2's radius.
fn catalogue_system(c: &jpl::Catalogue) -> RhaiResult<Cr3bpModel> {
    use crate::astro::constants::CR3BP_SYSTEMS;
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs();
    if let Some(s) = CR3BP_SYSTEMS
        .iter()
        .find(|s| close(s.mu, c.mass_ratio) && close(s.lu, c.lunit) && close(s.tu, c.tunit))
    {
        return Cr3bpModel::from_system(*s).script();
    }
    let radii = [0.0, c.radius_secondary.unwrap_or(0.0)];
    Cr3bpModel::custom_with_radii(c.mass_ratio, c.lunit, c.tunit, radii).script()
}

const JPL_DOC: &str = "Read a file saved from JPL's Three-Body Periodic Orbits API (its JSON: \
    signature, system with mass_ratio, lunit, tunit, fields, data rows of x, y, z, vx, vy, vz, \
    jacobi, period, stability) next to the script (the rules of `import`: a plain relative \
    name, no `..`). Returns an array of Orbit of that system (the named system when mass \
    ratio and units match one, e.g. earth-moon-jpl; else a custom one), each corrected from \
    the row's state and period (holding the period) and keeping the published values in \
    `orbit.published` (#{ period (TU), period_days, jacobi, stability, state }). A file \
    not in that format is refused naming the field and the row.";

fn jpl_orbits(place: &ScriptPlace, name: &str) -> RhaiResult<Array> {
    let path = resolver::data_file(place, name).map_err(runtime_error)?;
    let text = super::engine::read_source(&path)
        .map_err(|e| runtime_error(format!("cannot read {}: {e}", path.display())))?;
    let cat = jpl::parse(&text).map_err(|e| runtime_error(format!("{name}: {e}")))?;
    let model = catalogue_system(&cat)?;
    let mut out = Array::with_capacity(cat.rows.len());
    for (k, row) in cat.rows.iter().enumerate() {
        let corrected = PeriodicOrbit::correct_to(
            model,
            &row.state,
            row.period,
            Hold::Period,
            None,
            &CorrectorOptions::default(),
        )
        .map_err(|e| {
            runtime_error(format!("{name}: data row {}: the correction failed: {e}", k + 1))
        })?;
        let mut o = periodic::orbit(corrected);
        o.1 = Some(Rc::new(*row));
        out.push(Dynamic::from(o));
    }
    Ok(out)
}

fn published_map(o: &Orbit) -> Dynamic {
    let Some(row) = &o.1 else { return Dynamic::UNIT };
    let mut m = Map::new();
    m.insert("period".into(), Dynamic::from_float(row.period));
    m.insert("period_days".into(), Dynamic::from_float(o.0.model.tu_to_days(row.period)));
    m.insert("jacobi".into(), Dynamic::from_float(row.jacobi));
    m.insert("stability".into(), Dynamic::from_float(row.stability));
    m.insert("state".into(), Dynamic::from(Vector::from(&row.state)));
    Dynamic::from_map(m)
}

/// Register the epoch, ephemeris, writer and catalogue functions.
pub fn register(engine: &mut Engine, session: &Rc<Session>, place: &Rc<RefCell<ScriptPlace>>) {
    register_epoch(engine);
    register_ephemeris(engine, session);
    register_writers(engine, session);
    let place = place.clone();
    reg!(engine, "jpl_orbits", ["file: string", "array"], JPL_DOC, |file: &str| {
        jpl_orbits(&place.borrow(), file)
    });
    getter!(
        engine,
        "Orbit",
        "published",
        "map",
        "The catalogue row an orbit read by jpl_orbits was corrected from: #{ period (TU), \
        period_days, jacobi, stability (the catalogue's index), state (Vec) }; () for other \
        orbits.",
        |o: &mut Orbit| { Ok(published_map(o)) }
    );
}

fn register_epoch(engine: &mut Engine) {
    engine.register_type_with_name::<Epoch>("Epoch");
    reg!(
        engine,
        "epoch",
        ["text: string", "Epoch"],
        "A calendar epoch: epoch(\"2027-03-01T12:00:00 UTC\") or \"... TDB\" (also TAI, TT, \
        GPS; a space or T between date and time, up to 9 fractional digits). The time scale is \
        required. Leap seconds and scale conversions are hifitime's; e + t (s) is the epoch t \
        seconds later (elapsed SI seconds for UTC, leap seconds counted), e1 - e2 the seconds \
        between two epochs (in any scales).",
        |text: &str| epoch::parse(text).map_err(|e| runtime_error(e.to_string()))
    );
    reg!(
        engine,
        to_string,
        ["e: Epoch", "string"],
        "The epoch as text in its scale.",
        |e: &mut Epoch| { Ok(epoch::text(*e)) }
    );
    getter!(
        engine,
        "Epoch",
        "scale",
        "string",
        "Its time scale (UTC, TAI, TT, TDB, GPS).",
        |e: &mut Epoch| { Ok(epoch::scale_name(e.time_scale).unwrap_or("?").to_string()) }
    );
    getter!(
        engine,
        "Epoch",
        "leap_seconds",
        "float",
        "TAI - UTC at the epoch, s (the leap seconds hifitime knows; 37 since 2017).",
        |e: &mut Epoch| { Ok(e.leap_seconds(true).unwrap_or(0.0)) }
    );
    reg!(
        engine,
        "in_scale",
        ["e: Epoch", "scale: string", "Epoch"],
        "The same instant written in another time scale: epoch(\"2027-03-01T12:00:00 \
        UTC\").in_scale(\"TDB\") is 2027-03-01T12:01:09.185... TDB.",
        |e: &mut Epoch, scale: &str| {
            let ts = epoch::SCALES
                .iter()
                .find(|(n, _)| n.eq_ignore_ascii_case(scale))
                .map(|(_, s)| *s)
                .ok_or_else(|| {
                    let known: Vec<&str> = epoch::SCALES.iter().map(|(n, _)| *n).collect();
                    runtime_error(format!(
                        "unknown time scale \"{scale}\" (known: {})",
                        known.join(", ")
                    ))
                })?;
            Ok(e.to_time_scale(ts))
        }
    );
    op!(engine, "+", |e: Epoch, t: f64| Ok(epoch::at(e, finite_offset(t)?)));
    op!(engine, "+", |e: Epoch, t: INT| Ok(epoch::at(e, finite_offset(t as f64)?)));
    op!(engine, "-", |e: Epoch, t: f64| Ok(epoch::at(e, -finite_offset(t)?)));
    op!(engine, "-", |e: Epoch, t: INT| Ok(epoch::at(e, -finite_offset(t as f64)?)));
    op!(engine, "-", |a: Epoch, b: Epoch| Ok(epoch::seconds_between(a, b)));
    op!(engine, "==", |a: Epoch, b: Epoch| Ok(epoch::seconds_between(a, b) == 0.0));
}

/// Offsets from an epoch: finite and within about 3000 years (hifitime's range is wider; the
/// leap-second table and TDB are not).
fn finite_offset(t: f64) -> RhaiResult<f64> {
    const MAX: f64 = 1e11;
    if t.is_finite() && t.abs() <= MAX {
        Ok(t)
    } else {
        Err(runtime_error(format!("Epoch + t: t = {t} s must be finite and within {MAX:e} s")))
    }
}

fn register_ephemeris(engine: &mut Engine, session: &Rc<Session>) {
    let _ = session;
    engine.register_type_with_name::<Ephem>("Ephemeris");
    reg!(
        engine,
        "with_epoch",
        ["chief: Kepler", "epoch: Epoch", "Kepler"],
        "The chief with a calendar epoch for t = 0 (an Epoch or its text); times stay seconds \
        from it. Also kepler(#{ ..., epoch: epoch(\"2027-03-01T12:00:00 UTC\") }).",
        |c: &mut KeplerChief, e: Dynamic| Ok(c.with_epoch(epoch_value(&e, "epoch")?))
    );
    getter!(
        engine,
        "Kepler",
        "epoch",
        "Epoch",
        "The calendar epoch of t = 0, or () when the chief has none.",
        |c: &mut KeplerChief| { Ok(c.epoch.map_or(Dynamic::UNIT, Dynamic::from)) }
    );
    reg!(
        engine,
        "ephemeris",
        ["chief: Kepler", "options: map", "Ephemeris"],
        "The chief's inertial states (EME2000 about the Earth, km, km/s) over #{ from (0), to \
        (s, required), points (400) }, propagated in its gravity, with its epoch: for \
        write_oem, write_csv, write_json.",
        |c: &mut KeplerChief, opts: Map| {
            let tr = kepler_tracks(c, &Vec6::zeros(), &opts)?;
            Ok(ephem("chief", &tr.times, tr.chief, Units::KEPLER, inertial_frame(c), c.epoch))
        }
    );
    reg!(
        engine,
        "ephemerides",
        ["chief: Kepler", "x0: Vec", "options: map", "map"],
        EPHEMERIDES_DOC,
        |c: &mut KeplerChief, x0: Dynamic, opts: Map| {
            let x0 = super::modes::six(&x0, "x0")?;
            let tr = kepler_tracks(c, &x0, &opts)?;
            let lvlh = Frame::Lvlh { chief: "CHIEF".into() };
            let mut m = Map::new();
            let (t, e) = (&tr.times, c.epoch);
            let f = inertial_frame(c);
            m.insert(
                "chief".into(),
                Dynamic::from(ephem("chief", t, tr.chief, Units::KEPLER, f.clone(), e)),
            );
            m.insert(
                "deputy".into(),
                Dynamic::from(ephem("deputy", t, tr.deputy, Units::KEPLER, f, e)),
            );
            let rel = ephem("deputy relative to chief", t, tr.relative, Units::KEPLER, lvlh, e);
            m.insert("relative".into(), Dynamic::from(rel));
            Ok(m)
        }
    );
    reg!(
        engine,
        "ephemeris",
        ["orbit: Orbit", "options: map", "Ephemeris"],
        "One period of the orbit in its system's rotating frame (LU, TU; OEM converts to km, s) \
        at #{ points (200) } evenly spaced times, with #{ epoch } (an Epoch or its text) for \
        t = 0 when it is to go to an OEM.",
        |o: &mut Orbit, opts: Map| orbit_ephemeris(o, &opts)
    );
    reg!(
        engine,
        "with_epoch",
        ["ephemeris: Ephemeris", "epoch: Epoch", "Ephemeris"],
        "The same ephemeris with a calendar epoch for t = 0.",
        |e: &mut Ephem, ep: Dynamic| {
            let mut x = (*e.0).clone();
            x.epoch = Some(epoch_value(&ep, "epoch")?);
            Ok(Ephem(Rc::new(x)))
        }
    );
    getter!(engine, "Ephemeris", "len", "int", "Number of samples.", |e: &mut Ephem| {
        Ok(e.0.len() as INT)
    });
    getter!(
        engine,
        "Ephemeris",
        "t",
        "array",
        "Sample times (s, or TU in the CR3BP).",
        |e: &mut Ephem| { Ok(floats(e.0.times.iter().copied())) }
    );
    getter!(
        engine,
        "Ephemeris",
        "states",
        "array",
        "States (Vec) in the ephemeris's units and frame.",
        |e: &mut Ephem| {
            Ok(e.0.states.iter().map(|x| Dynamic::from(Vector::from(x))).collect::<Array>())
        }
    );
    getter!(engine, "Ephemeris", "object", "string", "What the states are of.", |e: &mut Ephem| {
        Ok(e.0.object.clone())
    });
    getter!(
        engine,
        "Ephemeris",
        "frame",
        "string",
        "The frame's name (EME2000, LVLH, CR3BP rotating (barycentric)).",
        |e: &mut Ephem| { Ok(e.0.frame.name()) }
    );
    getter!(
        engine,
        "Ephemeris",
        "frame_definition",
        "string",
        "The frame's definition in words.",
        |e: &mut Ephem| { Ok(e.0.frame.definition()) }
    );
    getter!(
        engine,
        "Ephemeris",
        "epoch",
        "Epoch",
        "The calendar epoch of t = 0, or ().",
        |e: &mut Ephem| { Ok(e.0.epoch.map_or(Dynamic::UNIT, Dynamic::from)) }
    );
    reg!(engine, to_string, ["e: Ephemeris", "string"], "Readable summary.", |e: &mut Ephem| {
        let x = &e.0;
        Ok(format!(
            "Ephemeris of {}: {} samples over [{}, {}] {} in {}{}",
            x.object,
            x.len(),
            x.times.first().copied().unwrap_or(0.0),
            x.times.last().copied().unwrap_or(0.0),
            x.units.time,
            x.frame.name(),
            x.epoch.map(|ep| format!(", epoch {}", epoch::text(ep))).unwrap_or_default()
        ))
    });
}

fn register_writers(engine: &mut Engine, session: &Rc<Session>) {
    reg!(
        engine,
        "write_oem",
        ["ephemeris: Ephemeris", "file: string", "options: map", "string"],
        OEM_DOC,
        session,
        |e: &mut Ephem, file: &str, opts: Map| { write_oem(&session, &e.0, file, &opts) }
    );
    reg!(
        engine,
        "write_oem",
        ["ephemeris: Ephemeris", "file: string", "string"],
        "write_oem with the default options.",
        session,
        |e: &mut Ephem, file: &str| { write_oem(&session, &e.0, file, &Map::new()) }
    );
    reg!(
        engine,
        "write_csv",
        ["ephemeris: Ephemeris", "file: string", "string"],
        "Write the samples as CSV (header t_s,x_km,y_km,z_km,vx_km_s,vy_km_s,vz_km_s, or \
        t_tu,x_lu,..,vx_lu_tu in the CR3BP; full precision; no comment lines: the frame and \
        epoch are in write_json's file); returns the path.",
        session,
        |e: &mut Ephem, file: &str| {
            if e.0.is_empty() {
                return Err(runtime_error("the ephemeris is empty"));
            }
            session.write_output(file, "csv", e.0.csv().as_bytes())
        }
    );
    reg!(
        engine,
        "write_json",
        ["ephemeris: Ephemeris", "file: string", "string"],
        "Write the ephemeris as JSON: object, frame, frame_definition, units, epoch, \
        time_scale, columns, t, states (and system, mu, lu_km, tu_s in the CR3BP).",
        session,
        |e: &mut Ephem, file: &str| session.write_output(
            file,
            "json",
            pretty(&e.0.json())?.as_bytes()
        )
    );
    reg!(
        engine,
        "write_csv",
        ["family: Family", "file: string", "string"],
        "Write the family as CSV, one row per member: index, period_tu, period_days, jacobi, \
        x0_lu..vz0_lu_tu (epoch state, rotating frame), stability1, stability2, stable (1/0), \
        perilune_km, amplitude_km.",
        session,
        |f: &mut Family, file: &str| session.write_output(
            file,
            "csv",
            export::family_csv(&f.0).as_bytes()
        )
    );
    reg!(
        engine,
        "write_json",
        ["family: Family", "file: string", "string"],
        "Write the family as JSON: system (name, mu, lu_km, tu_s), start, end, complete, \
        units, frame, columns and rows (as write_csv).",
        session,
        |f: &mut Family, file: &str| session.write_output(
            file,
            "json",
            pretty(&export::family_json(&f.0))?.as_bytes()
        )
    );
    reg!(
        engine,
        "write_csv",
        ["rows: array", "file: string", "string"],
        "Write an array of maps with the same keys as CSV: one header row of the keys \
        (sorted; name them with their units, e.g. t_s, dv_mps), one row per map; numbers at \
        full precision, booleans as 1/0. Returns the path.",
        session,
        |rows: Array, file: &str| session.write_output(
            file,
            "csv",
            rows_csv(&rows, None)?.as_bytes()
        )
    );
    reg!(
        engine,
        "write_csv",
        ["rows: array", "file: string", "columns: array", "string"],
        "write_csv of an array of maps with the columns in the order given.",
        session,
        |rows: Array, file: &str, columns: Array| {
            let cols = strings(&Dynamic::from(columns), "columns")?;
            session.write_output(file, "csv", rows_csv(&rows, Some(cols))?.as_bytes())
        }
    );
    reg!(
        engine,
        "write_json",
        ["value: ?", "file: string", "string"],
        "Write any value (numbers, strings, booleans, arrays, maps, Vec, Mat, Epoch) as JSON; \
        returns the path. Give a map its own `units` and `frame` keys, or use the three-argument \
        form.",
        session,
        |value: Dynamic, file: &str| {
            session.write_output(file, "json", pretty(&json_of(&value, "value", 0)?)?.as_bytes())
        }
    );
    reg!(
        engine,
        "write_json",
        ["value: ?", "file: string", "meta: map", "string"],
        "Write #{ units, frame, ... (the meta map's keys), data: value } as JSON; `units` and \
        `frame` are required in `meta`.",
        session,
        |value: Dynamic, file: &str, meta: Map| {
            for k in ["units", "frame"] {
                if !meta.contains_key(k) {
                    return Err(runtime_error(format!(
                        "meta: missing `{k}` (e.g. #{{ units: #{{ t: \"s\" }}, frame: \"LVLH\" }})"
                    )));
                }
            }
            if meta.contains_key("data") {
                return Err(runtime_error("meta: `data` is where the value goes"));
            }
            let mut j = json_of(&Dynamic::from_map(meta), "meta", 0)?;
            j["data"] = json_of(&value, "value", 0)?;
            session.write_output(file, "json", pretty(&j)?.as_bytes())
        }
    );
}
