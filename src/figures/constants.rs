//! B&S Fig. 10: modal constants c(t) (or their changes c(t) - c(t0)), one panel per constant,
//! every history overlaid, time in reference orbits; the lines break where the basis changes
//! (re-initialisations, drawn as red dashed lines).

use crate::astro::modes::osculating::history::ConstantsHistory;
use crate::plot::{Color, Figure2d, Grid, LineStyle, Series, VLine};

/// What to draw.
#[derive(Debug, Clone, PartialEq)]
pub struct ConstantsFigure {
    /// Title (default: "Modal constants", or "Changes of the modal constants").
    pub title: Option<String>,
    /// Rows and columns of the six panels.
    pub grid: (usize, usize),
    /// Draw c_i(t) - c_i(t0) instead of c_i(t).
    pub changes: bool,
    /// A vertical line after every whole reference orbit.
    pub orbit_lines: bool,
    /// The panel (1..=6) holding the legend; `None`: a key after the title, since six legends
    /// would crowd the panels.
    pub legend: Option<usize>,
    /// Width and height, pixels (default: the plot module's).
    pub size: Option<(u32, u32)>,
}

impl Default for ConstantsFigure {
    fn default() -> Self {
        ConstantsFigure {
            title: None,
            grid: (2, 3),
            changes: false,
            orbit_lines: true,
            legend: None,
            size: None,
        }
    }
}

/// Names of the first colours of [`Color::cycle`], for the key in the title.
const CYCLE_NAMES: [&str; 10] =
    ["blue", "orange", "green", "red", "purple", "brown", "pink", "grey", "olive", "cyan"];

/// The six-panel figure of `histories` (each with its label); `None` without a history. Times
/// are counted in reference orbits of the first history.
pub fn constants(
    histories: &[(&ConstantsHistory, String)],
    opts: &ConstantsFigure,
) -> Option<Grid> {
    let first = histories.first()?.0;
    let title = opts.title.clone().unwrap_or_else(|| {
        if opts.changes { "Changes of the modal constants" } else { "Modal constants" }.to_string()
    });
    let title = if opts.legend.is_none() && histories.len() > 1 {
        let key: Vec<String> = histories
            .iter()
            .enumerate()
            .map(|(k, (_, l))| {
                let style = if k == 0 { "solid" } else { "dashed" };
                format!("{style} {}: {l}", CYCLE_NAMES[k % CYCLE_NAMES.len()])
            })
            .collect();
        format!("{title} ({})", key.join("; "))
    } else {
        title
    };
    let (rows, cols) = opts.grid;
    let mut grid = Grid::new(title, rows, cols);
    if let Some((w, h)) = opts.size {
        grid = grid.size(w, h);
    }
    let orbits = |t: f64| (t - first.t0) / first.period;
    let span = first.times.last().map_or(1.0, |t| orbits(*t));
    let mut reinit: Vec<f64> = histories.iter().flat_map(|(h, _)| h.reinit.clone()).collect();
    reinit.sort_by(f64::total_cmp);
    reinit.dedup();
    for i in 0..6 {
        let sym = if opts.changes { format!("Δc{}", i + 1) } else { format!("c{}", i + 1) };
        let mut fig = Figure2d::new(format!("{sym}: {}", first.names[i]))
            .x_label("t [orbits]")
            .y_label(format!("{sym} [km]"))
            .legend(opts.legend == Some(i + 1));
        for (k, (h, label)) in histories.iter().enumerate() {
            let c0 = h.constants.first().map_or(0.0, |c| c[i]);
            let mut pts = Vec::with_capacity(h.len() + h.reinit.len());
            for s in 0..h.len() {
                if s > 0 && h.segment[s] != h.segment[s - 1] {
                    pts.push([f64::NAN, f64::NAN]); // the basis changes: break the line
                }
                let v = h.constants[s][i] - if opts.changes { c0 } else { 0.0 };
                pts.push([orbits(h.times[s]), v]);
            }
            let style = if k == 0 { LineStyle::Solid } else { LineStyle::Dashed };
            fig = fig
                .series(Series::new(pts).label(label.clone()).style(style).color(Color::cycle(k)));
        }
        if opts.orbit_lines {
            let whole = (span - 1e-9).floor().max(0.0) as usize;
            fig = fig.vlines((1..=whole).map(|k| k as f64));
        }
        for t in &reinit {
            fig = fig.vline(VLine::new(orbits(*t)).style(LineStyle::Dashed).color(Color::RED));
        }
        grid = grid.panel(fig);
    }
    Some(grid)
}
