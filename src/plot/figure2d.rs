//! A 2D figure: lines, markers and vertical lines on x-y axes with a title, axis labels,
//! a legend, automatic ranges and an optional equal aspect ratio.

use super::draw::{self, Area, Legend, PixelRect, PxF, Sample};
use super::model::{Color, Markers2d, Series2d, VLine};
use super::{check_markers, check_series, PlotError};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

/// A 2D figure. Build it with [`Figure2d::new`] and the chained setters, then write it
/// with [`write_svg`](super::write_svg).
///
/// ```
/// use relmo::plot::{Figure2d, Series, Markers, MarkerShape, VLine};
/// let fig = Figure2d::new("Drift mode")
///     .x_label("y [km]")
///     .y_label("x [km]")
///     .series(Series::new([[0.0, 0.0], [1.0, 2.0], [2.0, 1.0]]).label("mode 6"))
///     .markers(Markers::new([[0.0, 0.0]]).label("start").shape(MarkerShape::Triangle))
///     .vline(VLine::new(1.5))
///     .equal_aspect(true);
/// let svg = relmo::plot::render_svg(&fig).unwrap();
/// assert!(svg.contains("Drift mode"));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Figure2d {
    /// Title above the plot (empty: none).
    pub title: String,
    /// Label of the x axis, with its unit (`"t [s]"`).
    pub x_label: String,
    /// Label of the y axis, with its unit.
    pub y_label: String,
    /// Lines, drawn in order.
    pub series: Vec<Series2d>,
    /// Marker sets, drawn over the lines.
    pub markers: Vec<Markers2d>,
    /// Vertical lines, drawn under the lines.
    pub vlines: Vec<VLine>,
    /// Same data units per pixel on both axes (the smaller range is expanded).
    pub equal_aspect: bool,
    /// Draw a legend of the labelled series and markers.
    pub legend: bool,
    /// Width and height in pixels (ignored for a panel of a [`Grid`](super::Grid)).
    pub size: (u32, u32),
    /// Fixed x range (none: automatic).
    pub x_range: Option<(f64, f64)>,
    /// Fixed y range (none: automatic).
    pub y_range: Option<(f64, f64)>,
}

/// Where a 2D figure puts things, in pixels of the figure, and how data maps to pixels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Layout2d {
    /// The plotting rectangle (inside the axes).
    pub plot: PixelRect,
    /// The x range shown, left to right.
    pub x_range: (f64, f64),
    /// The y range shown, bottom to top.
    pub y_range: (f64, f64),
    /// Top-left corner of the legend box, if there is a legend.
    pub legend_at: Option<(i32, i32)>,
}

impl Layout2d {
    /// Pixel position (x right, y down) of data point `(x, y)`.
    pub fn to_pixel(&self, x: f64, y: f64) -> (f64, f64) {
        let (sx, sy) = self.scale();
        (
            self.plot.left as f64 + (x - self.x_range.0) * sx,
            self.plot.bottom as f64 - (y - self.y_range.0) * sy,
        )
    }

    /// Pixels per data unit along x and along y (equal when the aspect is equal).
    pub fn scale(&self) -> (f64, f64) {
        (
            self.plot.width() as f64 / (self.x_range.1 - self.x_range.0),
            self.plot.height() as f64 / (self.y_range.1 - self.y_range.0),
        )
    }
}

const OUTER: i32 = 12;
const TITLE_BAND: i32 = 34;
const TICK_AREA: i32 = 26;
const DESC_AREA: i32 = 26;

impl Figure2d {
    /// An empty figure titled `title`, 800x600 px, with a legend, automatic ranges.
    pub fn new(title: impl Into<String>) -> Self {
        Figure2d {
            title: title.into(),
            x_label: String::new(),
            y_label: String::new(),
            series: Vec::new(),
            markers: Vec::new(),
            vlines: Vec::new(),
            equal_aspect: false,
            legend: true,
            size: (800, 600),
            x_range: None,
            y_range: None,
        }
    }

    /// Set the x axis label (with unit).
    pub fn x_label(mut self, label: impl Into<String>) -> Self {
        self.x_label = label.into();
        self
    }

    /// Set the y axis label (with unit).
    pub fn y_label(mut self, label: impl Into<String>) -> Self {
        self.y_label = label.into();
        self
    }

    /// Add a series.
    pub fn series(mut self, series: Series2d) -> Self {
        self.series.push(series);
        self
    }

    /// Add a marker set.
    pub fn markers(mut self, markers: Markers2d) -> Self {
        self.markers.push(markers);
        self
    }

