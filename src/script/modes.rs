//! The script types `Modes` (any set of fundamental solutions: CW, Keplerian, Floquet) and
//! `ModalConstants` (c, 0-based: `c[0]` is c1). Constructors live with their chiefs
//! (`chief.modes()`, `orbit.modes()`); everything here works for every kind of modes.

use super::checks::fmt_num;
use super::convert::{constant_index, finite, floats, mode_number, vector, Matrix, Vector};
use super::errors::{runtime_error, IntoScript, RhaiResult};
use super::finite::{finite_components, time, MAX_PERIODS};
use super::options::{Options, POINTS};
use super::session::Session;
use crate::astro::kepler::chief::KeplerChief;
use crate::astro::modes::conditioning::{Conditioning, CANCELLATION_WARNING};
use crate::astro::modes::sweep::{sample_times, sweep};
use crate::astro::modes::FundamentalSolutions;
use crate::astro::periodic::PeriodicOrbit;
use crate::astro::Vec6;
use rhai::{Array, Dynamic, Engine, Map, INT};
use std::fmt;
use std::rc::Rc;

/// A set of six modes as scripts see it.
#[derive(Clone)]
pub struct Modes {
    /// The fundamental solutions.
    pub inner: Rc<dyn FundamentalSolutions>,
    /// What they are ("spherical Keplerian modes, normalised").
    pub label: String,
    /// Length unit of positions and of normalised constants ("km" or "LU").
    pub length_unit: &'static str,
    /// Time unit ("s" or "TU").
    pub time_unit: &'static str,
    /// Whether the modes are normalised (B&S Eq. 26): dimensionless columns, constants in
    /// the length unit.
    pub normalised: bool,
    /// The chief the modes were built for (plans refuse to fly about another one).
    pub built_for: Option<BuiltFor>,
    /// cond(Psi(t0)), unit-free cond and cancellation factor, where computed.
    pub conditioning: Option<Conditioning>,
    /// Warnings raised when the modes were built (printed once then).
    pub warnings: Vec<String>,
}

/// The chief a set of modes (and every plan made with them) belongs to.
#[derive(Debug, Clone)]
pub enum BuiltFor {
    /// A Keplerian chief: its elements at the epoch, body and epoch (its gravity may differ:
    /// a two-body plan may be flown in J2).
    Kepler(KeplerChief),
    /// A CR3BP periodic orbit; its system is `orbit.model`.
    Orbit(Rc<PeriodicOrbit>),
}

impl BuiltFor {
    /// Whether `chief` is the chief these modes were built for (same elements, body, epoch).
    pub fn is_kepler(&self, chief: &KeplerChief) -> bool {
        match self {
            BuiltFor::Kepler(c) => {
                c.elements == chief.elements && c.body.mu == chief.body.mu && c.t0 == chief.t0
            }
            BuiltFor::Orbit(_) => false,
        }
    }
}

impl Modes {
    /// Wrap a set of fundamental solutions.
    pub fn new(
        inner: Rc<dyn FundamentalSolutions>,
        label: impl Into<String>,
        (length_unit, time_unit): (&'static str, &'static str),
        normalised: bool,
    ) -> Self {
        Modes {
            inner,
            label: label.into(),
            length_unit,
            time_unit,
            normalised,
            built_for: None,
            conditioning: None,
            warnings: Vec::new(),
        }
    }

    /// The modes of `chief`, with their conditioning figures; a basis whose constants can
    /// cancel by more than [`CANCELLATION_WARNING`] for this chief warns (on stderr, once, and
    /// in `warnings`) naming `better`, the family to use instead.
    pub fn about_kepler(mut self, chief: &KeplerChief, better: &str) -> crate::astro::Result<Self> {
        let cond = Conditioning::of(self.inner.as_ref())?;
        if cond.ill_suited() {
            let w = format!(
                "{}: modal constants can cancel by a factor {} for this chief (more than \
                 {CANCELLATION_WARNING}; cond(Psi(t0)) = {}, unit-free {}); use \
                 modes(\"{better}\")",
                self.label,
                fmt_num(cond.cancellation),
                fmt_num(cond.cond),
                fmt_num(cond.cond_scaled)
            );
            eprintln!("warning: {w}");
            self.warnings.push(w);
        }
        self.conditioning = Some(cond);
        self.built_for = Some(BuiltFor::Kepler(*chief));
        Ok(self)
    }

