//! Periodic orbits of the CR3BP: differential correction ([`corrector`]), continuation
//! ([`continuation`]), the halo / NRHO, planar and vertical Lyapunov and DRO families
//! ([`families`]), started from the linearisation about the libration point and a small
//! retrograde orbit about P2 (`guesses.rs`), and the geometry of an orbit ([`geometry`]).
//!
//! A [`PeriodicOrbit`] is a corrected orbit with its epoch state, period, monodromy, the
//! closure of one full period, its extents and closest approaches, and a warning for every
//! primary it passes inside; it is a [`PeriodicChief`] for the Floquet analysis.
//!
//! Epochs (REPRO.md): halo and Lyapunov orbits start at the xz-plane crossing farther from P2
//! (apolune); DROs at the x-axis crossing between L1 and P2 (ydot > 0); vertical Lyapunov
//! orbits at their z > 0 crossing (both crossings are equally far from P2).

pub mod continuation;
pub mod corrector;
pub mod families;
pub mod geometry;
mod guesses;

use crate::astro::dynamics::cr3bp::Cr3bpModel;
use crate::astro::dynamics::Dynamics;
use crate::astro::integrate::{propagate, propagate_stm, Options, StmTrajectory};
use crate::astro::monodromy::spectrum;
use crate::astro::monodromy::PeriodicChief;
use crate::astro::{Error, Mat6, Result, Vec3, Vec6};
use corrector::{Constraint, Correction, CorrectorOptions};
pub use geometry::{Extents, Sampling};
use nalgebra::Complex;

/// What kind of orbit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum OrbitKind {
    /// Halo (3D, symmetric about the xz-plane), including the near-rectilinear ones.
    Halo,
    /// Lyapunov orbit about a collinear point (planar, or vertical: see [`FamilyKind`]).
    Lyapunov,
    /// Distant retrograde orbit about P2.
    Dro,
    /// A user's orbit corrected as given.
    Custom,
}

impl OrbitKind {
    /// Lower-case name.
    pub fn name(self) -> &'static str {
        match self {
            OrbitKind::Halo => "halo",
            OrbitKind::Lyapunov => "lyapunov",
            OrbitKind::Dro => "dro",
            OrbitKind::Custom => "custom",
        }
    }
}

/// The family an orbit was taken from: [`OrbitKind`] with the planar and vertical Lyapunov
/// families told apart.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum FamilyKind {
    /// Halo (north/south), from its bifurcation with the planar Lyapunov family.
    Halo,
    /// Planar Lyapunov orbits about L1, L2 or L3.
    PlanarLyapunov,
    /// Vertical Lyapunov (figure-eight) orbits about L1, L2 or L3.
    VerticalLyapunov,
    /// Distant retrograde orbits about P2.
    Dro,
}

impl FamilyKind {
    /// Lower-case name ("halo", "lyapunov", "vertical", "dro").
    pub fn name(self) -> &'static str {
        match self {
            FamilyKind::Halo => "halo",
            FamilyKind::PlanarLyapunov => "lyapunov",
            FamilyKind::VerticalLyapunov => "vertical",
            FamilyKind::Dro => "dro",
        }
    }
    /// The orbit kind of its members.
    pub fn orbit_kind(self) -> OrbitKind {
        match self {
            FamilyKind::Halo => OrbitKind::Halo,
            FamilyKind::PlanarLyapunov | FamilyKind::VerticalLyapunov => OrbitKind::Lyapunov,
            FamilyKind::Dro => OrbitKind::Dro,
        }
    }
    /// Whether the members leave the xy-plane.
    pub fn spatial(self) -> bool {
        matches!(self, FamilyKind::Halo | FamilyKind::VerticalLyapunov)
    }
    /// The epoch rule of its members (REPRO.md).
    pub fn epoch_rule(self) -> EpochRule {
        match self {
            FamilyKind::Halo | FamilyKind::PlanarLyapunov => EpochRule::FarFromP2,
            FamilyKind::Dro => EpochRule::NearSideOfP2,
            FamilyKind::VerticalLyapunov => EpochRule::AsGiven,
        }
    }
}

/// Northern (z > 0 at the epoch crossing) or southern halo branch.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Branch {
    /// z > 0 at the epoch (apolune) crossing.
    North,
    /// The mirror image z -> -z.
    South,
}