    /// Add a vertical line.
    pub fn vline(mut self, vline: VLine) -> Self {
        self.vlines.push(vline);
        self
    }

    /// Add dotted grey vertical lines at each `x` (burn times).
    pub fn vlines(mut self, xs: impl IntoIterator<Item = f64>) -> Self {
        self.vlines.extend(xs.into_iter().map(VLine::new));
        self
    }

    /// Same data units per pixel on both axes.
    pub fn equal_aspect(mut self, equal: bool) -> Self {
        self.equal_aspect = equal;
        self
    }

    /// Show or hide the legend.
    pub fn legend(mut self, legend: bool) -> Self {
        self.legend = legend;
        self
    }

    /// Set the size in pixels.
    pub fn size(mut self, width: u32, height: u32) -> Self {
        self.size = (width, height);
        self
    }

    /// Fix the x range.
    pub fn x_range(mut self, lo: f64, hi: f64) -> Self {
        self.x_range = Some((lo, hi));
        self
    }

    /// Fix the y range.
    pub fn y_range(mut self, lo: f64, hi: f64) -> Self {
        self.y_range = Some((lo, hi));
        self
    }

    /// Check the data: every series and marker set has a finite point, something is
    /// drawn, vertical lines and fixed ranges are finite.
    pub fn validate(&self) -> Result<(), PlotError> {
        let name = |kind: &str, i: usize, label: &Option<String>| match label {
            Some(l) => format!("figure \"{}\": {kind} {} (\"{l}\")", self.title, i + 1),
            None => format!("figure \"{}\": {kind} {}", self.title, i + 1),
        };
        for (i, s) in self.series.iter().enumerate() {
            check_series(&name("series", i, &s.label), &s.points)?;
        }
        for (i, m) in self.markers.iter().enumerate() {
            check_markers(&name("markers", i, &m.label), &m.points)?;
        }
        if self.series.is_empty() && self.markers.is_empty() {
            return Err(PlotError::NothingToDraw { title: self.title.clone() });
        }
        for v in &self.vlines {
            if !v.x.is_finite() {
                return Err(PlotError::BadValue {
                    what: format!("figure \"{}\": vertical line", self.title),
                    value: v.x.to_string(),
                    why: "must be finite",
                });
            }
        }
        for (axis, r) in [("x range", self.x_range), ("y range", self.y_range)] {
            if let Some((lo, hi)) = r {
                if !(lo.is_finite() && hi.is_finite() && lo < hi) {
                    return Err(PlotError::BadValue {
                        what: format!("figure \"{}\": {axis}", self.title),
                        value: format!("[{lo}, {hi}]"),
                        why: "need finite lo < hi",
                    });
                }
            }
        }
        let (xr, yr) = self.data_ranges();
        draw::check_span(format!("figure \"{}\": x axis", self.title), xr)?;
        draw::check_span(format!("figure \"{}\": y axis", self.title), yr)?;
        Ok(())
    }

    /// Where everything goes at the figure's own size.
    pub fn layout(&self) -> Result<Layout2d, PlotError> {
        let (w, h) = self.size;
        check_size(w, h)?;
        self.layout_in(w as i32, h as i32)
    }

    fn data_ranges(&self) -> ((f64, f64), (f64, f64)) {
        let xs = self.series.iter().flat_map(|s| s.points.iter().map(|p| p[0]));
        let xs = xs.chain(self.markers.iter().flat_map(|m| m.points.iter().map(|p| p[0])));
        let xs = xs.chain(self.vlines.iter().map(|v| v.x));
        let ys = self.series.iter().flat_map(|s| s.points.iter().map(|p| p[1]));
        let ys = ys.chain(self.markers.iter().flat_map(|m| m.points.iter().map(|p| p[1])));
        let auto = |e: Option<(f64, f64)>| {
            let (lo, hi) = e.unwrap_or((0.0, 1.0));
            draw::auto_range(lo, hi)
        };
        let xr = self.x_range.unwrap_or_else(|| auto(draw::extent(xs)));
        let yr = self.y_range.unwrap_or_else(|| auto(draw::extent(ys)));
        (xr, yr)
    }

