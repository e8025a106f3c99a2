//! Elliott & Bosanac geometric relative elements: `orbit.geometric(...)` (the `Geometric`
//! type), `orbit.elements(x, t)` / `orbit.state_from_elements(el, t)`, the `ElementSet` type
//! and natural motion `g.natural(#{...})`. Transfers `g.shoot(#{...})` are [`super::transfer`].
//!
//! Everything is nondimensional as in the rest of the CR3BP surface (LU, TU, rad; states are
//! LVLH relative states q = (rho, rho')); printing converts to km, m/s, rad/s. Times are
//! measured from the orbit's epoch (`orbit.state0`).

use super::checks::fmt_num;
use super::convert::{finite, Matrix, Vector};
use super::errors::{runtime_error, IntoScript, RhaiResult};
use super::finite::{finite_state, near_epoch, time, MAX_PERIODS};
use super::options::{count, Options, POINTS};
use super::periodic::Orbit;
use super::session::Session;
use crate::astro::dynamics::cr3bp::Cr3bpModel;
use crate::astro::elements::geometric::{
    self as geometric, Axis, GeometricElements, ModeChoice, Nonsingular,
};
use crate::astro::Vec6;
use rhai::{Array, Dynamic, Engine, Map};
use std::rc::Rc;

/// The script type `Geometric`: the element set of one orbit and oscillatory mode.
#[derive(Debug, Clone)]
pub struct Geometric {
    /// The element set.
    pub ge: Rc<GeometricElements>,
    /// Units of the system.
    pub model: Cr3bpModel,
}

impl Geometric {
    /// A time argument in TU from the orbit's epoch: finite, within
    /// [`MAX_PERIODS`] periods of it.
    fn time(&self, value: &Dynamic, what: &str) -> RhaiResult<f64> {
        time(value, what, 0.0, self.ge.period(), "TU")
    }

    /// [`Geometric::time`] for a number already read.
    fn near_epoch(&self, t: f64, what: &str) -> RhaiResult<f64> {
        near_epoch(t, what, 0.0, self.ge.period(), "TU")
    }
}

/// The script type `ElementSet`: elements at one time, stored non-singular (so eps = 0 is
/// representable); the geometric getters error at eps = 0.
#[derive(Debug, Clone, Copy)]
pub struct ElementSet {
    /// The non-singular elements.
    pub w: Nonsingular,
    /// Length unit, km.
    pub lu: f64,
    /// Time unit, s.
    pub tu: f64,
}

/// The element set of `orbit` for `choice`, built once per orbit and mode for the session.
fn geometric_of(session: &Session, orbit: &Orbit, choice: ModeChoice) -> RhaiResult<Geometric> {
    let o = &orbit.0;
    let mut key = [0; 9];
    key[..3].copy_from_slice(&[o.model.mu().to_bits(), o.period.to_bits(), choice as u64]);
    for (k, x) in key[3..].iter_mut().zip(o.state0.iter()) {
        *k = x.to_bits();
    }
    let ge = session.geometric(key, || Ok(Rc::new(GeometricElements::new(o, choice).script()?)))?;
    Ok(Geometric { ge, model: o.model })
}

fn geometric_opts(session: &Session, orbit: &Orbit, opts: &Map) -> RhaiResult<Geometric> {
    let o = Options::new(opts, &["mode"])?;
    let choice = ModeChoice::parse(&o.string_or("mode", "default")?).script()?;
    geometric_of(session, orbit, choice)
}

const GEOMETRIC_KEYS: [&str; 6] = ["h", "eps", "theta", "hdot", "epsdot", "thetadot"];
const NONSINGULAR_KEYS: [&str; 6] = ["h", "alpha", "beta", "hdot", "alphadot", "betadot"];

