//! A 3D figure: lines and markers in a box with ticks, seen from an elevation and an
//! azimuth; z points up.

use super::draw::{self, Area, Legend, Px, PxF, Sample};
use super::model::{Color, Markers3d, Series3d};
use super::{check_markers, check_series, PlotError};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};
use plotters::style::Color as _;

/// A 3D figure. Build it with [`Figure3d::new`] and the chained setters.
///
/// ```
/// use relmo::plot::{Figure3d, Series};
/// let fig = Figure3d::new("Halo")
///     .labels("x [km]", "y [km]", "z [km]")
///     .series(Series::new([[0.0, 0.0, 0.0], [1.0, 1.0, 2.0]]).label("orbit"))
///     .view(30.0, 45.0);
/// assert!(relmo::plot::render_svg(&fig).unwrap().contains("orbit"));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Figure3d {
    /// Title above the plot (empty: none).
    pub title: String,
    /// Label of the x axis, with its unit.
    pub x_label: String,
    /// Label of the y axis, with its unit.
    pub y_label: String,
    /// Label of the (vertical) z axis, with its unit.
    pub z_label: String,
    /// Lines, drawn in order.
    pub series: Vec<Series3d>,
    /// Marker sets, drawn over the lines.
    pub markers: Vec<Markers3d>,
    /// Same data units per pixel on all axes (every range widened to the largest).
    pub equal_aspect: bool,
    /// Draw a legend (to the right of the box) of the labelled series and markers.
    pub legend: bool,
    /// Width and height in pixels.
    pub size: (u32, u32),
    /// Viewing direction: (elevation above the x-y plane, azimuth about z), degrees.
    pub view: (f64, f64),
}

impl Figure3d {
    /// An empty figure titled `title`, 800x700 px, with a legend, viewed from
    /// elevation 20 deg, azimuth 30 deg.
    pub fn new(title: impl Into<String>) -> Self {
        Figure3d {
            title: title.into(),
            x_label: String::new(),
            y_label: String::new(),
            z_label: String::new(),
            series: Vec::new(),
            markers: Vec::new(),
            equal_aspect: false,
            legend: true,
            size: (800, 700),
            view: (20.0, 30.0),
        }
    }

    /// Set the three axis labels (with units).
    pub fn labels(
        mut self,
        x: impl Into<String>,
        y: impl Into<String>,
        z: impl Into<String>,
    ) -> Self {
        self.x_label = x.into();
        self.y_label = y.into();
        self.z_label = z.into();
        self
    }

    /// Set the x axis label.
    pub fn x_label(mut self, label: impl Into<String>) -> Self {
        self.x_label = label.into();
        self
    }

    /// Set the y axis label.
    pub fn y_label(mut self, label: impl Into<String>) -> Self {
        self.y_label = label.into();
        self
    }

    /// Set the z axis label.
    pub fn z_label(mut self, label: impl Into<String>) -> Self {
        self.z_label = label.into();
        self
    }

    /// Add a series.
    pub fn series(mut self, series: Series3d) -> Self {
        self.series.push(series);
        self
    }

    /// Add a marker set.
    pub fn markers(mut self, markers: Markers3d) -> Self {
        self.markers.push(markers);
        self
    }

    /// Same data units per pixel on all axes.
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

    /// Set the viewing direction: elevation and azimuth in degrees.
    pub fn view(mut self, elevation: f64, azimuth: f64) -> Self {
        self.view = (elevation, azimuth);
        self
    }