    /// The modes of the CR3BP periodic `orbit` (plans made with them fly about it only).
    pub fn about_orbit(mut self, orbit: Rc<PeriodicOrbit>) -> Self {
        self.built_for = Some(BuiltFor::Orbit(orbit));
        self
    }

    /// A time argument: finite and within [`MAX_PERIODS`] periods of the epoch.
    pub fn time(&self, value: &Dynamic, what: &str) -> RhaiResult<f64> {
        let m = &self.inner;
        time(value, what, m.epoch(), m.period(), self.time_unit)
    }

    /// Constants as the script type.
    pub fn wrap(&self, c: Vec6) -> ModalConstants {
        ModalConstants { c, names: self.inner.names(), unit: self.length_unit }
    }
}

impl fmt::Debug for Modes {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Modes({})", self.label)
    }
}

impl fmt::Display for Modes {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let m = &self.inner;
        write!(
            f,
            "Modes: {} ({} frame, period {} {}, epoch {} {})",
            self.label,
            m.frame(),
            fmt_num(m.period()),
            self.time_unit,
            fmt_num(m.epoch()),
            self.time_unit
        )?;
        let freqs = m.frequencies();
        for (k, (kind, name)) in m.kinds().iter().zip(m.names()).enumerate() {
            write!(f, "\n  mode {}: {:<9} {}", k + 1, kind.name(), name)?;
        }
        if !freqs.is_empty() {
            let fs: Vec<String> = freqs.iter().map(|w| fmt_num(*w)).collect();
            write!(f, "\n  frequencies: {} rad/{}", fs.join(", "), self.time_unit)?;
        }
        Ok(())
    }
}

/// Modal constants c: indexable (`c[0]` is c1), printed with the mode names.
#[derive(Debug, Clone, PartialEq)]
pub struct ModalConstants {
    /// The values.
    pub c: Vec6,
    /// Names of the modes they weigh.
    pub names: [&'static str; 6],
    /// Unit ("km" when normalised about a Keplerian chief).
    pub unit: &'static str,
}

impl fmt::Display for ModalConstants {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let vals: Vec<String> = self.c.iter().map(|x| fmt_num(*x)).collect();
        write!(f, "c = ({})", vals.join(", "))?;
        if !self.unit.is_empty() {
            write!(f, " {}", self.unit)?;
        }
        Ok(())
    }
}

/// A 6-vector of constants or a state from a `ModalConstants`, `Vec` or array, finite.
pub fn six(value: &Dynamic, what: &str) -> RhaiResult<Vec6> {
    let x = match value.clone().try_cast::<ModalConstants>() {
        Some(c) => c.c,
        None => {
            let v = vector(value, what)?;
            if v.len() != 6 {
                let n = v.len();
                return Err(runtime_error(format!("{what} must have 6 components, got {n}")));
            }
            Vec6::from_iterator(v.iter().copied())
        }
    };
    finite_components(x.as_slice(), what)?;
    Ok(x)
}

/// A map of columns t, x, y, z, xdot, ydot, zdot from sampled states.
fn columns(times: &[f64], states: &[Vec6]) -> Map {
    let mut m = Map::new();
    m.insert("t".into(), floats(times.iter().copied()).into());
    for (k, name) in ["x", "y", "z", "xdot", "ydot", "zdot"].iter().enumerate() {
        m.insert((*name).into(), floats(states.iter().map(|s| s[k])).into());
    }
    m
}

/// Option keys of the sampled trajectories.
const SPAN_KEYS: [&str; 2] = ["orbits", "points"];

/// `orbits` (1; positive, at most [`MAX_PERIODS`]) and `points` (400) of a sampled
/// trajectory.
fn span(o: &Options) -> RhaiResult<(f64, usize)> {
    let orbits = o.number_or("orbits", 1.0)?;
    if !(orbits > 0.0 && orbits <= MAX_PERIODS) {
        return Err(runtime_error(format!(
            "option `orbits` = {} must be positive and at most {MAX_PERIODS:.0e}",
            fmt_num(orbits)
        )));
    }
    Ok((orbits, o.count("points", 400, POINTS)?))
}

