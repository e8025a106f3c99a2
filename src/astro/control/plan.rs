//! A maneuver plan: impulsive burns, the piecewise-constant c(t) they produce (B&S Eq. 56),
//! and the plan applied in the linear model x = Psi(t) c(t) and in a nonlinear model. (Its CSV
//! and JSON are in `crate::export`.)

use super::control_matrix;
use crate::astro::dynamics::cr3bp_relative::Cr3bpRelative;
use crate::astro::dynamics::relative::LvlhTruth;
use crate::astro::dynamics::Dynamics;
use crate::astro::dynamics::GravityModel;
use crate::astro::integrate::{propagate, Options, Solution};
use crate::astro::linalg::Mat63;
use crate::astro::modes::FundamentalSolutions;
use crate::astro::{Error, Result, Vec3, Vec6};
use std::fmt;

/// One impulse.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Burn {
    /// Time of the burn (the modes' time: s or TU).
    pub t: f64,
    /// Velocity change in the modes' frame (km/s, or VU in the CR3BP).
    pub dv: Vec3,
    /// The change of the modal constants it causes, B_c(t) dv (Eq. 56).
    pub dc: Vec6,
}

impl Burn {
    /// A burn at `t`, with its dc = B_c(t) dv from the modes.
    pub fn new<F: FundamentalSolutions + ?Sized>(modes: &F, t: f64, dv: Vec3) -> Result<Burn> {
        let b: Mat63 = control_matrix(modes, t)?;
        Ok(Burn { t, dv, dc: b * dv })
    }
}

/// A sequence of impulsive burns from the constants `c0`, in time order.
#[derive(Debug, Clone, PartialEq)]
pub struct ManeuverPlan {
    /// Constants before the first burn.
    pub c0: Vec6,
    /// The constants the plan was asked to reach.
    pub c_target: Vec6,
    /// The burns, sorted by time.
    pub burns: Vec<Burn>,
    /// Frame of dv ("LVLH", "rotating").
    pub frame: String,
    /// What the solver noticed (inexact status, near-singular geometry, merges).
    pub warnings: Vec<String>,
}

/// One sample of a controlled trajectory.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Time.
    pub t: f64,
    /// Relative state.
    pub x: Vec6,
}

/// A plan applied in the linear model and in a nonlinear model on the same times.
#[derive(Debug, Clone, PartialEq)]
pub struct Applied {
    /// x(t) = Psi(t) c(t) with c(t) piecewise constant (the post-burn state at a burn time).
    pub linear: Vec<Sample>,
    /// The nonlinear propagation of the same initial state with the same burns.
    pub nonlinear: Vec<Sample>,
    /// Final nonlinear minus final linear state.
    pub residual: Vec6,
    /// Largest position difference over the samples.
    pub max_position_error: f64,
}

/// A nonlinear model of the relative state a plan can be applied in (two-body, J2, CR3BP).
///
/// Implementations keep whatever they need to know about the chief (its trajectory) and
/// propagate the relative state only.
pub trait NonlinearRelative {
    /// Propagate the relative state `x0` at `t0` to `t1 >= t0`; return the states at
    /// `samples` (sorted, inside [t0, t1]) and at `t1`.
    fn propagate(&self, t0: f64, x0: &Vec6, t1: f64, samples: &[f64]) -> Result<(Vec<Vec6>, Vec6)>;
}

impl ManeuverPlan {
    /// A plan from `c0` with `burns` (sorted here).
    pub fn new(c0: Vec6, c_target: Vec6, mut burns: Vec<Burn>, frame: &str) -> Self {
        burns.sort_by(|a, b| a.t.total_cmp(&b.t));
        ManeuverPlan { c0, c_target, burns, frame: frame.to_string(), warnings: Vec::new() }
    }

    /// Sum of the burn magnitudes (Eq. 57).
    pub fn total_dv(&self) -> f64 {
        self.burns.iter().map(|b| b.dv.norm()).sum()
    }

    /// Number of burns.
    pub fn count(&self) -> usize {
        self.burns.len()
    }

    /// Constants after all burns (Eq. 56).
    pub fn final_constants(&self) -> Vec6 {
        self.burns.iter().fold(self.c0, |c, b| c + b.dc)
    }

    /// ||c_final - c_target|| / max(||c_target - c0||, tiny): how well the linear model
    /// reaches the target.
    pub fn target_error(&self) -> f64 {
        let dc = self.c_target - self.c0;
        (self.final_constants() - self.c_target).norm() / dc.norm().max(f64::MIN_POSITIVE)
    }

    /// c(t): piecewise constant, the burn at t_j included from t_j on.
    pub fn constants_at(&self, t: f64) -> Vec6 {
        self.burns.iter().take_while(|b| b.t <= t).fold(self.c0, |c, b| c + b.dc)
    }

    /// c(t) on a time grid.
    pub fn history(&self, times: &[f64]) -> Vec<(f64, Vec6)> {
        times.iter().map(|&t| (t, self.constants_at(t))).collect()
    }