    pub(crate) fn legend_box(&self) -> Legend {
        let mut legend = Legend::default();
        if !self.legend {
            return legend;
        }
        for (i, s) in self.series.iter().enumerate() {
            if let Some(label) = &s.label {
                let color = s.color.unwrap_or_else(|| Color::cycle(i));
                let sample = Sample::Line { style: s.style, color, width: s.width };
                legend.entries.push((label.clone(), sample));
            }
        }
        for m in &self.markers {
            if let Some(label) = &m.label {
                let color = m.color.unwrap_or(Color::BLACK);
                let sample = Sample::Marker { shape: m.shape, color, size: m.size };
                legend.entries.push((label.clone(), sample));
            }
        }
        legend
    }

    /// The layout in a `w` x `h` pixel area (validated data assumed).
    pub(crate) fn layout_in(&self, w: i32, h: i32) -> Result<Layout2d, PlotError> {
        let (xr, yr) = self.data_ranges();
        let legend = self.legend_box();
        let inside = self.place(w, h, xr, yr, 0);
        // Equal aspect widens one range, possibly past the largest double.
        draw::check_span(format!("figure \"{}\": x axis", self.title), inside.x_range)?;
        draw::check_span(format!("figure \"{}\": y axis", self.title), inside.y_range)?;
        if legend.is_empty() {
            return Ok(inside);
        }
        let (lw, lh) = legend.size();
        // Try the four inner corners; the first one no data runs through wins.
        let inset = 8;
        let p = inside.plot;
        let corners = [
            (p.right - inset - lw, p.top + inset),
            (p.left + inset, p.top + inset),
            (p.right - inset - lw, p.bottom - inset - lh),
            (p.left + inset, p.bottom - inset - lh),
        ];
        let fits = lw + 2 * inset < p.width() && lh + 2 * inset < p.height();
        if fits {
            let paths = self.pixel_paths(&inside);
            for (x, y) in corners {
                let bx =
                    PixelRect { left: x - 4, top: y - 4, right: x + lw + 4, bottom: y + lh + 4 };
                if !self.hits(&inside, &paths, &bx) {
                    return Ok(Layout2d { legend_at: Some((x, y)), ..inside });
                }
            }
        }
        // Every corner has data: put the legend outside, to the right of the plot.
        let mut outside = self.place(w, h, xr, yr, lw + 12);
        outside.legend_at = Some((outside.plot.right + 12, outside.plot.top));
        Ok(outside)
    }

    /// Whether any line, marker or vertical line passes through `bx`.
    fn hits(&self, layout: &Layout2d, paths: &[Vec<Vec<PxF>>], bx: &PixelRect) -> bool {
        if paths.iter().flatten().any(|path| bx.hit_by_path(path)) {
            return true;
        }
        for m in &self.markers {
            let r = m.size as i32 * 3 / 2 + 1;
            for p in &m.points {
                let (x, y) = layout.to_pixel(p[0], p[1]);
                if x.is_finite() && y.is_finite() {
                    let (x, y) = (x.round() as i32, y.round() as i32);
                    let mb = PixelRect { left: x - r, top: y - r, right: x + r, bottom: y + r };
                    if mb.overlaps(bx) {
                        return true;
                    }
                }
            }
        }
        self.vlines.iter().any(|v| {
            let x = layout.to_pixel(v.x, 0.0).0.round() as i32;
            x >= bx.left && x <= bx.right
        })
    }

    /// Axes rectangle and ranges for a `w` x `h` area with `reserve` pixels kept free on
    /// the right (for an outside legend).
    fn place(&self, w: i32, h: i32, xr: (f64, f64), yr: (f64, f64), reserve: i32) -> Layout2d {
        let top = if self.title.is_empty() { OUTER } else { TITLE_BAND };
        let bottom = OUTER + TICK_AREA + if self.x_label.is_empty() { 0 } else { DESC_AREA };
        let fmt = draw::tick_formatter(yr.0, yr.1);
        let tick_w = [yr.0, yr.1, 0.5 * (yr.0 + yr.1)]
            .iter()
            .map(|v| draw::text_width(&fmt(v), draw::TICK_FONT))
            .max()
            .unwrap_or(0)
            .max(20);
        let left = OUTER + tick_w + 12 + if self.y_label.is_empty() { 0 } else { DESC_AREA };
        let right = OUTER + 10 + reserve;
        let plot = PixelRect {
            left,
            top,
            right: (w - right).max(left + 10),
            bottom: (h - bottom).max(top + 10),
        };
        let (mut xr, mut yr) = (xr, yr);
        if self.equal_aspect {
            let sx = plot.width() as f64 / (xr.1 - xr.0);
            let sy = plot.height() as f64 / (yr.1 - yr.0);
            let s = sx.min(sy);
            let grow = |r: (f64, f64), px: i32| {
                let half = 0.5 * px as f64 / s;
                let mid = 0.5 * (r.0 + r.1);
                (mid - half, mid + half)
            };
            xr = grow(xr, plot.width());
            yr = grow(yr, plot.height());
        }
        Layout2d { plot, x_range: xr, y_range: yr, legend_at: None }
    }

