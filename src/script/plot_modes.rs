//! `plot_modes(modes, file, #{...})`: the in-plane (or 3D) paths of selected modes over a
//! number of orbits, B&S Fig. 2-3 (normalised modes, initial points as dots) and, with
//! `c: ...`, the weighted modes c_i psi_i(t) that sum to a relative orbit (Fig. 5-6).

use super::convert::{mode_number, vector};
use super::errors::{runtime_error, IntoScript, RhaiResult};
use super::modes::{six, Modes};
use super::options::{Options, POINTS};
use super::session::Session;
use crate::astro::modes::sweep::sample_times;
use crate::astro::{Mat6, Vec6};
use crate::plot::{Color, Figure2d, Figure3d, MarkerShape, Markers, Series};
use rhai::{Dynamic, Engine, Map};
use std::rc::Rc;

const KEYS: &[&str] = &[
    "orbits", "points", "modes", "flip", "c", "total", "title", "equal", "plane", "chief", "size",
];

/// Register `plot_modes`.
pub fn register(engine: &mut Engine, session: &Rc<Session>) {
    let s = session.clone();
    reg!(engine, "plot_modes", ["modes: Modes", "file: string", "options: map", "string"],
        "Plot modes as SVG (B&S Fig. 2-3, 5-6) and return the path. Options: `orbits` (1), `points` (400), `modes: [1, 3, 5, 6]` (default: every mode with an in-plane part; all six in 3d), `flip: [1]` (draw -psi_k, as Fig. 2 flips mode 1), `c: constants` (draw c_k psi_k instead of the normalised modes), `total: true` (with c: the relative orbit Psi c in black), `plane: \"xy\"` or \"3d\", `title`, `equal` (true), `chief` (a star at the origin), `size: [w, h]`. Initial points are dots.",
        |m: &mut Modes, file: &str, options: Map| plot_modes(&s, m, file, &options));
    let s = session.clone();
    reg!(
        engine,
        "plot_modes",
        ["modes: Modes", "file: string", "string"],
        "Plot the modes with the default options (see the three-argument form).",
        |m: &mut Modes, file: &str| plot_modes(&s, m, file, &Map::new())
    );
}

fn int_list(v: &Dynamic, what: &str) -> RhaiResult<Vec<usize>> {
    vector(v, what)?.iter().map(|x| mode_number(*x, what)).collect()
}

