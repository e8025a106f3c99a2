//! The figure recipes of [`crate::figures`] in scripts: `plot_orbit`, `plot_family`,
//! `plot_constants` and `plot_modes` read their option maps into the typed options (defaults
//! from the recipes' `Default`), build the figure and write it into the output folder.

use super::checks::fmt_num;
use super::convert::{mode_number, vector};
use super::errors::{runtime_error, IntoScript, RhaiResult};
use super::modes::{six, Modes};
use super::options::{Options, POINTS};
use super::periodic::{Family, Orbit};
use super::perturb::ConstantsHistory;
use super::session::Session;
use crate::figures::constants::{constants, ConstantsFigure};
use crate::figures::family::{family, FamilyFigure};
use crate::figures::modes::{modes, ModeSet, ModesFigure, Weights};
use crate::figures::orbit::{orbit, OrbitFigure, View};
use rhai::{Array, Dynamic, Engine, Map};
use std::rc::Rc;

const ORBIT_KEYS: &[&str] = &["plane", "points", "title", "moon", "lpoints", "size", "epoch"];
const CONSTANTS_KEYS: &[&str] =
    &["title", "grid", "changes", "labels", "size", "orbit_lines", "legend"];
const MODES_KEYS: &[&str] = &[
    "orbits", "points", "modes", "flip", "c", "total", "title", "equal", "plane", "chief", "size",
];

const PLOT_ORBIT_DOC: &str = "Plot one period of an orbit in the rotating frame (LU) with P2 \
    (the Moon) and the libration points L1, L2.