/// Elements from an `ElementSet` or a map of either set (missing entries are 0).
pub(super) fn elements_arg(value: &Dynamic, what: &str) -> RhaiResult<Nonsingular> {
    if let Some(e) = value.clone().try_cast::<ElementSet>() {
        return Ok(e.w);
    }
    let Some(map) = value.clone().try_cast::<Map>() else {
        return Err(runtime_error(format!(
            "{what} must be an ElementSet or a map #{{ h, eps, theta, hdot, epsdot, thetadot }} \
             or #{{ h, alpha, beta, hdot, alphadot, betadot }}, got {}",
            value.type_name()
        )));
    };
    let geo = map.keys().any(|k| matches!(k.as_str(), "eps" | "theta" | "epsdot" | "thetadot"));
    let non = map.keys().any(|k| matches!(k.as_str(), "alpha" | "beta" | "alphadot" | "betadot"));
    if geo && non {
        return Err(runtime_error(format!(
            "{what}: give either (eps, theta) elements or non-singular (alpha, beta), not both"
        )));
    }
    let keys: &[&str] = if non { &NONSINGULAR_KEYS } else { &GEOMETRIC_KEYS };
    let o = Options::within(&map, what, keys)?;
    let mut v = Vec6::zeros();
    for (i, k) in keys.iter().enumerate() {
        v[i] = o.number_or(k, 0.0)?;
    }
    Ok(if non {
        Nonsingular::from_vector(&v)
    } else {
        geometric::ElementSet::from_vector(&v).to_nonsingular()
    })
}

fn elements_value(g: &Geometric, w: Nonsingular) -> ElementSet {
    ElementSet { w, lu: g.model.lu(), tu: g.model.tu() }
}

fn geometric_elements_at(g: &Geometric, x: &Dynamic, t: &Dynamic) -> RhaiResult<ElementSet> {
    let q = finite_state(x, "state")?;
    let t = g.time(t, "t")?;
    let w = g.ge.nonsingular(&q, t).script()?;
    // The geometric set is undefined at eps = 0: say so here, pointing to the non-singular one.
    w.to_elements().script()?;
    Ok(elements_value(g, w))
}

fn nonsingular_at(g: &Geometric, x: &Dynamic, t: &Dynamic) -> RhaiResult<ElementSet> {
    let q = finite_state(x, "state")?;
    let t = g.time(t, "t")?;
    Ok(elements_value(g, g.ge.nonsingular(&q, t).script()?))
}

fn state_at(g: &Geometric, el: &Dynamic, t: &Dynamic) -> RhaiResult<Vector> {
    let w = elements_arg(el, "elements")?;
    let t = g.time(t, "t")?;
    Ok(Vector::from(&g.ge.state_from_nonsingular(&w, t).script()?))
}

fn describe_geometric(g: &Geometric) -> String {
    let m = g.ge.mode();
    let c = g.ge.sign_checks();
    format!(
        "Geometric elements ({} mode, multiplier angle {:.6} rad, T = {:.6} d; sign checks: \
         n.o_h = {:.3e}{}, a.o_theta = {:.3e}{})",
        if m.is_in_plane() { "in-plane" } else { "out-of-plane" },
        m.multiplier.arg(),
        g.model.tu_to_days(g.ge.period()),
        c.normal_dot_cross_track,
        if c.conjugated { " -> conjugated" } else { "" },
        c.axis_dot_along_track,
        match (c.negated, c.semi_major_axis) {
            (n, Axis::AlongTrack) => if n { " -> negated" } else { "" }.to_string(),
            (n, a) =>
                format!(" (round-off: decided by {:?}){}", a, if n { " -> negated" } else { "" }),
        }
    )
}

fn describe_elements(e: &ElementSet) -> String {
    match e.w.to_elements() {
        Ok(el) => el.describe(e.lu, e.tu),
        Err(_) => e.w.describe(e.lu, e.tu),
    }
}

fn axis_name(a: Axis) -> &'static str {
    match a {
        Axis::Radial => "radial",
        Axis::AlongTrack => "along-track",
        Axis::CrossTrack => "cross-track",
    }
}

