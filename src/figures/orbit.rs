//! One period of a periodic orbit in the rotating frame (LU), with P2 (named by the system:
//! the Moon, the Earth, Europa...), the libration points L1, L2 and the epoch state: B&S
//! Fig. 14, 17; E&B Fig. 5, 9, 11.

use crate::astro::periodic::PeriodicOrbit;
use crate::astro::Result;
use crate::plot::{Color, Figure, Figure2d, Figure3d, MarkerShape, Markers, Series};

/// How the orbit is shown.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum View {
    /// In 3D.
    Space,
    /// Projected on the plane of two rotating-frame axes (0 = x, 1 = y, 2 = z).
    Plane(usize, usize),
}

/// What to draw.
#[derive(Debug, Clone, PartialEq)]
pub struct OrbitFigure {
    /// 3D or a plane projection.
    pub view: View,
    /// Samples over the period.
    pub points: usize,
    /// Title (default: the orbit's name and period).
    pub title: Option<String>,
    /// Mark P2 (with its name).
    pub moon: bool,
    /// Mark L1 and L2.
    pub lpoints: bool,
    /// Mark the epoch state.
    pub epoch: bool,
    /// Width and height, pixels (default: the plot module's).
    pub size: Option<(u32, u32)>,
}

impl Default for OrbitFigure {
    fn default() -> Self {
        OrbitFigure {
            view: View::Space,
            points: 600,
            title: None,
            moon: true,
            lpoints: true,
            epoch: true,
            size: None,
        }
    }
}

/// How an orbit is named in titles and summaries: what was found ("halo L2 north", "dro",
/// "custom (south)"), see [`PeriodicOrbit::label`].
pub fn name(o: &PeriodicOrbit) -> String {
    o.label()
}

/// A body's name as a label: "moon" -> "Moon"; "P2" for a custom system stays.
pub fn body_label(name: &str) -> String {
    let mut c = name.chars();
    match c.next() {
        Some(f) => f.to_uppercase().chain(c).collect(),
        None => String::new(),
    }
}

fn moon<const D: usize>(m: Markers<D>, name: &str) -> Markers<D> {
    m.label(body_label(name)).shape(MarkerShape::Dot).color(Color::GRAY).size(7)
}

fn epoch<const D: usize>(m: Markers<D>) -> Markers<D> {
    m.label("epoch").shape(MarkerShape::Triangle).color(Color::cycle(1))
}

/// The figure of one period of `o`.
pub fn orbit(o: &PeriodicOrbit, opts: &OrbitFigure) -> Result<Figure> {
    let title = match &opts.title {
        Some(t) => t.clone(),
        None => format!("{} {}, T = {:.4} d", o.model.system.name, name(o), o.period_days()),
    };
    let states = o.trajectory(opts.points)?;
    let p2_name = o.model.system.primaries[1];
    let p2 = o.model.dynamics.primary2();
    let p2 = [p2.x, p2.y, p2.z];
    let lps: Vec<[f64; 3]> = [1usize, 2]
        .iter()
        .map(|&k| o.model.dynamics.collinear_point(k).map(|p| [p.x, p.y, p.z]))
        .collect::<Result<_>>()?;
    let x0 = [o.state0[0], o.state0[1], o.state0[2]];
    let path = states.iter().map(|(_, x)| [x[0], x[1], x[2]]);
    let names = ["x [LU]", "y [LU]", "z [LU]"];
    Ok(match opts.view {
        View::Space => {
            let mut fig = Figure3d::new(title)
                .labels(names[0], names[1], names[2])
                .equal_aspect(true)
                .series(Series::new(path).label("orbit").color(Color::cycle(0)));
            if opts.moon {
                fig = fig.markers(moon(Markers::new([p2]), p2_name));
            }
            if opts.lpoints {
                fig = fig.markers(Markers::new(lps).label("L1, L2").shape(MarkerShape::Cross));
            }
            if opts.epoch {
                fig = fig.markers(epoch(Markers::new([x0])));
            }
            if let Some((w, h)) = opts.size {
                fig = fig.size(w, h);
            }
            fig.into()
        }
        View::Plane(i, j) => {
            let pt = |v: [f64; 3]| [v[i], v[j]];
            let mut fig = Figure2d::new(title)
                .x_label(names[i])
                .y_label(names[j])
                .equal_aspect(true)
                .series(Series::new(path.map(pt)).label("orbit").color(Color::cycle(0)));
            if opts.moon {
                fig = fig.markers(moon(Markers::new([pt(p2)]), p2_name));
            }
            if opts.lpoints {
                let l = Markers::new(lps.into_iter().map(pt));
                fig = fig.markers(l.label("L1, L2").shape(MarkerShape::Cross));
            }
            if opts.epoch {
                fig = fig.markers(epoch(Markers::new([pt(x0)])));
            }
            if let Some((w, h)) = opts.size {
                fig = fig.size(w, h);
            }
            fig.into()
        }
    })
}
