//! The history of the modal constants c(t) over a span (B&S Fig. 10): the modes
//! re-initialised at chosen times from the osculating true chief, each segment's c from one
//! model of [`Model`], and the statistics scripts print (per-orbit ranges, correlations).

use super::{FirstOrderSolution, Model, Osculating, VopSolution};
use crate::astro::dynamics::relative::LvlhTruth;
use crate::astro::dynamics::{Dynamics, GravityModel};
use crate::astro::error::require_finite;
use crate::astro::integrate::{Options, StmTrajectory};
use crate::astro::kepler::chief::KeplerChief;
use crate::astro::kepler::Elements;
use crate::astro::modes::FundamentalSolutions;
use crate::astro::{Error, Result, Vec6};

/// Builds the reference modes of a segment from the osculating chief elements at its epoch
/// t0 (the modes' epoch is t0). For the Keplerian modes: `SphericalModes::new(el, mu, t0)`,
/// normalised or not.
pub type ModesFactory<'a> = dyn Fn(&Elements, f64) -> Result<Box<dyn FundamentalSolutions>> + 'a;

/// What [`history`] computes.
#[derive(Debug, Clone, PartialEq)]
pub struct HistorySpec {
    /// The model of c(t).
    pub model: Model,
    /// Final time (the history starts at the epoch t0).
    pub t_end: f64,
    /// Number of samples, evenly spaced on [t0, t_end] (both ends included), >= 2.
    pub points: usize,
    /// Times in (t0, t_end) where new modes start from the osculating true chief.
    pub reinit: Vec<f64>,
    /// Integration settings of every propagation.
    pub opts: Options,
}

/// c(t) sampled over time, with the model that produced it.
#[derive(Debug, Clone, PartialEq)]
pub struct ConstantsHistory {
    /// The model (None for derived histories such as differences).
    pub model: Option<Model>,
    /// What the history is ("Eq. 30 (linear about the true chief), J2").
    pub label: String,
    /// The epoch of the first modes.
    pub t0: f64,
    /// The reference (unperturbed) period of the first modes, s.
    pub period: f64,
    /// Sample times.
    pub times: Vec<f64>,
    /// c at each sample, in the modes of its segment.
    pub constants: Vec<Vec6>,
    /// The relative state x = Psi c (LVLH about the true chief) at each sample.
    pub states: Vec<Vec6>,
    /// Segment (0 before the first re-initialisation) of each sample.
    pub segment: Vec<usize>,
    /// Re-initialisation times.
    pub reinit: Vec<f64>,
    /// Names of the modes the constants weigh.
    pub names: [&'static str; 6],
}

enum Run<'a, G> {
    Vop(VopSolution),
    First(FirstOrderSolution, Vec6),
    Stm(StmTrajectory, Vec6),
    Truth(LvlhTruth<&'a G>),
}

impl<G: GravityModel> Run<'_, G> {
    fn chief_at(&self, t: f64) -> Result<Vec6> {
        match self {
            Run::Vop(s) => s.chief_at(t),
            Run::First(s, _) => s.chief_at(t),
            Run::Stm(s, _) => s.state_at(t),
            Run::Truth(s) => s.chief_at(t),
        }
    }
    /// c(t) in `modes`, and the relative state x(t).
    fn at<F: FundamentalSolutions + ?Sized>(&self, modes: &F, t: f64) -> Result<(Vec6, Vec6)> {
        match self {
            Run::Vop(s) => {
                let c = s.constants_at(t)?;
                Ok((c, modes.psi(t)? * c))
            }
            Run::First(s, c0) => {
                let c = s.constants_at(c0, t)?;
                Ok((c, modes.psi(t)? * c))
            }
            Run::Stm(s, x0) => {
                let x = s.stm_at(t)? * x0;
                Ok((modes.constants(&x, t)?, x))
            }
            Run::Truth(s) => {
                let x = s.relative_at(t)?;
                Ok((modes.constants(&x, t)?, x))
            }
        }
    }
}