/// Natural motion from elements: `points` samples over [t0, t1] of the nonlinear (or, with
/// `linear: true`, linearised) relative motion, with the elements at each sample.
fn natural(g: &Geometric, opts: &Map) -> RhaiResult<Map> {
    let o = Options::new(opts, &["from", "t0", "t1", "revs", "points", "linear"])?;
    let w0 = elements_arg(o.require("from", "(elements at t0)")?, "option `from`")?;
    let t0 = g.near_epoch(o.number_or("t0", 0.0)?, "option `t0`")?;
    let t1 = match (o.number_opt("t1")?, o.number_opt("revs")?) {
        (Some(t1), None) if t1 == t0 => {
            let t1 = fmt_num(t1);
            return Err(runtime_error(format!("option `t1` = {t1} is t0: no motion to sample")));
        }
        (Some(t1), None) => g.near_epoch(t1, "option `t1`")?,
        (None, Some(r)) if !(r > 0.0 && r <= MAX_PERIODS) => {
            return Err(runtime_error(format!(
                "option `revs` = {} must be positive and at most {MAX_PERIODS:.0e}",
                fmt_num(r)
            )))
        }
        (None, Some(r)) => t0 + r * g.ge.period(),
        (None, None) => t0 + g.ge.period(),
        _ => return Err(runtime_error("give t1 or revs, not both")),
    };
    let points = o.count("points", 1001, POINTS)?;
    let run = g.ge.natural_motion(&w0, t0, t1, points, o.bool_or("linear", false)?).script()?;
    let mut m = Map::new();
    let ts: Array = run.iter().map(|s| Dynamic::from_float(s.0)).collect();
    let qs: Array = run.iter().map(|s| Dynamic::from(Vector::from(&s.1))).collect();
    let es: Array = run.iter().map(|s| Dynamic::from(elements_value(g, s.2))).collect();
    m.insert("t".into(), Dynamic::from_array(ts));
    m.insert("states".into(), Dynamic::from_array(qs));
    m.insert("elements".into(), Dynamic::from_array(es));
    Ok(m)
}

