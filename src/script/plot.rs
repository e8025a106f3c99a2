//! `plot(#{ ... })`: general figures (2D, 3D, grids of 2D panels) written as SVG into the
//! session's output folder. The figure model is [`crate::plot`]; this file only reads the
//! option maps.

use super::convert::{finite, number, vector};
use super::errors::{runtime_error, RhaiResult};
use super::finite::finite_components;
use super::options::Options;
use super::session::Session;
use crate::plot::{
    Color, Figure2d, Figure3d, Grid, LineStyle, MarkerShape, Markers, Series, VLine,
};
use rhai::{Array, Dynamic, Engine, Map};
use std::rc::Rc;

const PLOT_DOC: &str = "\
Write an SVG figure into the output folder and return its path.
`plot(#{ file: \"fig.svg\", title: \"Drift\", x_label: \"y [km]\", y_label: \"x [km]\", \
    equal: true,
       series: [#{ label: \"mode 6\", x: xs, y: ys }], \
    markers: [#{ x: [0], y: [0], shape: \"dot\" }] })`
Figure options: file (required; a plain name inside the output folder, `.svg` added if missing),
  kind (\"2d\" default, \"3d\", \"grid\"), title, x_label, y_label, z_label (3d), \
    equal (same scale on all axes),
  legend (default true), size: [w, h] px, x_range / y_range: [lo, hi] (2d), \
    view: [elevation, azimuth] deg (3d),
  series: [maps], markers: [maps], vlines: [x, ...] or [#{ x, style, color }, ...] (2d),
  grid: [rows, cols] with panels: [maps of 2d figure options, without file/size/kind].
Series: x, y (, z) as arrays or Vecs, or points: [[x, y], ...]; label, \
    style (solid, dashed, dotted),
  color (name or \"#rrggbb\"; default: the colour cycle), width (px, default 2).
Markers: x, y (, z) or points; label, shape (dot, cross/x, plus, star, triangle, square), \
    color (default black),
  size (px, default 5).
Non-finite points are dropped (lines break there); an empty or all-NaN series is an error.";

/// Register `plot`.
pub fn register(engine: &mut Engine, session: &Rc<Session>) {
    reg!(engine, "plot", ["options: Map", "string"], PLOT_DOC, session, |options: Map| {
        plot_map(&session, &options)
    });
}

const FIG2D_KEYS: &[&str] = &[
    "file", "kind", "title", "x_label", "y_label", "equal", "legend", "size", "x_range", "y_range",
    "series", "markers", "vlines",
];
const FIG3D_KEYS: &[&str] = &[
    "file", "kind", "title", "x_label", "y_label", "z_label", "equal", "legend", "size", "view",
    "series", "markers",
];
const GRID_KEYS: &[&str] = &["file", "kind", "title", "grid", "panels", "size"];
const PANEL_KEYS: &[&str] = &[
    "title", "x_label", "y_label", "equal", "legend", "x_range", "y_range", "series", "markers",
    "vlines",
];
const SERIES_KEYS: &[&str] = &["label", "x", "y", "z", "points", "style", "color", "width"];
const MARKER_KEYS: &[&str] = &["label", "x", "y", "z", "points", "shape", "color", "size"];

fn plot_map(session: &Session, map: &Map) -> RhaiResult<String> {
    let kind = match map.get("kind") {
        Some(k) => k
            .clone()
            .into_string()
            .map_err(|t| runtime_error(format!("option `kind` must be a string, got {t}")))?,
        None if map.contains_key("grid") || map.contains_key("panels") => "grid".to_string(),
        None => "2d".to_string(),
    };
    let file = |o: &Options| -> RhaiResult<String> {
        if !o.has("file") {
            return Err(runtime_error("missing option `file` (e.g. file: \"fig.svg\")"));
        }
        o.string_or("file", "")
    };
    match kind.as_str() {
        "2d" => {
            let o = Options::new(map, FIG2D_KEYS)?;
            let file = file(&o)?;
            let mut fig = figure2d(&o, "")?;
            if let Some((w, h)) = o.size()? {
                fig = fig.size(w, h);
            }
            session.write_svg(&file, &fig)
        }
        "3d" => {
            let o = Options::within(map, "plot (3d)", FIG3D_KEYS)?;
            let file = file(&o)?;
            session.write_svg(&file, &figure3d(&o)?)
        }
        "grid" => {
            let o = Options::within(map, "plot (grid)", GRID_KEYS)?;
            let file = file(&o)?;
            session.write_svg(&file, &grid(&o)?)
        }
        other => Err(runtime_error(format!("unknown kind \"{other}\" (known: 2d, 3d, grid)"))),
    }
}

/// `item` inside context `ctx` ("plot (3d): series[2]"; just `item` at the top level, where
/// the guard names `plot`).
fn within(ctx: &str, item: &str) -> String {
    if ctx.is_empty() {
        item.to_string()
    } else {
        format!("{ctx}: {item}")
    }
}

fn figure2d(o: &Options, ctx: &str) -> RhaiResult<Figure2d> {
    let mut fig = Figure2d::new(o.string_or("title", "")?)
        .x_label(o.string_or("x_label", "")?)
        .y_label(o.string_or("y_label", "")?)
        .equal_aspect(o.bool_or("equal", false)?)
        .legend(o.bool_or("legend", true)?);
    if let Some((lo, hi)) = pair(o, "x_range")? {
        fig = fig.x_range(lo, hi);
    }
    if let Some((lo, hi)) = pair(o, "y_range")? {
        fig = fig.y_range(lo, hi);
    }
    for (i, m) in maps(o, "series")?.iter().enumerate() {
        let what = within(ctx, &format!("series[{i}]"));
        let s = Options::within(m, &what, SERIES_KEYS)?;
        if s.has("z") {
            return Err(runtime_error(format!("{what}: `z` needs kind: \"3d\"")));
        }
        let pts = series_points::<2>(&s, &what)?;
        fig = fig.series(series_style(Series::new(pts), &s, &what)?);
    }
    for (i, m) in maps(o, "markers")?.iter().enumerate() {
        let what = within(ctx, &format!("markers[{i}]"));
        let s = Options::within(m, &what, MARKER_KEYS)?;
        if s.has("z") {
            return Err(runtime_error(format!("{what}: `z` needs kind: \"3d\"")));
        }
        let pts = points::<2>(&s, &what)?;
        fig = fig.markers(marker_style(Markers::new(pts), &s, &what)?);
    }
    if let Some(v) = o.get("vlines") {
        fig.vlines = vlines(v, &within(ctx, "vlines"))?;
    }
    Ok(fig)
}

fn figure3d(o: &Options) -> RhaiResult<Figure3d> {
    let ctx = "plot (3d)";
    let mut fig = Figure3d::new(o.string_or("title", "")?)
        .labels(
            o.string_or("x_label", "")?,
            o.string_or("y_label", "")?,
            o.string_or("z_label", "")?,
        )
        .equal_aspect(o.bool_or("equal", false)?)
        .legend(o.bool_or("legend", true)?);
    if let Some((w, h)) = o.size()? {
        fig = fig.size(w, h);
    }
    if let Some((el, az)) = pair(o, "view")? {
        fig = fig.view(el, az);
    }
    for (i, m) in maps(o, "series")?.iter().enumerate() {
        let what = format!("{ctx}: series[{i}]");
        let s = Options::within(m, &what, SERIES_KEYS)?;
        let pts = series_points::<3>(&s, &what)?;
        fig = fig.series(series_style(Series::new(pts), &s, &what)?);
    }
    for (i, m) in maps(o, "markers")?.iter().enumerate() {
        let what = format!("{ctx}: markers[{i}]");
        let s = Options::within(m, &what, MARKER_KEYS)?;
        let pts = points::<3>(&s, &what)?;
        fig = fig.markers(marker_style(Markers::new(pts), &s, &what)?);
    }
    Ok(fig)
}

fn grid(o: &Options) -> RhaiResult<Grid> {
    let (rows, cols) = match pair(o, "grid")? {
        Some((r, c)) => (
            grid_dimension(r, "plot (grid): grid rows")?,
            grid_dimension(c, "plot (grid): grid cols")?,
        ),
        None => return Err(runtime_error("plot (grid): missing option `grid: [rows, cols]`")),
    };
    let mut grid = Grid::new(o.string_or("title", "")?, rows, cols);
    if let Some((w, h)) = o.size()? {
        grid = grid.size(w, h);
    }
    for (i, m) in maps(o, "panels")?.iter().enumerate() {
        let ctx = format!("plot (grid): panels[{i}]");
        let p = Options::within(m, &ctx, PANEL_KEYS)?;
        grid = grid.panel(figure2d(&p, &ctx)?);
    }
    Ok(grid)
}

fn grid_dimension(x: f64, what: &str) -> RhaiResult<usize> {
    if (1.0..=50.0).contains(&x) && x.fract() == 0.0 {
        Ok(x as usize)
    } else {
        Err(runtime_error(format!("{what} must be a whole number 1..=50, got {x}")))
    }
}

/// An optional `[a, b]` option.
fn pair(o: &Options, key: &str) -> RhaiResult<Option<(f64, f64)>> {
    let Some(v) = o.get(key) else { return Ok(None) };
    let what = format!("option `{key}`");
    let v = vector(v, &what)?;
    if v.len() != 2 || !v.iter().all(|x| x.is_finite()) {
        return Err(runtime_error(format!("{what} must be two finite numbers [a, b]")));
    }
    Ok(Some((v[0], v[1])))
}

/// An optional array of maps.
fn maps(o: &Options, key: &str) -> RhaiResult<Vec<Map>> {
    let Some(v) = o.get(key) else { return Ok(Vec::new()) };
    let arr = v.clone().try_cast::<Array>().ok_or_else(|| {
        runtime_error(format!("option `{key}` must be an array of maps, got {}", v.type_name()))
    })?;
    arr.into_iter()
        .enumerate()
        .map(|(i, item)| {
            let t = item.type_name();
            item.try_cast::<Map>()
                .ok_or_else(|| runtime_error(format!("{key}[{i}] must be a map #{{...}}, got {t}")))
        })
        .collect()
}

/// The points of a series (a line): its x, y (, z) must be arrays or Vecs; a single number
/// (accepted for a marker) is refused, as a one-point line draws nothing.
fn series_points<const D: usize>(s: &Options, what: &str) -> RhaiResult<Vec<[f64; D]>> {
    for name in &["x", "y", "z"][..D] {
        if let Some(v) = s.get(name).filter(|v| v.is_float() || v.is_int()) {
            return Err(runtime_error(format!(
                "{what}: `{name}` = {v} is a number; a series needs an array or a Vec of numbers"
            )));
        }
    }
    points::<D>(s, what)
}

/// A coordinate column: array, Vec or a single number.
fn column(v: &Dynamic, what: &str) -> RhaiResult<Vec<f64>> {
    if v.is_float() || v.is_int() {
        return Ok(vec![number(v, what)?]);
    }
    Ok(vector(v, what)?.iter().copied().collect())
}

/// Points from `x`, `y` (, `z`) columns or from `points: [[x, y], ...]`.
fn points<const D: usize>(s: &Options, what: &str) -> RhaiResult<Vec<[f64; D]>> {
    let names = ["x", "y", "z"];
    if let Some(p) = s.get("points") {
        if names.iter().any(|n| s.has(n)) {
            return Err(runtime_error(format!(
                "{what}: give either `points` or x, y columns, not both"
            )));
        }
        let arr = p.clone().try_cast::<Array>().ok_or_else(|| {
            runtime_error(format!(
                "{what}: `points` must be an array of [x, y{}] points",
                if D == 3 { ", z" } else { "" }
            ))
        })?;
        return arr
            .iter()
            .enumerate()
            .map(|(i, pt)| {
                let v = vector(pt, &format!("{what}: points[{i}]"))?;
                if v.len() != D {
                    return Err(runtime_error(format!(
                        "{what}: points[{i}] has {} components, expected {D}",
                        v.len()
                    )));
                }
                let mut out = [0.0; D];
                out.copy_from_slice(v.as_slice());
                Ok(out)
            })
            .collect();
    }
    let mut cols = Vec::with_capacity(D);
    for name in &names[..D] {
        let v = s.get(name).ok_or_else(|| {
            runtime_error(format!(
                "{what}: missing `{name}` (give {} columns or `points`)",
                names[..D].join(", ")
            ))
        })?;
        cols.push(column(v, &format!("{what}: `{name}`"))?);
    }
    let n = cols[0].len();
    if cols.iter().any(|c| c.len() != n) {
        let lens: Vec<String> = cols.iter().map(|c| c.len().to_string()).collect();
        return Err(runtime_error(format!(
            "{what}: {} must have the same length, got {}",
            names[..D].join(", "),
            lens.join(", ")
        )));
    }
    Ok((0..n)
        .map(|i| {
            let mut out = [0.0; D];
            for (k, c) in cols.iter().enumerate() {
                out[k] = c[i];
            }
            out
        })
        .collect())
}

fn label(s: &Options, what: &str) -> RhaiResult<Option<String>> {
    match s.get("label") {
        None => Ok(None),
        Some(v) => v
            .clone()
            .into_string()
            .map(Some)
            .map_err(|t| runtime_error(format!("{what}: `label` must be a string, got {t}"))),
    }
}

fn color(s: &Options, what: &str) -> RhaiResult<Option<Color>> {
    if !s.has("color") {
        return Ok(None);
    }
    let text = s.string_or("color", "")?;
    Color::parse(&text).map(Some).map_err(|e| runtime_error(format!("{what}: {e}")))
}

fn series_style<const D: usize>(
    mut series: Series<D>,
    s: &Options,
    what: &str,
) -> RhaiResult<Series<D>> {
    series.label = label(s, what)?;
    series.color = color(s, what)?;
    if s.has("style") {
        series.style = LineStyle::parse(&s.string_or("style", "")?)
            .map_err(|e| runtime_error(format!("{what}: {e}")))?;
    }
    if let Some(w) = s.pixels("width", 1..=20)? {
        series.width = w;
    }
    Ok(series)
}

fn marker_style<const D: usize>(
    mut markers: Markers<D>,
    s: &Options,
    what: &str,
) -> RhaiResult<Markers<D>> {
    markers.label = label(s, what)?;
    markers.color = color(s, what)?;
    if s.has("shape") {
        markers.shape = MarkerShape::parse(&s.string_or("shape", "")?)
            .map_err(|e| runtime_error(format!("{what}: {e}")))?;
    }
    if let Some(size) = s.pixels("size", 1..=30)? {
        markers.size = size;
    }
    Ok(markers)
}

/// `vlines: [x, ...]` (a Vec works too) or `[#{ x, style, color }, ...]`.
fn vlines(v: &Dynamic, what: &str) -> RhaiResult<Vec<VLine>> {
    if let Some(arr) = v.clone().try_cast::<Array>() {
        return arr
            .iter()
            .enumerate()
            .map(|(i, item)| {
                let w = format!("{what}[{i}]");
                if let Some(m) = item.clone().try_cast::<Map>() {
                    let o = Options::within(&m, &w, &["x", "style", "color"])?;
                    let mut line = VLine::new(o.number("x")?);
                    if o.has("style") {
                        line.style = LineStyle::parse(&o.string_or("style", "")?)
                            .map_err(|e| runtime_error(format!("{w}: {e}")))?;
                    }
                    if let Some(c) = color(&o, &w)? {
                        line.color = c;
                    }
                    Ok(line)
                } else {
                    Ok(VLine::new(finite(item, &w)?))
                }
            })
            .collect();
    }
    let xs = vector(v, what)?;
    finite_components(xs.as_slice(), what)?;
    Ok(xs.iter().map(|&x| VLine::new(x)).collect())
}
