//! A family of periodic orbits as two panels: period (days) vs Jacobi constant, and the two
//! stability indices vs period, with the linearly stable members marked.

use crate::astro::constants::DAY;
use crate::astro::periodic::families::Family;
use crate::astro::periodic::PeriodicOrbit;
use crate::plot::{Color, Figure2d, Grid, LineStyle, MarkerShape, Markers, Series, VLine};

/// What to draw.
#[derive(Debug, Clone, Default)]
pub struct FamilyFigure<'a> {
    /// Title (default: kind, label and size of the family).
    pub title: Option<String>,
    /// Width and height, pixels (default: the plot module's).
    pub size: Option<(u32, u32)>,
    /// An orbit to mark (a star, and a vertical line at its period).
    pub mark: Option<&'a PeriodicOrbit>,
}

/// The stability indices span orders of magnitude near a bifurcation: they are drawn as
/// sign(nu) log10(1 + |nu|).
fn squash(v: f64) -> f64 {
    v.signum() * (1.0 + v.abs()).log10()
}

/// The two-panel figure of `f`.
pub fn family(f: &Family, opts: &FamilyFigure) -> Grid {
    let days = f.model.tu() / DAY;
    let title = match &opts.title {
        Some(t) => t.clone(),
        None => format!(
            "{} {} {} family ({} members)",
            f.model.system.name,
            f.family.name(),
            f.label(),
            f.members.len()
        ),
    };
    let per: Vec<f64> = f.members.iter().map(|m| m.period * days).collect();
    let cj: Vec<f64> = f.members.iter().map(|m| m.jacobi).collect();
    let stable: Vec<usize> = (0..f.members.len()).filter(|&i| f.members[i].is_stable()).collect();
    let nu = |k: usize| -> Vec<[f64; 2]> {
        f.members.iter().zip(&per).map(|(m, p)| [*p, squash(m.stability[k].re)]).collect()
    };
    let (lo, hi) =
        per.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| (a.min(*p), b.max(*p)));
    let level = |v: f64| Series::new([[lo, squash(v)], [hi, squash(v)]]);
    let mut left = Figure2d::new("period vs Jacobi constant")
        .x_label("Jacobi constant C")
        .y_label("period [d]")
        .series(
            Series::new(cj.iter().zip(&per).map(|(c, p)| [*c, *p]))
                .label("members")
                .color(Color::cycle(0)),
        );
    let mut right = Figure2d::new("stability indices, sign(nu) log10(1 + |nu|)")
        .x_label("period [d]")
        .y_label("index (|nu| <= 1: center pair)")
        .series(Series::new(nu(0)).label("nu1").color(Color::cycle(0)))
        .series(Series::new(nu(1)).label("nu2").color(Color::cycle(1)))
        .series(level(1.0).label("|nu| = 1").color(Color::GRAY).style(LineStyle::Dotted))
        .series(level(-1.0).color(Color::GRAY).style(LineStyle::Dotted));
    if !stable.is_empty() {
        let dots = |pts: Vec<[f64; 2]>| {
            Markers::new(pts).label("stable").shape(MarkerShape::Dot).color(Color::cycle(2)).size(3)
        };
        left = left.markers(dots(stable.iter().map(|&i| [cj[i], per[i]]).collect()));
        right = right.markers(dots(stable.iter().map(|&i| [per[i], 0.0]).collect()));
    }
    if let Some(o) = opts.mark {
        left = left.markers(
            Markers::new([[o.jacobi(), o.period_days()]])
                .label("selected")
                .shape(MarkerShape::Star)
                .size(8),
        );
        right = right.vline(VLine::new(o.period_days()));
    }
    let mut grid = Grid::new(title, 1, 2).panel(left).panel(right);
    if let Some((w, h)) = opts.size {
        grid = grid.size(w, h);
    }
    grid
}