    /// The controlled trajectory of the linear model, x(t) = Psi(t) c(t), on `times`.
    pub fn linear<F: FundamentalSolutions + ?Sized>(
        &self,
        modes: &F,
        times: &[f64],
    ) -> Result<Vec<Sample>> {
        times.iter().map(|&t| Ok(Sample { t, x: modes.psi(t)? * self.constants_at(t) })).collect()
    }

    /// Apply the plan from x(t_start) = Psi(t_start) c(t_start) to `t_end` in the linear model
    /// and in `model`, sampled on `times` (sorted, inside [t_start, t_end]). Burns outside
    /// [t_start, t_end] are refused.
    pub fn apply<F, N>(
        &self,
        modes: &F,
        model: &N,
        t_start: f64,
        t_end: f64,
        times: &[f64],
    ) -> Result<Applied>
    where
        F: FundamentalSolutions + ?Sized,
        N: NonlinearRelative + ?Sized,
    {
        self.apply_from(modes, model, &self.c0, t_start, t_end, times)
    }

    /// [`ManeuverPlan::apply`] to another deputy: the same burns from the constants `c_start`
    /// (a dispersed deputy, say) instead of the plan's c0, in both models.
    pub fn apply_from<F, N>(
        &self,
        modes: &F,
        model: &N,
        c_start: &Vec6,
        t_start: f64,
        t_end: f64,
        times: &[f64],
    ) -> Result<Applied>
    where
        F: FundamentalSolutions + ?Sized,
        N: NonlinearRelative + ?Sized,
    {
        if t_end.is_nan() || t_start.is_nan() || t_end <= t_start {
            return Err(Error::invalid("apply", format!("t_end = {t_end} <= t_start = {t_start}")));
        }
        if let Some(b) = self.burns.iter().find(|b| b.t < t_start || b.t > t_end) {
            return Err(Error::invalid(
                "apply",
                format!("burn at t = {} lies outside [{t_start}, {t_end}]", b.t),
            ));
        }
        if times.windows(2).any(|w| w[1] < w[0]) || times.iter().any(|&t| t < t_start || t > t_end)
        {
            return Err(Error::invalid("apply", "sample times must be sorted inside the span"));
        }
        // The burns' change of c is the same from any start: c(t) - c0 + c_start.
        let shift = c_start - self.c0;
        let linear = times
            .iter()
            .map(|&t| Ok(Sample { t, x: modes.psi(t)? * (self.constants_at(t) + shift) }))
            .collect::<Result<Vec<_>>>()?;
        // Before any burn at t_start: c_start (constants_at includes a burn at t_start).
        let mut x = modes.psi(t_start)? * c_start;
        let mut t = t_start;
        let mut nonlinear = Vec::with_capacity(times.len());
        let mut next_sample = 0;
        let mut segment_ends: Vec<(f64, Option<Vec3>)> =
            self.burns.iter().map(|b| (b.t, Some(b.dv))).collect();
        segment_ends.push((t_end, None));
        for (t_b, dv) in segment_ends {
            // Samples strictly before the burn belong to this segment; a sample at the burn
            // time gets the post-burn state (as the linear model).
            let end = times[next_sample..].iter().take_while(|&&s| s < t_b).count() + next_sample;
            let seg = &times[next_sample..end];
            let (states, x_end) =
                if t_b > t { model.propagate(t, &x, t_b, seg)? } else { (vec![x; seg.len()], x) };
            nonlinear.extend(seg.iter().zip(states).map(|(&t, x)| Sample { t, x }));
            next_sample = end;
            x = x_end;
            t = t_b;
            if let Some(dv) = dv {
                x[3] += dv[0];
                x[4] += dv[1];
                x[5] += dv[2];
            }
        }
        // Samples exactly at t_end.
        nonlinear.extend(times[next_sample..].iter().map(|&t| Sample { t, x }));
        let x_lin_end = modes.psi(t_end)? * (self.final_constants() + shift);
        let residual = x - x_lin_end;
        let max_position_error = linear
            .iter()
            .zip(&nonlinear)
            .map(|(a, b)| (a.x - b.x).fixed_rows::<3>(0).norm())
            .fold(residual.fixed_rows::<3>(0).norm(), f64::max);
        Ok(Applied { linear, nonlinear, residual, max_position_error })
    }
}

impl ManeuverPlan {
    /// [`ManeuverPlan::apply_from`] for each of `starts`, on all cores (each deputy as alone,
    /// so the results are those of one thread, bit for bit); the first error in order.
    #[allow(clippy::too_many_arguments)]
    pub fn apply_many<F, N>(
        &self,
        modes: &F,
        model: &N,
        starts: &[Vec6],
        t_start: f64,
        t_end: f64,
        times: &[f64],
    ) -> Result<Vec<Applied>>
    where
        F: FundamentalSolutions + ?Sized,
        N: NonlinearRelative + Sync + ?Sized,
    {
        crate::astro::interrupt::par_map(starts, |c| {
            self.apply_from(modes, model, c, t_start, t_end, times)
        })?
        .into_iter()
        .collect()
    }
}

impl fmt::Display for ManeuverPlan {
    /// A table: burn, t, dv components, |dv|; then the total and the warnings (no units: see
    /// [`ManeuverPlan::table`]).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.write_table(f, None)
    }
}