/// x(t) = Psi(t) c on `points` samples over `orbits` periods, as columns.
fn sampled(m: &Modes, c: &Vec6, options: &Map) -> RhaiResult<Map> {
    let (orbits, points) = span(&Options::new(options, &SPAN_KEYS)?)?;
    let times = sample_times(m.inner.as_ref(), orbits, points).script()?;
    let states = times.iter().map(|t| m.inner.state(c, *t)).collect::<Result<Vec<_>, _>>();
    Ok(columns(&times, &states.script()?))
}

const TRAJECTORY_DOC: &str = "x(t) = Psi(t) c sampled over `orbits` periods from the epoch \
    (`#{ orbits: 1, points: 400 }`): a map of arrays t, x, y, z, xdot, ydot, zdot, ready for \
    `plot`.";

const MODE_TRAJECTORY_DOC: &str = "Mode k (1..6) sampled over `orbits` periods \
    (`#{ orbits: 1, points: 400 }`): a map of arrays t, x, y, z, xdot, ydot, zdot.";

const SWEEP_DOC: &str = "B&S Fig. 7-9 design sweep: vary constant `index` (0-based, 0 is c1) over \
    `values`; `rescale: true` keeps norm(c) (Fig. 8-9); `orbits` (1), `points` (400).
Returns one map per value: value, c, t, x, y, z, xdot, ydot, zdot, start (x at t0, the dot), \
    mid (x at t0 + T/2, the cross).";

