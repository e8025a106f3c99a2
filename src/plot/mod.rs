//! SVG figures built from plain data and drawn with plotters; nothing here knows about
//! rhai. Build a [`Figure2d`], [`Figure3d`] or [`Grid`] with the chained setters and
//! write it with [`write_svg`].
//!
//! | file | what it holds |
//! |---|---|
//! | `model.rs` | [`Series`], [`Markers`], [`VLine`], [`Color`], [`LineStyle`], [`MarkerShape`] |
//! | `figure2d.rs` | [`Figure2d`] and its [`Layout2d`] (the data-to-pixel transform) |
//! | `figure3d.rs` | [`Figure3d`] |
//! | `grid.rs` | [`Grid`] of 2D panels |
//! | `draw.rs` | pixel-space drawing: clipped lines, markers, legend, tick labels |
//! | `error.rs` | [`PlotError`] |
//! | `mod.rs` | [`Render`], [`Figure`] (any of the three), [`write_svg`], [`resolve_in`] |
//!
//! Data policy: non-finite points (NaN, infinities) are dropped and a line is broken
//! there; a series or marker set with no point at all is [`PlotError::Empty`], one whose
//! points are all non-finite is [`PlotError::NotFinite`] (with the count).
//!
//! Text is written as SVG `<text>` (sans-serif) and measured by the viewer; layout uses a
//! generous width estimate. The legend goes into the first corner of the plot (upper
//! right, upper left, lower right, lower left) that no data crosses, otherwise to the
//! right of the plot.

mod draw;
mod error;
mod figure2d;
mod figure3d;
mod grid;
mod model;

pub use draw::PixelRect;
pub use error::PlotError;
pub use figure2d::{Figure2d, Layout2d};
pub use figure3d::Figure3d;
pub use grid::Grid;
pub use model::{
    Color, LineStyle, MarkerShape, Markers, Markers2d, Markers3d, Series, Series2d, Series3d, VLine,
};

use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// Anything that renders to an SVG document.
pub trait Render {
    /// The SVG text of the figure.
    fn render_svg(&self) -> Result<String, PlotError>;
}

impl Render for Figure2d {
    fn render_svg(&self) -> Result<String, PlotError> {
        self.validate()?;
        svg_string(self.size, |area| self.draw_into(area))
    }
}

impl Render for Figure3d {
    fn render_svg(&self) -> Result<String, PlotError> {
        self.validate()?;
        svg_string(self.size, |area| self.draw_into(area))
    }
}

impl Render for Grid {
    fn render_svg(&self) -> Result<String, PlotError> {
        self.validate()?;
        svg_string(self.pixel_size(), |area| self.draw_into(area))
    }
}

/// Any of the three kinds of figure, for recipes whose kind depends on an option (a 3D view
/// or a plane projection).
#[derive(Debug, Clone, PartialEq)]
pub enum Figure {
    /// A 2D figure.
    TwoD(Figure2d),
    /// A 3D figure.
    ThreeD(Figure3d),
    /// A grid of 2D panels.
    Grid(Grid),
}

impl Render for Figure {
    fn render_svg(&self) -> Result<String, PlotError> {
        match self {
            Figure::TwoD(f) => f.render_svg(),
            Figure::ThreeD(f) => f.render_svg(),
            Figure::Grid(g) => g.render_svg(),
        }
    }
}

impl From<Figure2d> for Figure {
    fn from(f: Figure2d) -> Self {
        Figure::TwoD(f)
    }
}

impl From<Figure3d> for Figure {
    fn from(f: Figure3d) -> Self {
        Figure::ThreeD(f)
    }
}

impl From<Grid> for Figure {
    fn from(g: Grid) -> Self {
        Figure::Grid(g)
    }
}

/// The SVG text of `figure` (nothing is written).
pub fn render_svg(figure: &impl Render) -> Result<String, PlotError> {
    figure.render_svg()
}

fn svg_string(
    size: (u32, u32),
    draw: impl FnOnce(&draw::Area) -> Result<(), PlotError>,
) -> Result<String, PlotError> {
    figure2d::check_size(size.0, size.1)?;
    let mut buf = String::new();
    draw::clear_raw_paths();
    {
        let root = SVGBackend::with_string(&mut buf, size).into_drawing_area();
        root.fill(&WHITE).map_err(draw::render_err)?;
        draw(&root)?;
        root.present().map_err(draw::render_err)?;
    }
    // Curves are written by us at sub-pixel precision (see `draw::draw_path`).
    Ok(draw::xml_safe(draw::put_raw_paths(&buf)?))
}

/// Render `figure` and write it to `path` atomically: the SVG is rendered in memory, written
/// to a temporary file in the same folder and renamed into place, so a reader never sees a
/// half-written file and nothing is created when rendering fails. The folder is created on
/// demand. Returns the path written.
pub fn write_svg(figure: &impl Render, path: impl AsRef<Path>) -> Result<PathBuf, PlotError> {
    let path = path.as_ref();
    if path.file_name().is_none() {
        return Err(PlotError::BadPath {
            path: path.display().to_string(),
            why: "no file name".into(),
        });
    }
    let svg = figure.render_svg()?;
    crate::output::write_atomic(path, svg.as_bytes())
        .map_err(|source| PlotError::Io { path: path.to_path_buf(), source })?;
    Ok(path.to_path_buf())
}

/// Resolve a plot file name inside `dir`: a plain relative name (sub-folders allowed, no
/// absolute paths, no `..`), ending in `.svg` (added when there is no extension).
pub fn resolve_in(dir: &Path, name: &str) -> Result<PathBuf, PlotError> {
    crate::output::resolve(dir, name, "svg").map_err(|e| match e {
        crate::output::OutputError::BadName { name, why } => PlotError::BadPath { path: name, why },
        crate::output::OutputError::Io { path, source } => PlotError::Io { path, source },
    })
}

/// Refuse an empty or all-non-finite series (see the module doc for the policy).
fn check_series<const D: usize>(what: &str, points: &[[f64; D]]) -> Result<(), PlotError> {
    if points.is_empty() {
        return Err(PlotError::Empty { what: what.to_string() });
    }
    if !points.iter().any(|p| p.iter().all(|v| v.is_finite())) {
        return Err(PlotError::NotFinite { what: what.to_string(), count: points.len() });
    }
    Ok(())
}

/// Markers follow the same policy as series.
fn check_markers<const D: usize>(what: &str, points: &[[f64; D]]) -> Result<(), PlotError> {
    check_series(what, points)
}