impl Branch {
    /// "north" or "south".
    pub fn name(self) -> &'static str {
        match self {
            Branch::North => "north",
            Branch::South => "south",
        }
    }
}

/// Which of the two crossings of a symmetric orbit is its epoch.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EpochRule {
    /// The crossing farther from P2 (apolune): halo and Lyapunov orbits.
    FarFromP2,
    /// The crossing with x < x(P2) (between L1 and P2 for a DRO).
    NearSideOfP2,
    /// The corrector's initial crossing (a user's guess corrected as given).
    AsGiven,
}

/// What the corrector holds fixed when it corrects a guess ([`PeriodicOrbit::correct`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Hold {
    /// The period given with the guess.
    Period,
    /// The guess's Jacobi constant.
    Jacobi,
    /// The guess's x0.
    X0,
    /// The guess's z0 (spatial guesses only): a halo guess cannot collapse onto the plane.
    Z0,
}

/// Something the caller should know about an orbit that was nevertheless returned.
#[derive(Debug, Clone, PartialEq)]
pub enum OrbitWarning {
    /// The orbit passes inside a primary's radius (a collision in reality).
    InsidePrimary {
        /// 1 or 2.
        primary: usize,
        /// Its name ("europa").
        name: &'static str,
        /// Closest approach to its centre, km.
        closest_km: f64,
        /// Its radius, km.
        radius_km: f64,
    },
}

impl std::fmt::Display for OrbitWarning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            OrbitWarning::InsidePrimary { primary, name, closest_km, radius_km } => write!(
                f,
                "the orbit passes {closest_km:.1} km from the centre of P{primary} ({name}), \
                 inside its radius of {radius_km:.1} km"
            ),
        }
    }
}

/// Periods below this (TU) are the corrector's trivial T -> 0 solution, not an orbit.
pub const MIN_PERIOD: f64 = 1e-6;

/// A corrected periodic orbit of the CR3BP.
#[derive(Debug, Clone)]
pub struct PeriodicOrbit {
    /// The system (dynamics and units).
    pub model: Cr3bpModel,
    /// Family kind.
    pub kind: OrbitKind,
    /// State at the epoch (t = 0), rotating frame, LU and LU/TU.
    pub state0: Vec6,
    /// Period, TU.
    pub period: f64,
    /// Monodromy Phi(T, 0) from a full-period STM propagation.
    pub monodromy: Mat6,
    /// |x(T) - x(0)| after one full period (max-norm).
    pub closure: f64,
    /// Newton iterations of the final correction.
    pub iterations: usize,
    /// Residual of the final correction (crossing conditions, max-norm).
    pub residual: f64,
    /// Whether the orbit is planar.
    pub planar: bool,
    /// North or south (the sign of z at the epoch) for a spatial orbit other than a vertical
    /// Lyapunov orbit (whose two crossings are mirror images); `None` for planar orbits.
    pub branch: Option<Branch>,
    /// The family it was selected from, with its libration point (0 for DROs).
    pub family: Option<(FamilyKind, usize)>,
    /// Box and closest approaches over one period.
    pub extents: Extents,
    /// Every primary the orbit passes inside.
    pub warnings: Vec<OrbitWarning>,
    /// The chief and its STM over one period (dense).
    pub dense: StmTrajectory,
    /// The integration settings of `dense`.
    pub dense_options: Options,
}

