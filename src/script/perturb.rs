//! `chief.osculating(x0, #{...})`: modal constants as osculating states (B&S Eq. 29-33, 47-51;
//! Fig. 10) as the script type `ConstantsHistory`, with its statistics and CSV export (the
//! figure is `plot_constants`, [`super::figures`]).
//!
//! The history is built from the `Kepler` chief rather than from a `Modes` value: the
//! variation of parameters needs the chief the modes were built about (for A*(t), the true
//! J2 chief and the re-initialisations), and `chief.osculating` builds the modes itself
//! (`modes: "roe"` (default), `"spherical"`, `"cartesian"` or `"cw"`, normalised by Eq. 26
//! unless `normalize: false`), so
//! modes and chief cannot disagree. The constants are those of `chief.modes(kind)`.

use super::checks::fmt_num;
use super::convert::{constant_index, floats, Vector};
use super::errors::{runtime_error, IntoScript, RhaiResult};
use super::modes::{six, ModalConstants};
use super::options::{Options, POINTS};
use super::session::Session;
use crate::astro::dynamics::gravity::Gravity;
use crate::astro::dynamics::relative::TRUTH_TOLERANCE as TRUTH_TOL;
use crate::astro::integrate::Options as IntegrationOptions;
use crate::astro::kepler::chief::KeplerChief;
use crate::astro::kepler::Elements;
use crate::astro::modes::cartesian::CartesianModes;
use crate::astro::modes::cw::CwModes;
use crate::astro::modes::kepler::SphericalModes;
use crate::astro::modes::osculating::history::{self as core_history, history, HistorySpec};
use crate::astro::modes::osculating::Model;
use crate::astro::modes::roe::RoeModes;
use crate::astro::modes::{FundamentalSolutions, Normalized};
use crate::astro::{Result, Vec6};
use crate::export;
use rhai::{Array, Dynamic, Engine, Map, INT};
use std::fmt;
use std::rc::Rc;

/// The script type `ConstantsHistory`: c(t) of one model, shared cheaply between variables.
#[derive(Debug, Clone)]
pub struct ConstantsHistory(pub Rc<core_history::ConstantsHistory>);

impl fmt::Display for ConstantsHistory {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let h = &self.0;
        let span = h.times.last().map_or(0.0, |t| (t - h.t0) / h.period);
        write!(
            f,
            "ConstantsHistory: {} ({} samples over {} orbits",
            h.label,
            h.len(),
            fmt_num(span)
        )?;
        if !h.reinit.is_empty() {
            write!(f, ", {} re-initialisations", h.reinit.len())?;
        }
        write!(f, ")")?;
        let show = |c: &Vec6| c.iter().map(|x| fmt_num(*x)).collect::<Vec<_>>().join(", ");
        if let (Some(a), Some(b)) = (h.constants.first(), h.constants.last()) {
            write!(f, "\n  c(t0) = ({})\n  c(t1) = ({})", show(a), show(b))?;
        }
        Ok(())
    }
}

/// Option keys of `osculating`.
const OSCULATING_KEYS: &[&str] =
    &["model", "j2", "orbits", "points", "modes", "normalize", "reinit", "reinit_every", "tol"];

/// The reference-mode families of `osculating` (the first is the default, as for
/// `chief.modes()`).
pub const OSCULATING_MODES: [&str; 4] = ["roe", "spherical", "cartesian", "cw"];

