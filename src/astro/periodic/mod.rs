//! Periodic orbits of the CR3BP: differential correction ([`corrector`]), continuation
//! ([`continuation`]) and the halo / NRHO, planar Lyapunov and DRO families ([`families`]),
//! started from Richardson's halo and the linearised Lyapunov orbit (`guesses.rs`).
//!
//! A [`PeriodicOrbit`] is a corrected orbit with its epoch state, period, monodromy and the
//! closure of one full period; it is a [`PeriodicChief`] for the Floquet analysis.
//!
//! Epochs (REPRO.md): halo and Lyapunov orbits start at the xz-plane crossing farther from P2
//! (apolune); DROs at the x-axis crossing between L1 and P2 (ydot > 0).

pub mod continuation;
pub mod corrector;
pub mod families;
mod guesses;

use crate::astro::dynamics::cr3bp::Cr3bpModel;
use crate::astro::dynamics::Dynamics;
use crate::astro::integrate::{propagate, propagate_stm, Options, StmTrajectory};
use crate::astro::monodromy::spectrum;
use crate::astro::monodromy::PeriodicChief;
use crate::astro::{Error, Mat6, Result, Vec6};
use corrector::{Constraint, Correction, CorrectorOptions};
use nalgebra::Complex;

/// What kind of orbit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum OrbitKind {
    /// Halo (3D, symmetric about the xz-plane), including the near-rectilinear ones.
    Halo,
    /// Planar Lyapunov orbit about a collinear point.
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
}

impl PeriodicOrbit {
    /// An orbit from a converged symmetric correction: pick the epoch crossing by `rule`, then
    /// propagate a full period with the STM for the monodromy and the closure.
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
        let tr = propagate_stm(&model.dynamics, 0.0, state0, period, opts)?;
        let closure = (tr.final_state() - state0).amax();
        Ok(PeriodicOrbit {
            model,
            kind,
            state0,
            period,
            monodromy: tr.final_stm(),
            closure,
            iterations: c.iterations,
            residual: c.residual,
            planar: c.planar,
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

    /// States at `points` evenly spaced times over one period from the epoch.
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
        extremum(&tr, |x| -(x.fixed_rows::<3>(0) - p2).norm()).map(|v| -v)
    }

    /// Correct a user's guess: a state on the xz-plane (y = xdot = zdot = 0 to 1e-6) and its
    /// period, with the period held fixed; the orbit keeps the guess's crossing as its epoch.
    pub fn correct_guess(
        model: Cr3bpModel,
        state: &Vec6,
        period: f64,
        opts: &CorrectorOptions,
    ) -> Result<Self> {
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
        let planar = state[2] == 0.0;
        let u = corrector::Unknowns::new(state[0], state[2], state[4], 0.5 * period);
        let c = corrector::correct(&model.dynamics, u, planar, &Constraint::Period(period), opts)?;
        Self::from_correction(model, OrbitKind::Custom, &c, EpochRule::AsGiven, &opts.integration)
    }

    /// The chief's state rate at the epoch.
    pub fn rate0(&self) -> Vec6 {
        self.model.dynamics.derivative(0.0, &self.state0)
    }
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
        propagate_stm(&self.model.dynamics, 0.0, self.state0, self.period, opts)
    }
}

/// The largest value of `f(state)` over a dense trajectory: sampled at every step boundary
/// and 3 interior points per step, then refined by golden-section search.
pub fn extremum(tr: &StmTrajectory, f: impl Fn(&Vec6) -> f64) -> Result<f64> {
    let times = tr.solution.step_times();
    let mut samples: Vec<(f64, f64)> = Vec::with_capacity(4 * times.len());
    for w in times.windows(2) {
        for k in 0..4 {
            let t = w[0] + (w[1] - w[0]) * k as f64 / 4.0;
            samples.push((t, f(&tr.state_at(t)?)));
        }
    }
    if let Some(&t) = times.last() {
        samples.push((t, f(&tr.state_at(t)?)));
    }
    let Some(best) = (0..samples.len()).max_by(|&i, &j| samples[i].1.total_cmp(&samples[j].1))
    else {
        return Ok(f(&tr.state_at(tr.solution.t0())?));
    };
    let lo = samples[best.saturating_sub(1)].0;
    let hi = samples[(best + 1).min(samples.len() - 1)].0;
    let (mut a, mut b) = (lo.min(hi), lo.max(hi));
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut c, mut d) = (b - g * (b - a), a + g * (b - a));
    let (mut fc, mut fd) = (f(&tr.state_at(c)?), f(&tr.state_at(d)?));
    for _ in 0..60 {
        if (b - a).abs() < 1e-12 {
            break;
        }
        if fc > fd {
            b = d;
            d = c;
            fd = fc;
            c = b - g * (b - a);
            fc = f(&tr.state_at(c)?);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + g * (b - a);
            fd = f(&tr.state_at(d)?);
        }
    }
    Ok(samples[best].1.max(fc).max(fd))
}