impl PeriodicOrbit {
    /// An orbit from a converged symmetric correction: pick the epoch crossing by `rule`, then
    /// propagate a full period with the STM for the monodromy, the closure and the extents.
    ///
    /// Errors: a period below [`MIN_PERIOD`] (the trivial solution T -> 0 of the crossing
    /// conditions) or an orbit that does not move (an equilibrium point).
    pub fn from_correction(
        model: Cr3bpModel,
        kind: OrbitKind,
        c: &Correction,
        rule: EpochRule,
        opts: &Options,
    ) -> Result<Self> {
        let (a, b) = (c.state0(), c.half_state());
        let p2 = model.dynamics.primary2();
        let dist = |x: &Vec6| (x.fixed_rows::<3>(0) - p2).norm();
        let use_half = match rule {
            EpochRule::FarFromP2 => dist(&b) > dist(&a),
            EpochRule::NearSideOfP2 => a[0] > p2.x && b[0] < p2.x,
            EpochRule::AsGiven => false,
        };
        let state0 = if use_half { b } else { a };
        let period = c.period();
        if period.is_nan() || period < MIN_PERIOD {
            return Err(Error::invalid(
                "periodic orbit",
                format!(
                    "period T = {period:e} TU is below the minimum {MIN_PERIOD:e} TU: the \
                     corrector found the trivial T -> 0 solution, not an orbit"
                ),
            ));
        }
        let tr = propagate_stm(&model.dynamics, 0.0, state0, period, opts)?;
        let extents = Extents::of(&tr, model.dynamics.primary1(), p2, false)?;
        let speed = Vec3::new(state0[3], state0[4], state0[5]).norm();
        if extents.size().amax() < 1e-10 && speed < 1e-10 {
            return Err(Error::invalid(
                "periodic orbit",
                format!(
                    "the corrected state ({:.9}, {:.9}, {:.9}) does not move (extent {:.1e} \
                     LU): an equilibrium point, not an orbit",
                    state0[0],
                    state0[1],
                    state0[2],
                    extents.size().amax()
                ),
            ));
        }
        let closure = (tr.final_state() - state0).amax();
        let planar = c.planar;
        let branch = if planar || state0[2] == 0.0 {
            None
        } else if state0[2] > 0.0 {
            Some(Branch::North)
        } else {
            Some(Branch::South)
        };
        Ok(PeriodicOrbit {
            model,
            kind,
            state0,
            period,
            monodromy: tr.final_stm(),
            closure,
            iterations: c.iterations,
            residual: c.residual,
            planar,
            branch,
            family: None,
            warnings: inside_primaries(&model, &extents.closest),
            extents,
            dense: tr,
            dense_options: *opts,
        })
    }

    /// Period in days (86400 s) with the system's time unit.
    pub fn period_days(&self) -> f64 {
        self.model.tu_to_days(self.period)
    }

    /// Jacobi constant of the epoch state.
    pub fn jacobi(&self) -> f64 {
        self.model.dynamics.jacobi(&self.state0)
    }

    /// The two stability indices nu = (lambda + 1/lambda) / 2 ([`spectrum::stability_indices`]).
    pub fn stability_indices(&self) -> [Complex<f64>; 2] {
        spectrum::stability_indices(&self.monodromy)
    }

    /// The six Floquet multipliers (eigenvalues of the monodromy).
    pub fn multipliers(&self) -> Result<[Complex<f64>; 6]> {
        spectrum::eigenvalues(&self.monodromy)
    }

    /// States at `points` evenly spaced times over one period from the epoch (see
    /// [`PeriodicOrbit::samples`] for samples that resolve perilune).
    pub fn trajectory(&self, points: usize) -> Result<Vec<(f64, Vec6)>> {
        let n = points.max(2);
        let sol =
            propagate(&self.model.dynamics, 0.0, self.state0, self.period, &Options::default())?;
        (0..n)
            .map(|k| {
                let t = self.period * k as f64 / (n - 1) as f64;
                sol.state_at(t).map(|x| (t, x))
            })
            .collect()
    }

    /// (time, state) samples of one period from the epoch, placed by `how`: evenly in time,
    /// evenly in arc length (dense where the motion is fast, e.g. at perilune), or at the
    /// integrator's own steps ([`Sampling`]).
    pub fn samples(&self, points: usize, how: Sampling) -> Result<Vec<(f64, Vec6)>> {
        geometry::samples(&self.dense, points, how)
    }

    /// Smallest distance to P2 over one period (LU).
    pub fn perilune_radius(&self) -> Result<f64> {
        let tr = propagate_stm(
            &self.model.dynamics,
            0.0,
            self.state0,
            self.period,
            &Options::default(),
        )?;
        let p2 = self.model.dynamics.primary2();
        geometry::extremum(&tr, |x| -(x.fixed_rows::<3>(0) - p2).norm()).map(|v| -v)
    }

    /// Largest distance to P2 over one period (LU).
    pub fn apolune_radius(&self) -> f64 {
        self.extents.farthest_p2
    }