/// Register `Geometric`, `ElementSet` and the element functions on `Orbit`.
pub fn register(engine: &mut Engine, session: &Rc<Session>) {
    engine.register_type_with_name::<Geometric>("Geometric");
    engine.register_type_with_name::<ElementSet>("ElementSet");

    // --- on Orbit ---
    reg!(
        engine,
        "geometric",
        ["orbit: Orbit", "Geometric"],
        "E&B geometric relative elements of the orbit (default mode: the only oscillatory mode, \
        or the in-plane one when there are two).",
        session,
        |o: &mut Orbit| geometric_of(&session, o, ModeChoice::Default)
    );
    reg!(
        engine,
        "geometric",
        ["orbit: Orbit", "options: map", "Geometric"],
        "E&B geometric relative elements with options: #{ mode: \"in-plane\" | \"out-of-plane\" \
        | \"default\" }.",
        session,
        |o: &mut Orbit, opts: Map| geometric_opts(&session, o, &opts)
    );
    reg!(
        engine,
        "elements",
        ["orbit: Orbit", "state: Vec", "t: float", "ElementSet"],
        "E&B elements (h, eps, theta and rates, Eq. 43-51) of the LVLH relative state at t TU \
        from the epoch (default mode). Error at eps = 0: use nonsingular_elements.",
        session,
        |o: &mut Orbit, x: Dynamic, t: Dynamic| {
            geometric_elements_at(&geometric_of(&session, o, ModeChoice::Default)?, &x, &t)
        }
    );
    reg!(
        engine,
        "nonsingular_elements",
        ["orbit: Orbit", "state: Vec", "t: float", "ElementSet"],
        "E&B non-singular elements (h, alpha, beta and rates, Eq. 43, 49) of the LVLH relative \
        state at t (default mode).",
        session,
        |o: &mut Orbit, x: Dynamic, t: Dynamic| {
            nonsingular_at(&geometric_of(&session, o, ModeChoice::Default)?, &x, &t)
        }
    );
    reg!(
        engine,
        "state_from_elements",
        ["orbit: Orbit", "elements: ElementSet", "t: float", "Vec"],
        "LVLH relative state of elements (an ElementSet or #{ h, eps, theta, hdot, epsdot, \
        thetadot } or #{ h, alpha, beta, ... }) at t (Eq. 34, 46; default mode).",
        session,
        |o: &mut Orbit, el: Dynamic, t: Dynamic| {
            state_at(&geometric_of(&session, o, ModeChoice::Default)?, &el, &t)
        }
    );

    // --- Geometric ---
    reg!(
        engine,
        "elements",
        ["g: Geometric", "state: Vec", "t: float", "ElementSet"],
        "Elements (h, eps, theta and rates) of the LVLH relative state at t (E&B Eq. 43-51). \
        Error at eps = 0: use nonsingular_elements.",
        |g: &mut Geometric, x: Dynamic, t: Dynamic| geometric_elements_at(g, &x, &t)
    );
    reg!(
        engine,
        "nonsingular_elements",
        ["g: Geometric", "state: Vec", "t: float", "ElementSet"],
        "Non-singular elements (h, alpha, beta and rates) of the LVLH relative state at t (E&B \
        Eq. 43, 49).",
        |g: &mut Geometric, x: Dynamic, t: Dynamic| nonsingular_at(g, &x, &t)
    );
    reg!(
        engine,
        "state_from_elements",
        ["g: Geometric", "elements: ElementSet", "t: float", "Vec"],
        "LVLH relative state of elements (ElementSet or map of either set) at t (E&B Eq. 34, 46 \
        / 42, 47).",
        |g: &mut Geometric, el: Dynamic, t: Dynamic| state_at(g, &el, &t)
    );
    reg!(
        engine,
        "eigenvector",
        ["g: Geometric", "t: float", "map"],
        "The normalised eigenvector at t, propagated by E&B Eq. 20: #{ re: Vec, im: Vec } (LVLH).",
        |g: &mut Geometric, t: Dynamic| {
            let (re, im) = g.ge.eigenvector_at(g.time(&t, "t")?).script()?;
            let mut m = Map::new();
            m.insert("re".into(), Dynamic::from(Vector::from(&re)));
            m.insert("im".into(), Dynamic::from(Vector::from(&im)));
            Ok(m)
        }
    );
    reg!(
        engine,
        "target",
        ["g: Geometric", "t: float", "Vec"],
        "The target's rotating-frame state at t (periodic).",
        |g: &mut Geometric, t: Dynamic| {
            Ok(Vector::from(&g.ge.target_at(g.time(&t, "t")?).script()?))
        }
    );
    reg!(
        engine,
        "ellipse",
        ["g: Geometric", "eps: float", "t: float", "points: int", "array"],
        "The first-order quasi-periodic relative ellipse of size eps at t (h = 0, theta over \
        one turn, E&B Eq. 21/34): `points` LVLH positions (Vec of 3).",
        |g: &mut Geometric, eps: Dynamic, t: Dynamic, points: Dynamic| {
            let eps = finite(&eps, "eps")?;
            if eps < 0.0 {
                let eps = fmt_num(eps);
                return Err(runtime_error(format!("eps = {eps} is a size: it must be >= 0")));
            }
            let t = g.time(&t, "t")?;
            let points = count(&points, "points", POINTS)?;
            let plane = g.ge.center_plane(t).script()?;
            Ok((0..points)
                .map(|k| {
                    let th = 2.0 * std::f64::consts::PI * k as f64 / (points - 1) as f64;
                    let q = plane.state(&geometric::ElementSet {
                        eps,
                        theta: th,
                        ..Default::default()
                    });
                    Dynamic::from(Vector::from_slice(&q.as_slice()[..3]))
                })
                .collect::<Array>())
        }
    );
    reg!(
        engine,
        "natural",
        ["g: Geometric", "options: map", "map"],
        "Natural motion from elements: #{ from: elements at t0, t0 (0), t1 or revs (1), points \
        (1001), linear (false) } -> #{ t: [..], states: [Vec], elements: [ElementSet] } \
        (nonlinear E&B Eq. 15-16, or Eq. 19 linearised).",
        |g: &mut Geometric, opts: Map| natural(g, &opts)
    );
    getter!(
        engine,
        "Geometric",
        "period",
        "float",
        "Period of the orbit, TU.",
        |g: &mut Geometric| { Ok(g.ge.period()) }
    );
    getter!(
        engine,
        "Geometric",
        "mode",
        "string",
        "\"in-plane\" or \"out-of-plane\".",
        |g: &mut Geometric| {
            Ok(if g.ge.mode().is_in_plane() { "in-plane" } else { "out-of-plane" }.to_string())
        }
    );
    getter!(
        engine,
        "Geometric",
        "multiplier",
        "map",
        "Monodromy multiplier of the chosen mode #{ re, im } (of the normalised eigenvector).",
        |g: &mut Geometric| {
            let l = g.ge.mode().multiplier;
            let mut m = Map::new();
            m.insert("re".into(), Dynamic::from_float(l.re));
            m.insert("im".into(), Dynamic::from_float(l.im));
            Ok(m)
        }
    );
    getter!(
        engine,
        "Geometric",
        "modes",
        "array",
        "All oscillatory modes: #{ kind, angle (rad), out_of_plane_fraction }.",
        |g: &mut Geometric| {
            Ok(g.ge
                .modes()
                .iter()
                .map(|m| {
                    let mut x = Map::new();
                    x.insert(
                        "kind".into(),
                        Dynamic::from(
                            if m.is_in_plane() { "in-plane" } else { "out-of-plane" }.to_string(),
                        ),
                    );
                    x.insert("angle".into(), Dynamic::from_float(m.multiplier.arg()));
                    x.insert(
                        "out_of_plane_fraction".into(),
                        Dynamic::from_float(m.out_of_plane_fraction),
                    );
                    Dynamic::from_map(x)
                })
                .collect::<Array>())
        }
    );
    getter!(
        engine,
        "Geometric",
        "sign_checks",
        "map",
        "The two sign checks (after E&B Eq. 31): #{ n_dot_oh, conjugated, normal_axis, \
        a_dot_otheta, negated, axis } (axis: which LVLH axis decided, see the docs).",
        |g: &mut Geometric| {
            let c = g.ge.sign_checks();
            let mut m = Map::new();
            m.insert("n_dot_oh".into(), Dynamic::from_float(c.normal_dot_cross_track));
            m.insert("conjugated".into(), Dynamic::from_bool(c.conjugated));
            m.insert("normal_axis".into(), Dynamic::from(axis_name(c.normal_axis).to_string()));
            m.insert("a_dot_otheta".into(), Dynamic::from_float(c.axis_dot_along_track));
            m.insert("negated".into(), Dynamic::from_bool(c.negated));
            m.insert("axis".into(), Dynamic::from(axis_name(c.semi_major_axis).to_string()));
            Ok(m)
        }
    );
    reg!(
        engine,
        "monodromy",
        ["g: Geometric", "Mat"],
        "The LVLH monodromy (E&B Eq. 18-19).",
        |g: &mut Geometric| { Ok(Matrix::from(&g.ge.monodromy())) }
    );
    reg!(
        engine,
        to_string,
        ["g: Geometric", "string"],
        "Readable summary.",
        |g: &mut Geometric| { Ok(describe_geometric(g)) }
    );

    // --- ElementSet ---
    macro_rules! el_getter {
        ($name:literal, $doc:literal, |$e:ident| $body:expr) => {
            getter!(engine, "ElementSet", $name, "float", $doc, |$e: &mut ElementSet| $body);
        };
    }
    el_getter!("h", "Distance from the center plane, LU.", |e| Ok(e.w.h));
    el_getter!("alpha", "eps cos theta, LU.", |e| Ok(e.w.alpha));
    el_getter!("beta", "eps sin theta, LU.", |e| Ok(e.w.beta));
    el_getter!("hdot", "dh/dt, LU/TU.", |e| Ok(e.w.hdot));
    el_getter!("alphadot", "d alpha/dt, LU/TU.", |e| Ok(e.w.alphadot));
    el_getter!("betadot", "d beta/dt, LU/TU.", |e| Ok(e.w.betadot));
    el_getter!("eps", "Ellipse size, LU (error at eps = 0).", |e| Ok(e
        .w
        .to_elements()
        .script()?
        .eps));
    el_getter!("theta", "Phase, rad in (-pi, pi] (error at eps = 0).", |e| Ok(e
        .w
        .to_elements()
        .script()?
        .theta));
    el_getter!("epsdot", "d eps/dt, LU/TU (error at eps = 0).", |e| Ok(e
        .w
        .to_elements()
        .script()?
        .epsdot));
    el_getter!("thetadot", "d theta/dt, rad/TU (error at eps = 0).", |e| Ok(e
        .w
        .to_elements()
        .script()?
        .thetadot));
    reg!(
        engine,
        "to_map",
        ["el: ElementSet", "map"],
        "#{ h, eps, theta, hdot, epsdot, thetadot } (or the non-singular keys at eps = 0).",
        |e: &mut ElementSet| {
            let mut m = Map::new();
            match e.w.to_elements() {
                Ok(el) => {
                    for (k, v) in GEOMETRIC_KEYS.iter().zip(el.to_vector().iter()) {
                        m.insert((*k).into(), Dynamic::from_float(*v));
                    }
                }
                Err(_) => {
                    for (k, v) in NONSINGULAR_KEYS.iter().zip(e.w.to_vector().iter()) {
                        m.insert((*k).into(), Dynamic::from_float(*v));
                    }
                }
            }
            Ok(m)
        }
    );
    reg!(
        engine,
        to_string,
        ["el: ElementSet", "string"],
        "Elements in km, rad, m/s, rad/s.",
        |e: &mut ElementSet| { Ok(describe_elements(e)) }
    );
}