/// c(t) of the relative state x0 (LVLH about the true chief at t0) under `gravity`, in the
/// modes `factory` builds about the chief elements `chief` at t0, re-initialised at
/// `spec.reinit` from the osculating true chief (elements from its state with
/// `gravity.mu()`), c mapped across by Psi_new(t_r) c_new = x(t_r).
pub fn history<G: GravityModel + Dynamics>(
    gravity: &G,
    chief: &Elements,
    t0: f64,
    x0: &Vec6,
    factory: &ModesFactory,
    spec: &HistorySpec,
) -> Result<ConstantsHistory> {
    require_finite("final time", spec.t_end)?;
    for k in 0..6 {
        require_finite("relative state", x0[k])?;
    }
    if spec.t_end <= t0 {
        return Err(Error::invalid(
            "final time",
            format!("t_end = {} must be after the epoch {t0}", spec.t_end),
        ));
    }
    if spec.points < 2 {
        return Err(Error::invalid(
            "points",
            format!("points = {} must be at least 2", spec.points),
        ));
    }
    let mut reinit = spec.reinit.clone();
    reinit.sort_by(f64::total_cmp);
    reinit.dedup();
    if let Some(bad) = reinit.iter().find(|&&t| !(t > t0 && t < spec.t_end)) {
        return Err(Error::invalid(
            "re-initialisation time",
            format!("t = {bad} must lie inside ({t0}, {})", spec.t_end),
        ));
    }
    let mu = gravity.mu();
    let mut modes = factory(chief, t0)?;
    let mut reference = KeplerChief::two_body(chief, mu, t0)?;
    let period = reference.period();
    let names = modes.names();
    let mut chief_state = chief.to_state(mu);
    let mut x = *x0;
    let n = spec.points;
    let span = spec.t_end - t0;
    let times: Vec<f64> = (0..n)
        .map(|k| if k + 1 == n { spec.t_end } else { t0 + span * k as f64 / (n - 1) as f64 })
        .collect();
    let mut constants = Vec::with_capacity(n);
    let mut segment = Vec::with_capacity(n);
    let mut states = Vec::with_capacity(n);
    let bounds: Vec<f64> = std::iter::once(t0).chain(reinit.iter().copied()).collect();
    let mut next = 0;
    for (s, &ta) in bounds.iter().enumerate() {
        let tb = bounds.get(s + 1).copied().unwrap_or(spec.t_end);
        if s > 0 {
            modes = factory(&Elements::from_state(mu, &chief_state)?, ta)?;
            reference = reference.osculating(&chief_state, ta)?;
        }
        let osc = Osculating::new(modes.as_ref(), reference, gravity, &chief_state)?;
        let c0 = osc.constants0(&x)?;
        let run = match spec.model {
            Model::Linear => Run::Vop(osc.linear(&c0, tb, &spec.opts, None)?),
            Model::Nonlinear => Run::Vop(osc.nonlinear(&c0, tb, &spec.opts, None)?),
            Model::FirstOrder => Run::First(osc.first_order(tb, &spec.opts)?, c0),
            Model::Stm => Run::Stm(osc.stm(tb, &spec.opts)?, x),
            Model::Truth => Run::Truth(osc.truth(&x, tb, &spec.opts)?),
        };
        let last = s + 1 == bounds.len();
        while next < n && (times[next] < tb || last) {
            crate::astro::interrupt::check()?;
            let (c, xs) = run.at(modes.as_ref(), times[next])?;
            constants.push(c);
            states.push(xs);
            segment.push(s);
            next += 1;
        }
        if !last {
            chief_state = run.chief_at(tb)?;
            x = run.at(modes.as_ref(), tb)?.1;
        }
    }
    Ok(ConstantsHistory {
        model: Some(spec.model),
        label: spec.model.describe().to_string(),
        t0,
        period,
        times,
        constants,
        states,
        segment,
        reinit,
        names,
    })
}

/// Pearson correlation of two equally long series (None when either is constant).
pub fn pearson(a: &[f64], b: &[f64]) -> Option<f64> {
    let n = a.len().min(b.len());
    if n < 2 {
        return None;
    }
    let ma = a[..n].iter().sum::<f64>() / n as f64;
    let mb = b[..n].iter().sum::<f64>() / n as f64;
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for k in 0..n {
        let (da, db) = (a[k] - ma, b[k] - mb);
        sab += da * db;
        saa += da * da;
        sbb += db * db;
    }
    let r = sab / (saa * sbb).sqrt();
    r.is_finite().then_some(r)
}