    /// Smallest distance to primary `k` (1 or 2) over one period (LU).
    pub fn closest_approach(&self, k: usize) -> Result<f64> {
        match k {
            1 | 2 => Ok(self.extents.closest[k - 1]),
            _ => Err(Error::invalid("primary", format!("P{k}: must be 1 or 2"))),
        }
    }

    /// The extent of the orbit along x, y and z (max - min over one period, LU).
    pub fn extent(&self) -> Vec3 {
        self.extents.size()
    }

    /// What was found, in words: "halo L2 north", "lyapunov L1", "vertical L1", "dro",
    /// "custom (south)", "custom (planar)".
    pub fn label(&self) -> String {
        let side = match self.branch {
            Some(b) => b.name(),
            None => "planar",
        };
        match self.family {
            Some((FamilyKind::Halo, l)) => format!("halo L{l} {side}"),
            Some((FamilyKind::PlanarLyapunov, l)) => format!("lyapunov L{l}"),
            Some((FamilyKind::VerticalLyapunov, l)) => format!("vertical L{l}"),
            Some((FamilyKind::Dro, _)) => "dro".into(),
            None => format!("{} ({side})", self.kind.name()),
        }
    }

    /// Correct a user's guess: a state on the xz-plane (y = xdot = zdot = 0 to 1e-6) and its
    /// period, with the period held fixed ([`PeriodicOrbit::correct`] with [`Hold::Period`]).
    pub fn correct_guess(
        model: Cr3bpModel,
        state: &Vec6,
        period: f64,
        opts: &CorrectorOptions,
    ) -> Result<Self> {
        Self::correct(model, state, period, Hold::Period, opts)
    }

    /// Correct a user's guess (a state on the xz-plane, y = xdot = zdot = 0 to 1e-6, and a
    /// period guess) holding `hold` fixed at the guess's value; the orbit keeps the guess's
    /// crossing as its epoch. A guess with z0 = 0 is corrected as a planar orbit.
    ///
    /// Errors: a guess that is not symmetric, not finite or inside a primary; no convergence;
    /// a spatial guess (z0 != 0) that converged onto a planar orbit (|z| below 1e-4 |z0| over
    /// the whole period: hold z0 instead); a degenerate result ([`PeriodicOrbit::from_correction`]).
    pub fn correct(
        model: Cr3bpModel,
        state: &Vec6,
        period: f64,
        hold: Hold,
        opts: &CorrectorOptions,
    ) -> Result<Self> {
        Self::correct_to(model, state, period, hold, None, opts)
    }