    /// Check the data (see [`Figure2d::validate`](super::Figure2d::validate)).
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
        if !(self.view.0.is_finite() && self.view.1.is_finite()) {
            return Err(PlotError::BadValue {
                what: format!("figure \"{}\": view", self.title),
                value: format!("[{}, {}]", self.view.0, self.view.1),
                why: "elevation and azimuth must be finite (degrees)",
            });
        }
        for (axis, r) in ["x", "y", "z"].iter().zip(self.ranges()) {
            draw::check_span(format!("figure \"{}\": {axis} axis", self.title), r)?;
        }
        Ok(())
    }

    /// The x, y, z ranges shown.
    pub fn ranges(&self) -> [(f64, f64); 3] {
        let mut out = [(0.0, 1.0); 3];
        for (k, r) in out.iter_mut().enumerate() {
            let vals = self.series.iter().flat_map(|s| s.points.iter().map(move |p| p[k]));
            let vals =
                vals.chain(self.markers.iter().flat_map(|m| m.points.iter().map(move |p| p[k])));
            let (lo, hi) = draw::extent(vals).unwrap_or((0.0, 1.0));
            *r = draw::auto_range(lo, hi);
        }
        if self.equal_aspect {
            let half = out.iter().map(|r| 0.5 * (r.1 - r.0)).fold(0.0, f64::max);
            for r in out.iter_mut() {
                let mid = 0.5 * (r.0 + r.1);
                *r = (mid - half, mid + half);
            }
        }
        out
    }

    fn legend_box(&self) -> Legend {
        let mut legend = Legend::default();
        if !self.legend {
            return legend;
        }
        for (i, s) in self.series.iter().enumerate() {
            if let Some(label) = &s.label {
                let color = s.color.unwrap_or_else(|| Color::cycle(i));
                legend
                    .entries
                    .push((label.clone(), Sample::Line { style: s.style, color, width: s.width }));
            }
        }
        for m in &self.markers {
            if let Some(label) = &m.label {
                let color = m.color.unwrap_or(Color::BLACK);
                legend
                    .entries
                    .push((label.clone(), Sample::Marker { shape: m.shape, color, size: m.size }));
            }
        }
        legend
    }

    /// Draw the figure into `area`.
    pub(crate) fn draw_into(&self, area: &Area) -> Result<(), PlotError> {
        self.validate()?;
        let (w, _) = area.dim_in_pixel();
        let w = w as i32;
        let legend = self.legend_box();
        let reserve = if legend.is_empty() { 0 } else { legend.size().0 + 16 };
        let top = if self.title.is_empty() { 12 } else { 34 };
        draw::draw_text(
            area,
            &self.title,
            (draw::centred_x((w - reserve) / 2, &self.title, draw::TITLE_FONT, w), 8),
            draw::TITLE_FONT,
            HPos::Center,
            VPos::Top,
        )?;

        let [xr, yr, zr] = self.ranges();
        // plotters' 3D axes are (horizontal, vertical, depth), a right-handed set: data
        // (x, y, z) goes to plotters (y, z, x), a cyclic permutation, so that z points up
        // and the frame stays right-handed.
        let mut chart = ChartBuilder::on(area)
            .margin_top(top)
            .margin_left(20)
            .margin_bottom(20)
            .margin_right(reserve + 20)
            .build_cartesian_3d(yr.0..yr.1, zr.0..zr.1, xr.0..xr.1)
            .map_err(draw::render_err)?;
        let (elevation, azimuth) = (self.view.0.to_radians(), self.view.1.to_radians());
        chart.with_projection(|mut pb| {
            pb.pitch = elevation;
            pb.yaw = azimuth;
            pb.scale = 0.8;
            pb.into_matrix()
        });
        let xf = draw::tick_formatter(xr.0, xr.1);
        let yf = draw::tick_formatter(yr.0, yr.1);
        let zf = draw::tick_formatter(zr.0, zr.1);
        chart
            .configure_axes()
            .x_formatter(&yf)
            .y_formatter(&zf)
            .z_formatter(&xf)
            .x_labels(5)
            .y_labels(5)
            .z_labels(5)
            .label_style(("sans-serif", draw::TICK_FONT))
            .light_grid_style(RGBColor(238, 238, 238))
            .bold_grid_style(RGBColor(210, 210, 210))
            .axis_panel_style(RGBColor(250, 250, 250).filled())
            .draw()
            .map_err(draw::render_err)?;

        let base = area.get_base_pixel();
        let plotting = chart.plotting_area();
        let project = |p: &[f64; 3]| -> Option<Px> {
            if p.iter().all(|v| v.is_finite()) {
                let (x, y) = plotting.map_coordinate(&(p[1], p[2], p[0]));
                Some((x - base.0, y - base.1))
            } else {
                None
            }
        };

        // The same projection in floating point, for sub-pixel curves: plotters maps each
        // axis linearly onto an integer cube and projects it with an affine matrix, both
        // rounded to whole pixels.
        let spec = plotting.as_coord_spec();
        let m = *spec.projection().as_ref();
        let (lo, hi) = (spec.map_3d(&yr.0, &zr.0, &xr.0), spec.map_3d(&yr.1, &zr.1, &xr.1));
        let axis = |v: f64, r: (f64, f64), a: i32, b: i32| {
            a as f64 + (v - r.0) / (r.1 - r.0) * (b - a) as f64
        };
        let project_f = |p: &[f64; 3]| -> PxF {
            if !p.iter().all(|v| v.is_finite()) {
                return (f64::NAN, f64::NAN);
            }
            let c = [
                axis(p[1], yr, lo.0, hi.0),
                axis(p[2], zr, lo.1, hi.1),
                axis(p[0], xr, lo.2, hi.2),
            ];
            let row = |r: usize| c[0] * m[r][0] + c[1] * m[r][1] + c[2] * m[r][2] + m[r][3];
            (row(0) - base.0 as f64, row(1) - base.1 as f64)
        };

        // Axis titles: x and y beyond the middle of the front bottom edge, away from the
        // box centre; z above the top of the leftmost vertical edge (where its ticks are).
        let centre = project(&[0.5 * (xr.0 + xr.1), 0.5 * (yr.0 + yr.1), 0.5 * (zr.0 + zr.1)]);
        let bottom_label = |candidates: [[f64; 3]; 2]| -> Option<Px> {
            let best = candidates.iter().filter_map(&project).max_by_key(|p| p.1)?;
            let c = centre?;
            let (dx, dy) = ((best.0 - c.0) as f64, (best.1 - c.1) as f64);
            let n = (dx * dx + dy * dy).sqrt().max(1.0);
            Some((best.0 + (dx / n * 45.0) as i32, best.1 + (dy / n * 45.0) as i32))
        };
        let (xm, ym) = (0.5 * (xr.0 + xr.1), 0.5 * (yr.0 + yr.1));
        let z_label = [(xr.0, yr.0), (xr.0, yr.1), (xr.1, yr.0), (xr.1, yr.1)]
            .iter()
            .filter_map(|&(x, y)| project(&[x, y, zr.1]))
            .min_by_key(|p| p.0)
            // Centred text must not run off the left edge of the figure.
            .map(|(x, y)| {
                (x.max(draw::text_width(&self.z_label, draw::LABEL_FONT) / 2 + 4), y - 22)
            });
        let labels = [
            (&self.x_label, bottom_label([[xm, yr.0, zr.0], [xm, yr.1, zr.0]])),
            (&self.y_label, bottom_label([[xr.0, ym, zr.0], [xr.1, ym, zr.0]])),
            (&self.z_label, z_label),
        ];
        for (text, at) in labels {
            if let Some(at) = at {
                draw::draw_text(area, text, at, draw::LABEL_FONT, HPos::Center, VPos::Center)?;
            }
        }

        for (i, s) in self.series.iter().enumerate() {
            let color = s.color.unwrap_or_else(|| Color::cycle(i));
            let projected: Vec<PxF> = s.points.iter().map(project_f).collect();
            let thinned = draw::thin(&projected, draw::THIN_PX);
            for run in thinned.split(|p| !p.0.is_finite()) {
                if !run.is_empty() {
                    draw::draw_path(area, run, s.style, color, s.width)?;
                }
            }
        }
        for m in &self.markers {
            let color = m.color.unwrap_or(Color::BLACK);
            for px in m.points.iter().filter_map(&project) {
                draw::draw_marker(area, px, m.shape, m.size, color)?;
            }
        }
        if !legend.is_empty() {
            legend.draw(area, (w - reserve + 4, top + 10))?;
        }
        Ok(())
    }
}