Options: plane (\"3d\" default, \"xy\", \"xz\", \"yz\"), points (600), title, moon (true), \
    lpoints (true), epoch (true: a dot at the epoch state), size: [w, h]. Returns the path.";

const PLOT_FAMILY_DOC: &str = "Plot a family as two panels: period (days) vs Jacobi constant, \
    and the two stability indices vs period, with the linearly stable members marked.
Options: title, size: [w, h], mark: an Orbit to mark (a star). Returns the path.";

const PLOT_CONSTANTS_DOC: &str = "B&S Fig. 10: one panel per modal constant (2 x 3 grid), each \
    history overlaid, time in reference orbits; returns the SVG path.
Options: title, grid ([2, 3] or [3, 2]), changes (plot c_i - c_i(t0)), labels (one per \
    history), size [w, h], orbit_lines (true),
  legend (0: a key after the title, default; k = 1..6: a legend in panel k). Lines break at \
    re-initialisations (red dashed).";

const PLOT_MODES_DOC: &str = "Plot modes as SVG (B&S Fig. 2-3, 5-6) and return the path.
Options: `orbits` (1), `points` (400), `modes: [1, 3, 5, 6]` (default: every mode with an \
    in-plane part; all six in 3d), `flip: [1]` (draw -psi_k, as Fig. 2 flips mode 1),
  `c: constants` (draw c_k psi_k instead of the normalised modes), `total: true` (with c: the \
    relative orbit Psi c in black), `plane: \"xy\"` or \"3d\", `title`, `equal` (true),
  `chief` (a star at the origin), `size: [w, h]`. Initial points are dots.";

/// Register `name(value, file, options)` and `name(value, file)` (the default options).
macro_rules! figure_fn {
    ($engine:ident, $session:ident, $name:literal, $value:literal, $ty:ty, $doc:expr, $f:ident) => {
        reg!(
            $engine,
            $name,
            [$value, "file: string", "options: map", "string"],
            $doc,
            $session,
            |v: $ty, file: &str, options: Map| $f(&$session, &v, file, &options)
        );
        reg!(
            $engine,
            $name,
            [$value, "file: string", "string"],
            concat!("`", $name, "` with the default options (see the three-argument form)."),
            $session,
            |v: $ty, file: &str| $f(&$session, &v, file, &Map::new())
        );
    };
}

/// Register `plot_orbit`, `plot_family`, `plot_constants` and `plot_modes`.
pub fn register(engine: &mut Engine, session: &Rc<Session>) {
    figure_fn!(
        engine,
        session,
        "plot_orbit",
        "orbit: Orbit",
        &mut Orbit,
        PLOT_ORBIT_DOC,
        plot_orbit
    );
    figure_fn!(
        engine,
        session,
        "plot_family",
        "family: Family",
        &mut Family,
        PLOT_FAMILY_DOC,
        plot_family
    );
    figure_fn!(
        engine,
        session,
        "plot_constants",
        "histories: ConstantsHistory|array",
        Dynamic,
        PLOT_CONSTANTS_DOC,
        plot_constants
    );
    figure_fn!(
        engine,
        session,
        "plot_modes",
        "modes: Modes",
        &mut Modes,
        PLOT_MODES_DOC,
        plot_modes
    );
}

fn plot_orbit(session: &Session, o: &Orbit, file: &str, map: &Map) -> RhaiResult<String> {
    let op = Options::new(map, ORBIT_KEYS)?;
    let d = OrbitFigure::default();
    let view = match op.string_opt("plane")?.as_deref() {
        None => d.view,
        Some("3d") => View::Space,
        Some("xy") => View::Plane(0, 1),
        Some("xz") => View::Plane(0, 2),
        Some("yz") => View::Plane(1, 2),
        Some(p) => return Err(runtime_error(format!("plane \"{p}\": 3d, xy, xz or yz"))),
    };
    let opts = OrbitFigure {
        view,
        points: op.count("points", d.points, POINTS)?,
        title: op.string_opt("title")?,
        moon: op.bool_or("moon", d.moon)?,
        lpoints: op.bool_or("lpoints", d.lpoints)?,
        epoch: op.bool_or("epoch", d.epoch)?,
        size: op.size()?,
    };
    session.write_svg(file, &orbit(&o.0, &opts).script()?)
}

fn plot_family(session: &Session, f: &Family, file: &str, map: &Map) -> RhaiResult<String> {
    let op = Options::new(map, &["title", "size", "mark"])?;
    let mark = match op.get("mark") {
        Some(v) => Some(
            v.clone()
                .try_cast::<Orbit>()
                .ok_or_else(|| runtime_error("option `mark` must be an Orbit"))?,
        ),
        None => None,
    };
    let opts = FamilyFigure {
        title: op.string_opt("title")?,
        size: op.size()?,
        mark: mark.as_ref().map(|o| o.0.as_ref()),
    };
    session.write_svg(file, &family(&f.0, &opts))
}

/// One history or an array of them.
fn histories_of(value: &Dynamic) -> RhaiResult<Vec<ConstantsHistory>> {
    if let Some(h) = value.clone().try_cast::<ConstantsHistory>() {
        return Ok(vec![h]);
    }
    let arr = value.clone().try_cast::<Array>().ok_or_else(|| {
        runtime_error(format!(
            "expected a ConstantsHistory or an array of them, got {}",
            value.type_name()
        ))
    })?;
    arr.into_iter()
        .enumerate()
        .map(|(i, v)| {
            let t = v.type_name();
            v.try_cast::<ConstantsHistory>()
                .ok_or_else(|| runtime_error(format!("item {i} is a {t}, not a ConstantsHistory")))
        })
        .collect()
}

fn plot_constants(session: &Session, value: &Dynamic, file: &str, map: &Map) -> RhaiResult<String> {
    let histories = histories_of(value)?;
    if histories.is_empty() {
        return Err(runtime_error("no history to plot"));
    }
    let o = Options::new(map, CONSTANTS_KEYS)?;
    let d = ConstantsFigure::default();
    let grid = match o.get("grid") {
        None => d.grid,
        Some(v) => match vector(v, "option `grid`")?.as_slice() {
            [r, c] if r * c == 6.0 && r.fract() == 0.0 && c.fract() == 0.0 && *r >= 1.0 => {
                (*r as usize, *c as usize)
            }
            _ => return Err(runtime_error("`grid` must be [2, 3], [3, 2], [1, 6] or [6, 1]")),
        },
    };
    let labels: Vec<String> = match o.get("labels") {
        None => histories.iter().map(|h| h.0.label.clone()).collect(),
        Some(v) => {
            let arr = v
                .clone()
                .try_cast::<Array>()
                .ok_or_else(|| runtime_error("`labels` must be an array of strings"))?;
            if arr.len() != histories.len() {
                return Err(runtime_error(format!(
                    "{} labels for {} histories",
                    arr.len(),
                    histories.len()
                )));
            }
            arr.into_iter().map(|l| l.to_string()).collect()
        }
    };
    let opts = ConstantsFigure {
        title: o.string_opt("title")?,
        grid,
        changes: o.bool_or("changes", d.changes)?,
        orbit_lines: o.bool_or("orbit_lines", d.orbit_lines)?,
        legend: Some(o.count("legend", 0, 0..=6)?).filter(|&k| k > 0),
        size: o.size()?,
    };
    let labelled: Vec<_> = histories.iter().map(|h| h.0.as_ref()).zip(labels).collect();
    let grid = constants(&labelled, &opts).ok_or_else(|| runtime_error("no history to plot"))?;
    session.write_svg(file, &grid)
}

fn mode_numbers(v: &Dynamic, what: &str) -> RhaiResult<Vec<usize>> {
    vector(v, what)?.iter().map(|x| mode_number(*x, what)).collect()
}

fn plot_modes(session: &Session, m: &Modes, file: &str, map: &Map) -> RhaiResult<String> {
    let o = Options::new(map, MODES_KEYS)?;
    let d = ModesFigure::default();
    let orbits = o.number_or("orbits", d.orbits)?;
    let space = match o.string_or("plane", "xy")?.as_str() {
        "xy" => false,
        "3d" => true,
        other => return Err(runtime_error(format!("plane \"{other}\" unknown (known: xy, 3d)"))),
    };
    let total = o.bool_or("total", false)?;
    let weights = match (o.get("c"), total) {
        (Some(c), total) => Some(Weights { c: six(c, "option `c`")?, total }),
        (None, true) => return Err(runtime_error("`total: true` needs the constants `c`")),
        (None, false) => None,
    };
    let plural = if orbits == 1.0 { "" } else { "s" };
    let default_title = format!("{} ({} orbit{plural})", m.label, fmt_num(orbits));
    let opts = ModesFigure {
        title: o.string_or("title", &default_title)?,
        orbits,
        points: o.count("points", d.points, POINTS)?,
        modes: o.get("modes").map(|v| mode_numbers(v, "option `modes`")).transpose()?,
        flip: o
            .get("flip")
            .map(|v| mode_numbers(v, "option `flip`"))
            .transpose()?
            .unwrap_or_default(),
        weights,
        space,
        equal: o.bool_or("equal", d.equal)?,
        chief: o.bool_or("chief", d.chief)?,
        size: o.size()?,
    };
    let set =
        ModeSet { modes: m.inner.as_ref(), length_unit: m.length_unit, normalised: m.normalised };
    session.write_svg(file, &modes(&set, &opts).script()?)
}
