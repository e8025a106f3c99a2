//! A grid of 2D sub-plots under one title (one panel per modal constant, say).

use super::draw::{self, Area};
use super::{Figure2d, PlotError};
use plotters::style::text_anchor::{HPos, VPos};

/// `rows` x `cols` panels, filled row by row; each panel is a [`Figure2d`] drawn in its
/// cell (its own `size` is ignored).
///
/// ```
/// use relmo::plot::{Figure2d, Grid, Series};
/// let mut grid = Grid::new("Modal constants", 2, 3);
/// for k in 1..=6 {
///     let s = Series::new((0..10).map(|i| [i as f64, (k * i) as f64]));
///     grid = grid.panel(Figure2d::new(format!("c{k}")).x_label("t [s]").series(s));
/// }
/// assert!(relmo::plot::render_svg(&grid).unwrap().contains("c6"));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    /// Title above all panels (empty: none).
    pub title: String,
    /// Number of rows.
    pub rows: usize,
    /// Number of columns.
    pub cols: usize,
    /// The panels, row by row (at most `rows * cols`).
    pub panels: Vec<Figure2d>,
    /// Width and height in pixels (none: 420 x 320 per cell).
    pub size: Option<(u32, u32)>,
}

const TITLE_BAND: u32 = 40;

impl Grid {
    /// An empty `rows` x `cols` grid titled `title`.
    pub fn new(title: impl Into<String>, rows: usize, cols: usize) -> Self {
        Grid { title: title.into(), rows, cols, panels: Vec::new(), size: None }
    }

    /// Add the next panel.
    pub fn panel(mut self, panel: Figure2d) -> Self {
        self.panels.push(panel);
        self
    }

    /// Set the overall size in pixels.
    pub fn size(mut self, width: u32, height: u32) -> Self {
        self.size = Some((width, height));
        self
    }

    /// The overall size in pixels.
    pub fn pixel_size(&self) -> (u32, u32) {
        let band = if self.title.is_empty() { 0 } else { TITLE_BAND };
        let cols = self.cols.clamp(1, 50) as u32;
        let rows = self.rows.clamp(1, 50) as u32;
        self.size.unwrap_or((420 * cols, 320 * rows + band))
    }

    /// Check the shape and every panel.
    pub fn validate(&self) -> Result<(), PlotError> {
        let n = self.panels.len();
        let shape_ok = (1..=50).contains(&self.rows) && (1..=50).contains(&self.cols);
        if !shape_ok || n == 0 || n > self.rows * self.cols {
            return Err(PlotError::BadGrid { rows: self.rows, cols: self.cols, panels: n });
        }
        self.panels.iter().try_for_each(Figure2d::validate)
    }

    pub(crate) fn draw_into(&self, area: &Area) -> Result<(), PlotError> {
        self.validate()?;
        let (w, _) = area.dim_in_pixel();
        let cells_area = if self.title.is_empty() {
            area.clone()
        } else {
            let (band, rest) = area.split_vertically(TITLE_BAND);
            draw::draw_text(
                &band,
                &self.title,
                (w as i32 / 2, 10),
                draw::TITLE_FONT + 2.0,
                HPos::Center,
                VPos::Top,
            )?;
            rest
        };
        let cells = cells_area.split_evenly((self.rows, self.cols));
        for (panel, cell) in self.panels.iter().zip(cells.iter()) {
            panel.draw_into(cell)?;
        }
        Ok(())
    }
}