    /// Every series as clipped pixel polylines.
    fn pixel_paths(&self, layout: &Layout2d) -> Vec<Vec<Vec<PxF>>> {
        self.series
            .iter()
            .map(|s| {
                let pts: Vec<(f64, f64)> =
                    s.points.iter().map(|p| layout.to_pixel(p[0], p[1])).collect();
                draw::clipped_paths(&pts, &layout.plot)
            })
            .collect()
    }

    /// Draw the figure into `area` (its whole extent).
    pub(crate) fn draw_into(&self, area: &Area) -> Result<(), PlotError> {
        self.validate()?;
        let (w, h) = area.dim_in_pixel();
        let layout = self.layout_in(w as i32, h as i32)?;
        let p = layout.plot;
        let title_x =
            draw::centred_x(p.left + p.width() / 2, &self.title, draw::TITLE_FONT, w as i32);
        draw::draw_text(
            area,
            &self.title,
            (title_x, 8),
            draw::TITLE_FONT,
            HPos::Center,
            VPos::Top,
        )?;

        // Axes, grid and tick labels from plotters, on exactly our plotting rectangle.
        let x_area = TICK_AREA + if self.x_label.is_empty() { 0 } else { DESC_AREA };
        let y_area = p.left - OUTER;
        let (xr, yr) = (layout.x_range, layout.y_range);
        let mut chart = ChartBuilder::on(area)
            .margin_top(p.top)
            .margin_left(OUTER)
            .margin_right(w as i32 - p.right)
            .margin_bottom(h as i32 - p.bottom - x_area)
            .x_label_area_size(x_area)
            .y_label_area_size(y_area)
            .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)
            .map_err(draw::render_err)?;
        let xf = draw::tick_formatter(xr.0, xr.1);
        let yf = draw::tick_formatter(yr.0, yr.1);
        let nx = (p.width() / 90).clamp(2, 10) as usize;
        let ny = (p.height() / 45).clamp(3, 10) as usize;
        chart
            .configure_mesh()
            .x_desc(self.x_label.as_str())
            .y_desc(self.y_label.as_str())
            .x_labels(nx)
            .y_labels(ny)
            .x_label_formatter(&xf)
            .y_label_formatter(&yf)
            .label_style(("sans-serif", draw::TICK_FONT))
            .axis_desc_style(("sans-serif", draw::LABEL_FONT))
            .bold_line_style(RGBColor(222, 222, 222))
            .light_line_style(RGBColor(244, 244, 244))
            .axis_style(RGBColor(60, 60, 60))
            .draw()
            .map_err(draw::render_err)?;

        for v in &self.vlines {
            let (x, _) = layout.to_pixel(v.x, 0.0);
            if x >= p.left as f64 && x <= p.right as f64 {
                let (top, bottom) = (p.top as f64, p.bottom as f64);
                draw::draw_path(area, &[(x, top), (x, bottom)], v.style, v.color, 1)?;
            }
        }
        for (i, (s, paths)) in self.series.iter().zip(self.pixel_paths(&layout)).enumerate() {
            let color = s.color.unwrap_or_else(|| Color::cycle(i));
            for path in &paths {
                draw::draw_path(area, path, s.style, color, s.width)?;
            }
        }
        for m in &self.markers {
            let color = m.color.unwrap_or(Color::BLACK);
            for pt in &m.points {
                let (x, y) = layout.to_pixel(pt[0], pt[1]);
                if !(x.is_finite() && y.is_finite()) {
                    continue;
                }
                let at = (x.round() as i32, y.round() as i32);
                if p.contains(at) {
                    draw::draw_marker(area, at, m.shape, m.size, color)?;
                }
            }
        }
        if let Some(at) = layout.legend_at {
            self.legend_box().draw(area, at)?;
        }
        Ok(())
    }
}

/// Refuse sizes no figure fits in.
pub(crate) fn check_size(w: u32, h: u32) -> Result<(), PlotError> {
    if !(100..=20_000).contains(&w) || !(100..=20_000).contains(&h) {
        return Err(PlotError::BadValue {
            what: "figure size".to_string(),
            value: format!("{w}x{h}"),
            why: "width and height must be 100..=20000 px",
        });
    }
    Ok(())
}