/// A plan printed with its units ([`ManeuverPlan::table`]).
pub struct PlanTable<'a> {
    plan: &'a ManeuverPlan,
    units: (&'a str, &'a str),
}

impl fmt::Display for PlanTable<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.plan.write_table(f, Some(self.units))
    }
}

impl ManeuverPlan {
    /// The table of burns with the time and speed units in the header and total
    /// (`("s", "km/s")`, or `("TU", "LU/TU")` in the CR3BP).
    pub fn table<'a>(&'a self, time_unit: &'a str, speed_unit: &'a str) -> PlanTable<'a> {
        PlanTable { plan: self, units: (time_unit, speed_unit) }
    }

    fn write_table(&self, f: &mut fmt::Formatter<'_>, units: Option<(&str, &str)>) -> fmt::Result {
        let (tu, vu) = units.map_or((String::new(), String::new()), |(t, v)| {
            (format!(" [{t}]"), format!(" [{v}]"))
        });
        writeln!(
            f,
            "ManeuverPlan: {} burns, total dv {:.6e}{} ({} frame)",
            self.count(),
            self.total_dv(),
            units.map_or(String::new(), |(_, v)| format!(" {v}")),
            self.frame
        )?;
        writeln!(
            f,
            "  {:>3} | {:>14} | {:>13} {:>13} {:>13} | {:>12}",
            "#",
            format!("t{tu}"),
            "dv_x",
            "dv_y",
            "dv_z",
            format!("|dv|{vu}")
        )?;
        for (k, b) in self.burns.iter().enumerate() {
            writeln!(
                f,
                "  {:>3} | {:>14.6} | {:>13.5e} {:>13.5e} {:>13.5e} | {:>12.5e}",
                k + 1,
                b.t,
                b.dv[0],
                b.dv[1],
                b.dv[2],
                b.dv.norm()
            )?;
        }
        write!(f, "  target error |c_final - c*| / |dc*| = {:.2e}", self.target_error())?;
        for w in &self.warnings {
            write!(f, "\n  warning: {w}")?;
        }
        Ok(())
    }
}

/// Nonlinear relative motion about a chief in an inertial gravity field (two-body or J2): the
/// truth's chief, integrated once over the span, with a deputy propagated segment by segment
/// ([`LvlhTruth::segment`]); relative states are LVLH (B&S Eq. 12, velocity seen in the frame).
impl<G: GravityModel + Dynamics> NonlinearRelative for LvlhTruth<G> {
    fn propagate(&self, t0: f64, x0: &Vec6, t1: f64, samples: &[f64]) -> Result<(Vec<Vec6>, Vec6)> {
        self.segment(t0, x0, t1, samples)
    }
}

/// Frame of a CR3BP relative state.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Cr3bpFrame {
    /// dx = x_chaser - x_target in rotating coordinates (B&S Section II.C, Fig. 16).
    Rotating,
    /// The E&B LVLH frame about P2 ([`crate::astro::frames::cr3bp_lvlh::Cr3bpLvlh`]).
    Lvlh,
}

/// Nonlinear CR3BP relative motion about a target: the target is integrated once over the
/// span, the chaser segment by segment (in the rotating frame, or with the E&B relative
/// equations in LVLH).
#[derive(Debug, Clone)]
pub struct Cr3bpNonlinear {
    relative: Cr3bpRelative,
    target: Solution<Vec6>,
    frame: Cr3bpFrame,
    opts: Options,
}

impl Cr3bpNonlinear {
    /// A target with rotating-frame state `target0` at `t0`, integrated to `t_end`.
    pub fn new(
        mu: f64,
        target0: Vec6,
        t0: f64,
        t_end: f64,
        frame: Cr3bpFrame,
        opts: Options,
    ) -> Result<Self> {
        let relative = Cr3bpRelative::new(mu)?;
        let target = propagate(&relative.cr3bp, t0, target0, t_end, &opts)?;
        Ok(Cr3bpNonlinear { relative, target, frame, opts })
    }
}

impl NonlinearRelative for Cr3bpNonlinear {
    fn propagate(&self, t0: f64, x0: &Vec6, t1: f64, samples: &[f64]) -> Result<(Vec<Vec6>, Vec6)> {
        let target0 = self.target.state_at(t0)?;
        match self.frame {
            Cr3bpFrame::Rotating => {
                let chaser = propagate(&self.relative.cr3bp, t0, target0 + x0, t1, &self.opts)?;
                let rel =
                    |t: f64| -> Result<Vec6> { Ok(chaser.state_at(t)? - self.target.state_at(t)?) };
                let states = samples.iter().map(|&t| rel(t)).collect::<Result<Vec<_>>>()?;
                Ok((states, rel(t1)?))
            }
            Cr3bpFrame::Lvlh => {
                let traj = self.relative.propagate(t0, target0, *x0, t1, &self.opts)?;
                let states =
                    samples.iter().map(|&t| traj.relative_at(t)).collect::<Result<Vec<_>>>()?;
                Ok((states, traj.final_relative()))
            }
        }
    }
}
