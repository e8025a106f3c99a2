//! What can go wrong when a figure is built or written.

use std::path::PathBuf;

/// A figure that cannot be drawn or written. Messages name the figure and the series.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PlotError {
    /// A series or marker set without any point.
    #[error("{what} has no points")]
    Empty {
        /// Which series, e.g. `figure "Drift": series 2 ("mode 6")`.
        what: String,
    },
    /// A series or marker set whose points are all NaN or infinite.
    #[error("{what} has no finite point (all {count} are NaN or infinite)")]
    NotFinite {
        /// Which series.
        what: String,
        /// How many points it has.
        count: usize,
    },
    /// A figure with no series and no markers.
    #[error("figure \"{title}\" has nothing to draw (no series, no markers)")]
    NothingToDraw {
        /// The figure's title.
        title: String,
    },
    /// Columns of different lengths (`x`, `y`, `z`).
    #[error("{what}: x, y (and z) must have the same length, got {lengths}")]
    LengthMismatch {
        /// Series or markers.
        what: &'static str,
        /// The lengths found.
        lengths: String,
    },
    /// A number that makes no sense (non-finite vertical line, empty axis range, zero size).
    #[error("{what}: {value} is not allowed ({why})")]
    BadValue {
        /// Which setting.
        what: String,
        /// The value given.
        value: String,
        /// What is expected.
        why: &'static str,
    },
    /// A colour that is neither a known name nor `#rrggbb`.
    #[error("unknown colour \"{text}\" (use a name like red, blue, gray or \"#rrggbb\")")]
    BadColor {
        /// The text given.
        text: String,
    },
    /// An unknown style or shape name.
    #[error("unknown {what} \"{text}\" (known: {known})")]
    BadName {
        /// Line style or marker shape.
        what: &'static str,
        /// The text given.
        text: String,
        /// The names accepted.
        known: String,
    },
    /// A grid whose panels do not fit.
    #[error("grid {rows}x{cols} cannot hold {panels} panels (need 1..={rows}x{cols} panels, rows and cols in 1..=50)")]
    BadGrid {
        /// Rows.
        rows: usize,
        /// Columns.
        cols: usize,
        /// Panels given.
        panels: usize,
    },
    /// An output path that is refused (absolute, `..`, empty, no file name).
    #[error("bad plot file \"{path}\": {why}")]
    BadPath {
        /// The path given.
        path: String,
        /// Why it is refused.
        why: String,
    },
    /// Creating the folder or writing the file failed.
    #[error("cannot write {}: {source}", path.display())]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// The system error.
        source: std::io::Error,
    },
    /// plotters reported a drawing error.
    #[error("drawing failed: {0}")]
    Render(String),
}