/// Register `Modes` and `ModalConstants`.
pub fn register(engine: &mut Engine, _session: &Rc<Session>) {
    engine.register_type_with_name::<Modes>("Modes");
    engine.register_type_with_name::<ModalConstants>("ModalConstants");

    reg!(
        engine,
        "psi",
        ["modes: Modes", "t: float", "Mat"],
        "Psi(t): the 6x6 matrix whose column k-1 is mode k at time t.",
        |m: &mut Modes, t: Dynamic| Ok(Matrix::from(&m.inner.psi(m.time(&t, "t")?).script()?))
    );
    reg!(
        engine,
        "constants",
        ["modes: Modes", "x: Vec", "ModalConstants"],
        "Modal constants of the relative state x at the epoch.",
        |m: &mut Modes, x: Dynamic| {
            let x = six(&x, "x")?;
            m.inner.constants(&x, m.inner.epoch()).script().map(|c| m.wrap(c))
        }
    );
    reg!(
        engine,
        "constants",
        ["modes: Modes", "x: Vec", "t: float", "ModalConstants"],
        "Modal constants of the relative state x at time t: Psi(t) c = x.",
        |m: &mut Modes, x: Dynamic, t: Dynamic| {
            let x = six(&x, "x")?;
            m.inner.constants(&x, m.time(&t, "t")?).script().map(|c| m.wrap(c))
        }
    );
    reg!(
        engine,
        "state",
        ["modes: Modes", "c: ModalConstants|Vec", "t: float", "Vec"],
        "The relative state x(t) = Psi(t) c.",
        |m: &mut Modes, c: Dynamic, t: Dynamic| {
            let c = six(&c, "c")?;
            Ok(Vector::from(&m.inner.state(&c, m.time(&t, "t")?).script()?))
        }
    );
    reg!(
        engine,
        "mode",
        ["modes: Modes", "k: int", "t: float", "Vec"],
        "Mode k (1..6, numbered as in the papers) at time t.",
        |m: &mut Modes, k: INT, t: Dynamic| {
            let k = mode_number(k as f64, "k")?;
            let p = m.inner.psi(m.time(&t, "t")?).script()?;
            Ok(Vector::from(&p.column(k - 1).into_owned()))
        }
    );
    reg!(
        engine,
        "trajectory",
        ["modes: Modes", "c: ModalConstants|Vec", "options: map", "map"],
        TRAJECTORY_DOC,
        |m: &mut Modes, c: Dynamic, options: Map| sampled(m, &six(&c, "c")?, &options)
    );
    reg!(
        engine,
        "mode_trajectory",
        ["modes: Modes", "k: int", "options: map", "map"],
        MODE_TRAJECTORY_DOC,
        |m: &mut Modes, k: INT, options: Map| {
            let mut c = Vec6::zeros();
            c[mode_number(k as f64, "k")? - 1] = 1.0;
            sampled(m, &c, &options)
        }
    );
    reg!(
        engine,
        "sweep",
        ["modes: Modes", "c: ModalConstants|Vec", "options: map", "array"],
        SWEEP_DOC,
        |m: &mut Modes, c: Dynamic, options: Map| {
            let c = six(&c, "c")?;
            let o = Options::new(&options, &["orbits", "points", "index", "values", "rescale"])?;
            let (orbits, points) = span(&o)?;
            let index = o.count_opt("index", 0..=5)?;
            let index = index.ok_or_else(|| runtime_error("missing option `index` (0 is c1)"))?;
            let values = o.require("values", "(e.g. values: linspace(-10, 10, 9))")?;
            let values: Vec<f64> = vector(values, "option `values`")?.iter().copied().collect();
            finite_components(&values, "option `values`")?;
            let rescale = o.bool_or("rescale", false)?;
            let fs = m.inner.as_ref();
            let sw = sweep(fs, &c, index, &values, rescale, orbits, points).script()?;
            Ok(sw
                .curves
                .iter()
                .map(|cv| {
                    let mut map = columns(&sw.times, &cv.states);
                    map.insert("value".into(), Dynamic::from_float(cv.value));
                    map.insert("c".into(), Dynamic::from(m.wrap(cv.c)));
                    map.insert("start".into(), Dynamic::from(Vector::from(&cv.start)));
                    map.insert("mid".into(), Dynamic::from(Vector::from(&cv.mid)));
                    Dynamic::from(map)
                })
                .collect::<Array>())
        }
    );
    getter!(
        engine,
        "Modes",
        "kinds",
        "array",
        "Kind of each mode: trivial, drift, center, stable, unstable or degenerate (a Floquet \
        block near a bifurcation).",
        |m: &mut Modes| {
            Ok(m.inner
                .kinds()
                .iter()
                .map(|k| Dynamic::from(k.name().to_string()))
                .collect::<Array>())
        }
    );
    getter!(
        engine,
        "Modes",
        "names",
        "array",
        "Descriptive name of each mode.",
        |m: &mut Modes| {
            Ok(m.inner.names().iter().map(|n| Dynamic::from(n.to_string())).collect::<Array>())
        }
    );
    getter!(
        engine,
        "Modes",
        "period",
        "float",
        "The chief's period (s, or TU in the CR3BP).",
        |m: &mut Modes| { Ok(m.inner.period()) }
    );
    getter!(engine, "Modes", "epoch", "float", "The modes' epoch t0.", |m: &mut Modes| {
        Ok(m.inner.epoch())
    });
    getter!(
        engine,
        "Modes",
        "frame",
        "string",
        "Frame of the relative states (LVLH or rotating).",
        |m: &mut Modes| { Ok(m.inner.frame().to_string()) }
    );
    getter!(
        engine,
        "Modes",
        "frequencies",
        "array",
        "Frequencies of the oscillatory modes (rad per time unit).",
        |m: &mut Modes| {
            Ok(m.inner.frequencies().into_iter().map(Dynamic::from_float).collect::<Array>())
        }
    );
    let figure =
        |m: &Modes, f: fn(&Conditioning) -> f64| m.conditioning.as_ref().map_or(f64::NAN, f);
    getter!(
        engine,
        "Modes",
        "cond",
        "float",
        "cond(Psi(t0)) (2-norm, the modes' own units; NaN where not computed).",
        |m: &mut Modes| { Ok(figure(m, |c| c.cond)) }
    );
    getter!(
        engine,
        "Modes",
        "cond_scaled",
        "float",
        "cond(Psi(t0)) unit-free: in the time unit that balances its position and velocity rows.",
        |m: &mut Modes| { Ok(figure(m, |c| c.cond_scaled)) }
    );
    getter!(
        engine,
        "Modes",
        "cancellation",
        "float",
        "Cancellation factor: largest |c| over the rms size of the relative orbit it describes \
        (warned above 100).",
        |m: &mut Modes| { Ok(figure(m, |c| c.cancellation)) }
    );
    getter!(
        engine,
        "Modes",
        "warnings",
        "array",
        "Warnings raised when the modes were built (an ill-suited basis).",
        |m: &mut Modes| {
            Ok(m.warnings.iter().map(|w| Dynamic::from(w.clone())).collect::<Array>())
        }
    );
    reg!(engine, to_string, ["modes: Modes", "string"], "Readable summary.", |m: &mut Modes| {
        Ok(m.to_string())
    });

    op!(engine, get, |c: &mut ModalConstants, i: INT| Ok(c.c[constant_index(i)?]));
    op!(engine, set, |c: &mut ModalConstants, i: INT, x: f64| {
        c.c[constant_index(i)?] = finite(&Dynamic::from_float(x), &format!("c[{i}]"))?;
        Ok(())
    });
    op!(engine, set, |c: &mut ModalConstants, i: INT, x: INT| {
        c.c[constant_index(i)?] = x as f64;
        Ok(())
    });
    reg!(
        engine,
        "to_vec",
        ["c: ModalConstants", "Vec"],
        "The constants as a Vec.",
        |c: &mut ModalConstants| Ok(Vector::from(&c.c))
    );
    reg!(
        engine,
        "to_array",
        ["c: ModalConstants", "array"],
        "The constants as an array.",
        |c: &mut ModalConstants| Ok(floats(c.c.iter().copied()))
    );
    reg!(
        engine,
        "norm",
        ["c: ModalConstants", "float"],
        "Euclidean norm of c.",
        |c: &mut ModalConstants| Ok(c.c.norm())
    );
    reg!(engine, "len", ["c: ModalConstants", "int"], "Always 6.", |_c: &mut ModalConstants| {
        Ok(6 as INT)
    });
    reg!(
        engine,
        to_string,
        ["c: ModalConstants", "string"],
        "Readable text.",
        |c: &mut ModalConstants| Ok(c.to_string())
    );
    // A non-finite factor is refused, not absorbed (c / inf would be zeros).
    let scaled = |a: &ModalConstants, s: f64| -> RhaiResult<ModalConstants> {
        let s = finite(&Dynamic::from_float(s), "ModalConstants * x: the factor")?;
        Ok(ModalConstants { c: a.c * s, ..a.clone() })
    };
    op!(engine, "+", |a: &mut ModalConstants, b: Dynamic| {
        Ok(ModalConstants { c: a.c + six(&b, "ModalConstants + x")?, ..a.clone() })
    });
    op!(engine, "-", |a: &mut ModalConstants, b: Dynamic| {
        Ok(ModalConstants { c: a.c - six(&b, "ModalConstants - x")?, ..a.clone() })
    });
    op!(engine, "*", |a: &mut ModalConstants, s: f64| scaled(a, s));
    op!(engine, "*", |a: &mut ModalConstants, s: INT| scaled(a, s as f64));
    op!(engine, "*", |s: f64, a: ModalConstants| scaled(&a, s));
    op!(engine, "*", |s: INT, a: ModalConstants| scaled(&a, s as f64));
    let divided = |a: &ModalConstants, s: f64| -> RhaiResult<ModalConstants> {
        if !(s.is_finite() && s != 0.0) {
            let why =
                format!("ModalConstants / x: the divisor must be finite and nonzero, got {s}");
            return Err(runtime_error(why));
        }
        Ok(ModalConstants { c: a.c / s, ..a.clone() })
    };
    op!(engine, "/", |a: &mut ModalConstants, s: f64| divided(a, s));
    op!(engine, "/", |a: &mut ModalConstants, s: INT| divided(a, s as f64));
    op!(engine, "-", |a: &mut ModalConstants| Ok(ModalConstants { c: -a.c, ..a.clone() }));
}