/// Build the reference modes of a segment (the `modes` option). The CW modes solve the
/// Keplerian plant A* only about a circular chief, so they are refused for e > 0 and with
/// re-initialisations (the osculating true chief of a J2 run is eccentric); the ROE modes are
/// the CW span at e = 0 and exact for any osculating e.
fn factory(
    kind: &str,
    normalize: bool,
    mu: f64,
    chief: &Elements,
    reinit: bool,
) -> RhaiResult<impl Fn(&Elements, f64) -> Result<Box<dyn FundamentalSolutions>>> {
    if !OSCULATING_MODES.contains(&kind) {
        return Err(runtime_error(format!(
            "modes \"{kind}\" not available (known: {})",
            OSCULATING_MODES.join(", ")
        )));
    }
    if kind == "cw" && (chief.e != 0.0 || reinit) {
        return Err(runtime_error(format!(
            "modes \"cw\" solve the two-body plant only about a circular chief without \
             re-initialisation (here e = {}{}); use modes: \"roe\" (the CW span at e = 0, exact \
             for any osculating e)",
            chief.e,
            if reinit { ", with re-initialisations" } else { "" }
        )));
    }
    let kind = kind.to_string();
    Ok(move |el: &Elements, t0: f64| -> Result<Box<dyn FundamentalSolutions>> {
        fn boxed<F: FundamentalSolutions + 'static>(
            m: F,
            normalize: bool,
        ) -> Result<Box<dyn FundamentalSolutions>> {
            Ok(if normalize { Box::new(Normalized::new(m)?) } else { Box::new(m) })
        }
        match kind.as_str() {
            "roe" => {
                let m = RoeModes::new(el, mu, t0)?;
                Ok(if normalize { Box::new(m.normalized()?) } else { Box::new(m) })
            }
            "spherical" => boxed(SphericalModes::new(el, mu, t0)?, normalize),
            "cartesian" => boxed(CartesianModes::new(el, mu, t0)?, normalize),
            _ => boxed(CwModes::new(el.mean_motion(mu), t0)?, normalize),
        }
    })
}

/// `chief.osculating(x0, options)`.
fn osculating(chief: &KeplerChief, x0: &Dynamic, map: &Map) -> RhaiResult<ConstantsHistory> {
    let x0 = six(x0, "x0")?;
    let o = Options::new(map, OSCULATING_KEYS)?;
    let name = o.string_or("model", "linear")?;
    let model = Model::parse(&name).ok_or_else(|| {
        let known: Vec<&str> = Model::ALL.iter().map(|m| m.name()).collect();
        runtime_error(format!("unknown model \"{name}\" (known: {})", known.join(", ")))
    })?;
    let gravity = Gravity::of_body(&chief.body, o.bool_or("j2", chief.gravity.is_j2())?);
    let orbits = o.number_or("orbits", 1.0)?;
    if !(orbits > 0.0 && orbits <= 1000.0) {
        return Err(runtime_error(format!("orbits = {orbits} must be in (0, 1000]")));
    }
    let points = o.count("points", 400, POINTS)?;
    // The truth propagates chief and deputy at the truth tolerance; the other models
    // integrate at the integrator's default.
    let default_tol =
        if model == Model::Truth { TRUTH_TOL } else { IntegrationOptions::default().rtol };
    let tol = o.number_or("tol", default_tol)?;
    if !(tol > 0.0 && tol < 1e-3) {
        return Err(runtime_error(format!("tol = {tol} must be in (0, 1e-3)")));
    }
    let mu = chief.body.mu;
    let period = chief.elements.period(mu);
    let t_end = orbits * period;
    let mut reinit = o.numbers_opt("reinit")?.unwrap_or_default();
    if let Some(every) = o.number_opt("reinit_every")? {
        if every <= 0.0 {
            return Err(runtime_error(format!(
                "reinit_every = {every} must be a positive number of orbits"
            )));
        }
        super::limits::at_most(
            "reinit_every segments",
            (orbits / every).ceil() as usize,
            super::limits::MAX_SEGMENTS,
            "segments",
        )?;
        let mut k = 1.0;
        while k * every * period < t_end * (1.0 - 1e-12) {
            reinit.push(k * every * period);
            k += 1.0;
        }
    }
    let kind = o.string_or("modes", OSCULATING_MODES[0])?;
    let normalize = o.bool_or("normalize", true)?;
    let make = factory(&kind, normalize, mu, &chief.elements, !reinit.is_empty())?;
    let spec =
        HistorySpec { model, t_end, points, reinit, opts: IntegrationOptions::with_tol(tol, tol) };
    let mut h = history(&gravity, &chief.elements, 0.0, &x0, &make, &spec).script()?;
    h.label = format!("{}, {}", h.label, gravity.name());
    Ok(ConstantsHistory(Rc::new(h)))
}

fn wrap_c(h: &core_history::ConstantsHistory, c: Vec6) -> ModalConstants {
    ModalConstants { c, names: h.names, unit: "km" }
}