    /// [`PeriodicOrbit::correct`] with the held quantity at `value` instead of the guess's
    /// (period in TU, x0 and z0 in LU): e.g. the orbit of Jacobi constant 3.05 from a guess of
    /// another.
    pub fn correct_to(
        model: Cr3bpModel,
        state: &Vec6,
        period: f64,
        hold: Hold,
        value: Option<f64>,
        opts: &CorrectorOptions,
    ) -> Result<Self> {
        if let Some(v) = value.filter(|v| !v.is_finite()) {
            return Err(Error::invalid("held value", format!("{v} must be finite")));
        }
        if let Some(i) = state.iter().position(|v| !v.is_finite()) {
            return Err(Error::invalid(
                "periodic-orbit guess",
                format!("component {i} of the state is {}", state[i]),
            ));
        }
        if !corrector::is_symmetric_start(state, 1e-6) {
            return Err(Error::invalid(
                "periodic-orbit guess",
                format!(
                    "the corrector handles orbits symmetric about the xz-plane: the state must \
                     have y = xdot = zdot = 0 (got y = {:.3e}, xdot = {:.3e}, zdot = {:.3e})",
                    state[1], state[3], state[5]
                ),
            ));
        }
        if !(period.is_finite() && period > 0.0) {
            return Err(Error::invalid("period", format!("T = {period} TU must be positive")));
        }
        let r = Vec3::new(state[0], state[1], state[2]);
        for k in 1..=2usize {
            let centre = if k == 1 { model.dynamics.primary1() } else { model.dynamics.primary2() };
            let radius = model.system.radius_lu(k);
            let d = (r - centre).norm();
            if d <= radius {
                return Err(Error::invalid(
                    "periodic-orbit guess",
                    format!(
                        "the state is {:.1} km from the centre of P{k} ({}), inside its radius \
                         of {:.1} km",
                        model.lu_to_km(d),
                        model.system.primaries[k - 1],
                        model.system.radii[k - 1]
                    ),
                ));
            }
        }
        let z_held = if hold == Hold::Z0 { value.unwrap_or(state[2]) } else { state[2] };
        let planar = z_held == 0.0;
        if planar && hold == Hold::Z0 {
            return Err(Error::invalid(
                "hold",
                "z0 cannot be held for a planar guess (z0 = 0): hold the period, the Jacobi \
                 constant or x0",
            ));
        }
        let constraint = match hold {
            Hold::Period => Constraint::Period(value.unwrap_or(period)),
            Hold::Jacobi => Constraint::Jacobi(value.unwrap_or(model.dynamics.jacobi(state))),
            Hold::X0 => Constraint::X0(value.unwrap_or(state[0])),
            Hold::Z0 => Constraint::Z0(value.unwrap_or(state[2])),
        };
        // The guess starts on the held value (the other unknowns follow in the Newton steps).
        let (x0, z0, t) = match (hold, value) {
            (Hold::X0, Some(v)) => (v, state[2], period),
            (Hold::Z0, Some(v)) => (state[0], v, period),
            (Hold::Period, Some(v)) => (state[0], state[2], v),
            _ => (state[0], state[2], period),
        };
        if hold == Hold::Period && !(t.is_finite() && t > 0.0) {
            return Err(Error::invalid("period", format!("T = {t} TU must be positive")));
        }
        let u = corrector::Unknowns::new(x0, z0, state[4], 0.5 * t);
        // from_correction uses the crossing state alone: no dense half-period trajectories.
        let c = corrector::correct_ends(&model.dynamics, u, planar, &constraint, opts)?;
        let o = Self::from_correction(
            model,
            OrbitKind::Custom,
            &c,
            EpochRule::AsGiven,
            &opts.integration,
        )?;
        let zmax = o.extents.max.z.abs().max(o.extents.min.z.abs());
        if !planar && zmax < 1e-4 * z_held.abs() {
            return Err(Error::invalid(
                "periodic-orbit correction",
                format!(
                    "the spatial guess (z0 = {:.6e} LU = {:.1} km) converged onto a planar orbit \
                     (max |z| = {:.1e} km, T = {:.6} TU): hold z0 to keep it out of the plane",
                    z_held,
                    model.lu_to_km(z_held),
                    model.lu_to_km(zmax),
                    o.period
                ),
            ));
        }
        Ok(o)
    }

    /// The chief's state rate at the epoch.
    pub fn rate0(&self) -> Vec6 {
        self.model.dynamics.derivative(0.0, &self.state0)
    }
}

/// The warnings for closest approaches `closest` (LU, to P1 and P2) below the primaries' radii.
pub fn inside_primaries(model: &Cr3bpModel, closest: &[f64; 2]) -> Vec<OrbitWarning> {
    (1..=2)
        .filter_map(|k| {
            let radius = model.system.radius_lu(k);
            (radius > 0.0 && closest[k - 1] < radius).then(|| OrbitWarning::InsidePrimary {
                primary: k,
                name: model.system.primaries[k - 1],
                closest_km: model.lu_to_km(closest[k - 1]),
                radius_km: model.system.radii[k - 1],
            })
        })
        .collect()
}

impl PeriodicChief for PeriodicOrbit {
    fn period(&self) -> f64 {
        self.period
    }
    fn epoch(&self) -> f64 {
        0.0
    }
    fn state0(&self) -> Vec6 {
        self.state0
    }
    fn rate0(&self) -> Vec6 {
        PeriodicOrbit::rate0(self)
    }
    fn one_period(&self, opts: &Options) -> Result<StmTrajectory> {
        // The orbit holds this very propagation (same start, span and settings, so the same
        // bits): the Floquet modes need not integrate it again.
        let d = &self.dense;
        if *opts == self.dense_options
            && d.t0() == 0.0
            && d.t1() == self.period
            && d.initial_state() == self.state0
        {
            return Ok(d.clone());
        }
        propagate_stm(&self.model.dynamics, 0.0, self.state0, self.period, opts)
    }
}
