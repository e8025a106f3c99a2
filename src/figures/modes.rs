//! The in-plane (or 3D) paths of selected modes over a number of orbits: B&S Fig. 2-3
//! (normalised modes, initial points as dots) and, with weights c, the weighted modes
//! c_i psi_i(t) that sum to a relative orbit (Fig. 5-6).

use crate::astro::modes::sweep::sample_times;
use crate::astro::modes::FundamentalSolutions;
use crate::astro::{Mat6, Result, Vec6};
use crate::plot::{Color, Figure, Figure2d, Figure3d, MarkerShape, Markers, Series};

/// The modes to draw and how their columns are scaled.
pub struct ModeSet<'a> {
    /// The fundamental solutions.
    pub modes: &'a dyn FundamentalSolutions,
    /// Length unit of positions ("km" or "LU").
    pub length_unit: &'a str,
    /// Whether the columns are normalised (B&S Eq. 26): dimensionless, so the axes of the
    /// unweighted modes say "normalised" instead of the length unit.
    pub normalised: bool,
}

/// Weights c: draw c_k psi_k instead of the modes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Weights {
    /// The modal constants.
    pub c: Vec6,
    /// Also draw the relative orbit Psi c (in black).
    pub total: bool,
}

/// What to draw.
#[derive(Debug, Clone, PartialEq)]
pub struct ModesFigure {
    /// Title.
    pub title: String,
    /// Periods drawn from the epoch.
    pub orbits: f64,
    /// Samples.
    pub points: usize,
    /// Mode numbers 1..=6 (default: every mode with an in-plane part; all six in 3D).
    pub modes: Option<Vec<usize>>,
    /// Modes drawn as -psi_k (Fig. 2 flips mode 1).
    pub flip: Vec<usize>,
    /// Weights c.
    pub weights: Option<Weights>,
    /// In 3D instead of the radial / along-track plane.
    pub space: bool,
    /// Same scale on the axes.
    pub equal: bool,
    /// A star at the origin (the chief).
    pub chief: bool,
    /// Width and height, pixels (default: the plot module's).
    pub size: Option<(u32, u32)>,
}

impl Default for ModesFigure {
    fn default() -> Self {
        ModesFigure {
            title: String::new(),
            orbits: 1.0,
            points: 400,
            modes: None,
            flip: Vec::new(),
            weights: None,
            space: false,
            equal: true,
            chief: false,
            size: None,
        }
    }
}

/// A mode "has an in-plane part" when its largest radial / along-track excursion exceeds
/// this fraction of its largest position excursion (an out-of-plane mode draws a dot).
const IN_PLANE_FRACTION: f64 = 1e-9;

/// The figure of the modes of `set`. Mode numbers outside 1..=6 are ignored.
pub fn modes(set: &ModeSet, opts: &ModesFigure) -> Result<Figure> {
    let m = set.modes;
    let times = sample_times(m, opts.orbits, opts.points)?;
    let psis: Vec<Mat6> = times.iter().map(|t| m.psi(*t)).collect::<Result<_>>()?;
    let valid = |k: &usize| (1..=6).contains(k);
    let selected: Vec<usize> = match &opts.modes {
        Some(ks) => ks.iter().copied().filter(valid).collect(),
        None if opts.space => (1..=6).collect(),
        None => (1..=6)
            .filter(|k| {
                let big = psis
                    .iter()
                    .map(|p| p.column(k - 1).fixed_rows::<3>(0).norm())
                    .fold(0.0, f64::max);
                let plane =
                    psis.iter().map(|p| p[(0, k - 1)].hypot(p[(1, k - 1)])).fold(0.0, f64::max);
                plane > IN_PLANE_FRACTION * big
            })
            .collect(),
    };
    let names = m.names();
    let weights = opts.weights.map(|w| w.c);
    let unit = if weights.is_some() || !set.normalised { set.length_unit } else { "normalised" };
    let mut paths: Vec<(String, Vec<[f64; 3]>)> = Vec::new();
    for &k in &selected {
        let flipped = opts.flip.contains(&k);
        let mut s = weights.map_or(1.0, |c| c[k - 1]);
        if flipped {
            s = -s;
        }
        let pts = psis
            .iter()
            .map(|p| [s * p[(0, k - 1)], s * p[(1, k - 1)], s * p[(2, k - 1)]])
            .collect();
        let label = match (weights.is_some(), flipped) {
            (true, _) => format!("c{k} psi{k} ({})", names[k - 1]),
            (false, true) => format!("mode {k} flipped ({})", names[k - 1]),
            (false, false) => format!("mode {k} ({})", names[k - 1]),
        };
        paths.push((label, pts));
    }
    let total: Option<Vec<[f64; 3]>> = match opts.weights {
        Some(Weights { c, total: true }) => Some(
            psis.iter()
                .map(|p| {
                    let x: Vec6 = p * c;
                    [x[0], x[1], x[2]]
                })
                .collect(),
        ),
        _ => None,
    };
    let starts: Vec<[f64; 3]> = paths
        .iter()
        .filter_map(|(_, p)| p.first().copied())
        .chain(total.as_ref().and_then(|t| t.first().copied()))
        .collect();
    let (x_label, y_label) = (format!("x (radial) [{unit}]"), format!("y (along-track) [{unit}]"));
    let title = opts.title.clone();
    Ok(if opts.space {
        let mut fig = Figure3d::new(title)
            .x_label(x_label)
            .y_label(y_label)
            .z_label(format!("z (normal) [{unit}]"))
            .equal_aspect(opts.equal);
        for (i, (label, pts)) in paths.into_iter().enumerate() {
            fig = fig.series(Series::new(pts).label(label).color(Color::cycle(i)));
        }
        if let Some(t) = total {
            fig = fig.series(Series::new(t).label("relative orbit").color(Color::BLACK));
        }
        fig = fig.markers(Markers::new(starts).label("initial points").shape(MarkerShape::Dot));
        if opts.chief {
            fig = fig.markers(
                Markers::new([[0.0, 0.0, 0.0]]).label("chief").shape(MarkerShape::Star).size(8),
            );
        }
        if let Some((w, h)) = opts.size {
            fig = fig.size(w, h);
        }
        fig.into()
    } else {
        let xy = |p: [f64; 3]| [p[0], p[1]];
        let mut fig =
            Figure2d::new(title).x_label(x_label).y_label(y_label).equal_aspect(opts.equal);
        for (i, (label, pts)) in paths.into_iter().enumerate() {
            fig = fig
                .series(Series::new(pts.into_iter().map(xy)).label(label).color(Color::cycle(i)));
        }
        if let Some(t) = total {
            fig = fig.series(
                Series::new(t.into_iter().map(xy)).label("relative orbit").color(Color::BLACK),
            );
        }
        fig = fig.markers(
            Markers::new(starts.into_iter().map(xy))
                .label("initial points")
                .shape(MarkerShape::Dot),
        );
        if opts.chief {
            fig = fig.markers(
                Markers::new([[0.0, 0.0]]).label("chief").shape(MarkerShape::Star).size(8),
            );
        }
        if let Some((w, h)) = opts.size {
            fig = fig.size(w, h);
        }
        fig.into()
    })
}