/// Register `osculating` and `ConstantsHistory`.
pub fn register(engine: &mut Engine, session: &Rc<Session>) {
    engine.register_type_with_name::<ConstantsHistory>("ConstantsHistory");
    reg!(
        engine,
        "osculating",
        ["chief: Kepler", "x0: Vec", "options: map", "ConstantsHistory"],
        "B&S Eq. 29-33, 47-51 (Fig. 10): modal constants c(t) of the relative state x0 (LVLH at \
        the epoch) in the chief's modes, with the chief's J2 (or `j2: true/false`).\n\
        Options: model: \"linear\" (Eq. 30 with the J2 chief, default), \"nonlinear\" (Eq. 29), \
        \"first_order\" (Eq. 50),\n\
          \"stm\" (linear STM about the true chief, mapped), \"truth\" (chief and deputy \
        propagated, c = Psi^-1 x);\n\
          orbits (1; unperturbed periods), points (400), modes (\"roe\" default, \"spherical\", \
        \"cartesian\", or \"cw\" for a circular chief), normalize (true, Eq. 26),\n\
          reinit: [t, ...] or reinit_every: k orbits (new modes from the osculating true chief, \
        c mapped across), tol (1e-12; truth 1e-13).",
        |c: &mut KeplerChief, x0: Dynamic, options: Map| osculating(c, &x0, &options)
    );
    reg!(
        engine,
        "osculating",
        ["chief: Kepler", "x0: Vec", "ConstantsHistory"],
        "Eq. 30 with the chief's J2 over one orbit, 400 samples (see the form with options).",
        |c: &mut KeplerChief, x0: Dynamic| osculating(c, &x0, &Map::new())
    );

    getter!(
        engine,
        "ConstantsHistory",
        "t",
        "array",
        "Sample times, s.",
        |h: &mut ConstantsHistory| Ok(floats(h.0.times.iter().copied()))
    );
    getter!(
        engine,
        "ConstantsHistory",
        "orbits",
        "array",
        "Sample times in reference orbits (t - t0) / T.",
        |h: &mut ConstantsHistory| Ok(floats(h.0.times.iter().map(|t| (t - h.0.t0) / h.0.period)))
    );
    getter!(
        engine,
        "ConstantsHistory",
        "c",
        "array",
        "c at every sample (ModalConstants, c[0] is c1).",
        |h: &mut ConstantsHistory| Ok(h
            .0
            .constants
            .iter()
            .map(|c| Dynamic::from(wrap_c(&h.0, *c)))
            .collect::<Array>())
    );
    getter!(
        engine,
        "ConstantsHistory",
        "first",
        "ModalConstants",
        "c at the first sample.",
        |h: &mut ConstantsHistory| Ok(wrap_c(
            &h.0,
            h.0.constants.first().copied().unwrap_or_else(Vec6::zeros)
        ))
    );
    getter!(
        engine,
        "ConstantsHistory",
        "last",
        "ModalConstants",
        "c at the last sample.",
        |h: &mut ConstantsHistory| Ok(wrap_c(
            &h.0,
            h.0.constants.last().copied().unwrap_or_else(Vec6::zeros)
        ))
    );
    getter!(
        engine,
        "ConstantsHistory",
        "model",
        "string",
        "The model: linear, nonlinear, first_order, stm, truth (\"difference\" for h1 - h2).",
        |h: &mut ConstantsHistory| Ok(h.0.model.map_or("difference", |m| m.name()).to_string())
    );
    getter!(
        engine,
        "ConstantsHistory",
        "label",
        "string",
        "What the history is (equation, gravity).",
        |h: &mut ConstantsHistory| Ok(h.0.label.clone())
    );
    getter!(
        engine,
        "ConstantsHistory",
        "period",
        "float",
        "Reference (unperturbed) period, s.",
        |h: &mut ConstantsHistory| Ok(h.0.period)
    );
    getter!(
        engine,
        "ConstantsHistory",
        "reinit",
        "array",
        "Re-initialisation times, s.",
        |h: &mut ConstantsHistory| Ok(floats(h.0.reinit.iter().copied()))
    );
    getter!(
        engine,
        "ConstantsHistory",
        "states",
        "array",
        "The relative state x = Psi c (Vec, LVLH) at every sample.",
        |h: &mut ConstantsHistory| Ok(h
            .0
            .states
            .iter()
            .map(|x| Dynamic::from(Vector::from(x)))
            .collect::<Array>())
    );
    reg!(
        engine,
        "len",
        ["h: ConstantsHistory", "int"],
        "Number of samples.",
        |h: &mut ConstantsHistory| Ok(h.0.len() as INT)
    );
    reg!(
        engine,
        "values",
        ["h: ConstantsHistory", "i: int", "array"],
        "c_i at every sample (i 0-based: 0 is c1).",
        |h: &mut ConstantsHistory, i: INT| Ok(floats(h.0.values(constant_index(i)?).script()?))
    );
    reg!(
        engine,
        "changes",
        ["h: ConstantsHistory", "i: int", "array"],
        "c_i(t) - c_i(t0) at every sample (i 0-based).",
        |h: &mut ConstantsHistory, i: INT| Ok(floats(h.0.changes(constant_index(i)?).script()?))
    );
    reg!(
        engine,
        "ranges",
        ["h: ConstantsHistory", "array"],
        "Range (max - min) of each constant over each reference orbit: one array of 6 per orbit.",
        |h: &mut ConstantsHistory| Ok(h
            .0
            .per_orbit_ranges()
            .iter()
            .map(|r| Dynamic::from(floats(r.iter().copied())))
            .collect::<Array>())
    );
    reg!(
        engine,
        "correlation",
        ["h: ConstantsHistory", "i: int", "j: int", "float"],
        "Pearson correlation of the changes of c_i and c_j (0-based; Fig. 10: c5, c6 are \
        indices 4, 5).",
        |h: &mut ConstantsHistory, i: INT, j: INT| h
            .0
            .correlation(constant_index(i)?, constant_index(j)?)
            .script()
    );
    reg!(
        engine,
        "increment_correlation",
        ["h: ConstantsHistory", "i: int", "j: int", "float"],
        "Pearson correlation of the sample-to-sample increments of c_i and c_j.",
        |h: &mut ConstantsHistory, i: INT, j: INT| h
            .0
            .increment_correlation(constant_index(i)?, constant_index(j)?)
            .script()
    );
    reg!(
        engine,
        "max_abs",
        ["h: ConstantsHistory", "array"],
        "Largest |c_i| over the samples, per constant (for differences h1 - h2).",
        |h: &mut ConstantsHistory| Ok(floats(h.0.max_abs().iter().copied()))
    );
    reg!(
        engine,
        "max_abs_change",
        ["h: ConstantsHistory", "array"],
        "Largest |c_i(t) - c_i(t0)|, per constant.",
        |h: &mut ConstantsHistory| Ok(floats(h.0.max_abs_change().iter().copied()))
    );
    reg!(
        engine,
        "to_csv",
        ["h: ConstantsHistory", "string"],
        "CSV text: header t_s,c1_km..c6_km,x_km,y_km,z_km,xdot_km_s,ydot_km_s,zdot_km_s,segment \
        and one row per sample (full precision, no comment lines).",
        |h: &mut ConstantsHistory| Ok(export::history_csv(&h.0))
    );
    reg!(
        engine,
        "write_csv",
        ["h: ConstantsHistory", "file: string", "string"],
        "Write the CSV into the output folder (`.csv` added if missing); returns the path.",
        session,
        |h: &mut ConstantsHistory, file: &str| session.write_output(
            file,
            "csv",
            export::history_csv(&h.0).as_bytes()
        )
    );
    reg!(
        engine,
        "write_json",
        ["h: ConstantsHistory", "file: string", "string"],
        "Write the history as JSON (label, units, frame, names, columns, t, constants, states, \
        segment, reinit) into the output folder; returns the path.",
        session,
        |h: &mut ConstantsHistory, file: &str| {
            let text = serde_json::to_string_pretty(&export::history_json(&h.0))
                .map_err(|e| runtime_error(e.to_string()))?;
            session.write_output(file, "json", text.as_bytes())
        }
    );
    // h1 - h2: sample by sample; h - c: a constant vector (ModalConstants, Vec or array)
    // subtracted from every sample, e.g. `h - h.first` for the changes.
    op!(engine, "-", |a: &mut ConstantsHistory, b: Dynamic| {
        if let Some(b) = b.clone().try_cast::<ConstantsHistory>() {
            return Ok(ConstantsHistory(Rc::new(a.0.difference(&b.0).script()?)));
        }
        let c = six(&b, "ConstantsHistory - c")?;
        let h = &a.0;
        Ok(ConstantsHistory(Rc::new(core_history::ConstantsHistory {
            model: None,
            label: format!("[{}] - c", h.label),
            constants: h.constants.iter().map(|x| x - c).collect(),
            ..(**h).clone()
        })))
    });
    reg!(
        engine,
        to_string,
        ["h: ConstantsHistory", "string"],
        "Readable summary.",
        |h: &mut ConstantsHistory| { Ok(h.to_string()) }
    );
}