fn plot_modes(session: &Session, m: &Modes, file: &str, map: &Map) -> RhaiResult<String> {
    let o = Options::new(map, KEYS)?;
    let orbits = o.number_or("orbits", 1.0)?;
    let points = o.count("points", 400, POINTS)?;
    let three_d = match o.string_or("plane", "xy")?.as_str() {
        "xy" => false,
        "3d" => true,
        other => return Err(runtime_error(format!("plane \"{other}\" unknown (known: xy, 3d)"))),
    };
    let weights = match o.get("c") {
        Some(c) => Some(six(c, "option `c`")?),
        None => None,
    };
    let flips = match o.get("flip") {
        Some(v) => int_list(v, "option `flip`")?,
        None => Vec::new(),
    };
    let times = sample_times(m.inner.as_ref(), orbits, points).script()?;
    let psis: Vec<Mat6> =
        times.iter().map(|t| m.inner.psi(*t)).collect::<crate::astro::Result<_>>().script()?;
    let selected = match o.get("modes") {
        Some(v) => int_list(v, "option `modes`")?,
        None if three_d => (1..=6).collect(),
        None => (1..=6)
            .filter(|k| {
                let big = psis
                    .iter()
                    .map(|p| p.column(k - 1).fixed_rows::<3>(0).norm())
                    .fold(0.0, f64::max);
                let plane =
                    psis.iter().map(|p| p[(0, k - 1)].hypot(p[(1, k - 1)])).fold(0.0, f64::max);
                plane > 1e-9 * big
            })
            .collect(),
    };
    let names = m.inner.names();
    let unit = if weights.is_some() || m.label.contains("unnormalised") {
        m.length_unit
    } else {
        "normalised"
    };
    let title = o.string_or(
        "title",
        &format!(
            "{} ({} orbit{})",
            m.label,
            super::checks::fmt_num(orbits),
            if orbits == 1.0 { "" } else { "s" }
        ),
    )?;
    let mut paths: Vec<(String, Vec<[f64; 3]>)> = Vec::new();
    for &k in &selected {
        let mut s = weights.map_or(1.0, |c| c[k - 1]);
        if flips.contains(&k) {
            s = -s;
        }
        let pts = psis
            .iter()
            .map(|p| [s * p[(0, k - 1)], s * p[(1, k - 1)], s * p[(2, k - 1)]])
            .collect();
        let label = match (weights.is_some(), flips.contains(&k)) {
            (true, _) => format!("c{k} psi{k} ({})", names[k - 1]),
            (false, true) => format!("mode {k} flipped ({})", names[k - 1]),
            (false, false) => format!("mode {k} ({})", names[k - 1]),
        };
        paths.push((label, pts));
    }
    let total = match (o.bool_or("total", false)?, weights) {
        (true, Some(c)) => Some(
            psis.iter()
                .map(|p| {
                    let x: Vec6 = p * c;
                    [x[0], x[1], x[2]]
                })
                .collect::<Vec<_>>(),
        ),
        (true, None) => return Err(runtime_error("`total: true` needs the constants `c`")),
        _ => None,
    };
    let equal = o.bool_or("equal", true)?;
    let chief = o.bool_or("chief", false)?;
    let size = o.size()?;
    let starts: Vec<[f64; 3]> = paths
        .iter()
        .filter_map(|(_, p)| p.first().copied())
        .chain(total.as_ref().and_then(|t| t.first().copied()))
        .collect();
    let written = if three_d {
        let mut fig = Figure3d::new(title)
            .x_label(format!("x (radial) [{unit}]"))
            .y_label(format!("y (along-track) [{unit}]"))
            .z_label(format!("z (normal) [{unit}]"))
            .equal_aspect(equal);
        for (i, (label, pts)) in paths.into_iter().enumerate() {
            fig = fig.series(Series::new(pts).label(label).color(Color::cycle(i)));
        }
        if let Some(t) = total {
            fig = fig.series(Series::new(t).label("relative orbit").color(Color::BLACK));
        }
        fig = fig.markers(Markers::new(starts).label("initial points").shape(MarkerShape::Dot));
        if chief {
            fig = fig.markers(
                Markers::new([[0.0, 0.0, 0.0]]).label("chief").shape(MarkerShape::Star).size(8),
            );
        }
        if let Some((w, h)) = size {
            fig = fig.size(w, h);
        }
        session.write_svg(file, &fig)
    } else {
        let mut fig = Figure2d::new(title)
            .x_label(format!("x (radial) [{unit}]"))
            .y_label(format!("y (along-track) [{unit}]"))
            .equal_aspect(equal);
        for (i, (label, pts)) in paths.into_iter().enumerate() {
            fig = fig.series(
                Series::new(pts.into_iter().map(|p| [p[0], p[1]]))
                    .label(label)
                    .color(Color::cycle(i)),
            );
        }
        if let Some(t) = total {
            fig = fig.series(
                Series::new(t.into_iter().map(|p| [p[0], p[1]]))
                    .label("relative orbit")
                    .color(Color::BLACK),
            );
        }
        fig = fig.markers(
            Markers::new(starts.into_iter().map(|p| [p[0], p[1]]))
                .label("initial points")
                .shape(MarkerShape::Dot),
        );
        if chief {
            fig = fig.markers(
                Markers::new([[0.0, 0.0]]).label("chief").shape(MarkerShape::Star).size(8),
            );
        }
        if let Some((w, h)) = size {
            fig = fig.size(w, h);
        }
        session.write_svg(file, &fig)
    };
    written
}