impl ConstantsHistory {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.times.len()
    }

    /// Whether there are no samples.
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }

    fn check_index(i: usize) -> Result<()> {
        if i < 6 {
            Ok(())
        } else {
            Err(Error::invalid("constant index", format!("{i} must be 0..5 (0 is c1)")))
        }
    }

    /// c_i at every sample (i 0-based: 0 is c1).
    pub fn values(&self, i: usize) -> Result<Vec<f64>> {
        Self::check_index(i)?;
        Ok(self.constants.iter().map(|c| c[i]).collect())
    }

    /// c_i(t) - c_i(t0) at every sample.
    pub fn changes(&self, i: usize) -> Result<Vec<f64>> {
        let v = self.values(i)?;
        let first = v.first().copied().unwrap_or(0.0);
        Ok(v.into_iter().map(|x| x - first).collect())
    }

    /// Range (max - min) of each constant over each reference orbit [t0 + kT, t0 + (k+1)T]
    /// (both ends included; a last partial orbit counts when it has samples).
    pub fn per_orbit_ranges(&self) -> Vec<Vec6> {
        let t_last = self.times.last().copied().unwrap_or(self.t0);
        let orbits = ((t_last - self.t0) / self.period - 1e-9).ceil().max(1.0) as usize;
        let tol = 1e-9 * self.period;
        (0..orbits)
            .map(|k| {
                let (a, b) = (
                    self.t0 + k as f64 * self.period - tol,
                    self.t0 + (k + 1) as f64 * self.period + tol,
                );
                let (lo, hi) = self
                    .times
                    .iter()
                    .zip(&self.constants)
                    .filter(|(t, _)| **t >= a && **t <= b)
                    .fold(
                        (Vec6::repeat(f64::INFINITY), Vec6::repeat(f64::NEG_INFINITY)),
                        |(lo, hi), (_, c)| (lo.inf(c), hi.sup(c)),
                    );
                (hi - lo).map(|d| if d.is_finite() { d } else { 0.0 })
            })
            .collect()
    }

    /// Pearson correlation of the changes c_i(t) - c_i(t0) and c_j(t) - c_j(t0) over the
    /// samples (B&S Fig. 10: c5 and c6 move oppositely, a correlation near -1).
    pub fn correlation(&self, i: usize, j: usize) -> Result<f64> {
        let (a, b) = (self.changes(i)?, self.changes(j)?);
        pearson(&a, &b).ok_or_else(|| Error::Singular {
            what: "correlation",
            reason: format!("c{} or c{} does not change", i + 1, j + 1),
        })
    }

    /// Pearson correlation of the sample-to-sample increments of c_i and c_j (do they move
    /// oppositely step by step?). Increments across a re-initialisation are skipped.
    pub fn increment_correlation(&self, i: usize, j: usize) -> Result<f64> {
        let (a, b) = (self.values(i)?, self.values(j)?);
        let keep = |k: &usize| self.segment[*k] == self.segment[*k + 1];
        let da: Vec<f64> =
            (0..a.len().saturating_sub(1)).filter(keep).map(|k| a[k + 1] - a[k]).collect();
        let db: Vec<f64> =
            (0..b.len().saturating_sub(1)).filter(keep).map(|k| b[k + 1] - b[k]).collect();
        pearson(&da, &db).ok_or_else(|| Error::Singular {
            what: "correlation",
            reason: format!("c{} or c{} does not change", i + 1, j + 1),
        })
    }

    /// Largest |c_i| over the samples, per constant (for difference histories).
    pub fn max_abs(&self) -> Vec6 {
        self.constants.iter().fold(Vec6::zeros(), |m, c| m.sup(&c.abs()))
    }

    /// Largest |c_i(t) - c_i(t0)| over the samples, per constant.
    pub fn max_abs_change(&self) -> Vec6 {
        let first = self.constants.first().copied().unwrap_or_else(Vec6::zeros);
        self.constants.iter().fold(Vec6::zeros(), |m, c| m.sup(&(c - first).abs()))
    }

    /// self - other sample by sample (same times and segments required).
    pub fn difference(&self, other: &ConstantsHistory) -> Result<ConstantsHistory> {
        let same_times = self.times.len() == other.times.len()
            && self
                .times
                .iter()
                .zip(&other.times)
                .all(|(a, b)| (a - b).abs() <= 1e-9 * self.period);
        if !same_times || self.segment != other.segment {
            return Err(Error::invalid(
                "histories",
                format!(
                    "a difference needs the same sample times and re-initialisations ({} and {} samples)",
                    self.len(),
                    other.len()
                ),
            ));
        }
        Ok(ConstantsHistory {
            model: None,
            label: format!("[{}] - [{}]", self.label, other.label),
            constants: self.constants.iter().zip(&other.constants).map(|(a, b)| a - b).collect(),
            states: self.states.iter().zip(&other.states).map(|(a, b)| a - b).collect(),
            ..self.clone()
        })
    }
}
