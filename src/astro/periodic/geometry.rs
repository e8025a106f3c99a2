//! Geometry of a propagated orbit: extrema of any function of the state (perilune, extents)
//! and samples placed where the motion is fast (equal arc length, or the integrator's own
//! steps, which shorten at perilune).

use crate::astro::integrate::StmTrajectory;
use crate::astro::{Result, Vec3, Vec6};

/// The states at every step boundary and 3 interior points per step, in time order.
fn scan(tr: &StmTrajectory) -> Result<Vec<(f64, Vec6)>> {
    let times = tr.solution.step_times();
    let mut samples: Vec<(f64, Vec6)> = Vec::with_capacity(4 * times.len());
    for w in times.windows(2) {
        for k in 0..4 {
            let t = w[0] + (w[1] - w[0]) * k as f64 / 4.0;
            samples.push((t, tr.state_at(t)?));
        }
    }
    if let Some(&t) = times.last() {
        samples.push((t, tr.state_at(t)?));
    }
    Ok(samples)
}

/// The largest value of `f` over the trajectory, from the scanned samples refined by
/// golden-section search between the neighbours of the best sample.
fn refine_max(
    tr: &StmTrajectory,
    samples: &[(f64, Vec6)],
    f: &impl Fn(&Vec6) -> f64,
) -> Result<(f64, f64)> {
    let vals: Vec<f64> = samples.iter().map(|(_, x)| f(x)).collect();
    let Some(best) = (0..vals.len()).max_by(|&i, &j| vals[i].total_cmp(&vals[j])) else {
        let t0 = tr.solution.t0();
        return Ok((t0, f(&tr.state_at(t0)?)));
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
    let mut out = (samples[best].0, vals[best]);
    for cand in [(c, fc), (d, fd)] {
        if cand.1 > out.1 {
            out = cand;
        }
    }
    Ok(out)
}

/// The largest value of `f(state)` over a dense trajectory and its time: sampled at every step
/// boundary and 3 interior points per step, then refined by golden-section search around the
/// best sample (the steps of a 1e-12 integration resolve every extremum of a smooth orbit).
pub fn argmax(tr: &StmTrajectory, f: impl Fn(&Vec6) -> f64) -> Result<(f64, f64)> {
    refine_max(tr, &scan(tr)?, &f)
}

/// The largest value of `f(state)` over a dense trajectory ([`argmax`]).
pub fn extremum(tr: &StmTrajectory, f: impl Fn(&Vec6) -> f64) -> Result<f64> {
    argmax(tr, f).map(|(_, v)| v)
}

/// The box around an orbit and its closest approaches to the primaries.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Extents {
    /// Smallest x, y, z over the orbit (LU).
    pub min: Vec3,
    /// Largest x, y, z over the orbit (LU).
    pub max: Vec3,
    /// Smallest distance to P1 and to P2 (LU).
    pub closest: [f64; 2],
    /// Largest distance to P2 (apolune radius, LU).
    pub farthest_p2: f64,
}

impl Extents {
    /// The extent along each axis, max - min (LU).
    pub fn size(&self) -> Vec3 {
        self.max - self.min
    }

    /// Of a whole period (`symmetric` false), or of half a period of an orbit symmetric about
    /// the xz-plane (`symmetric` true: y of the other half is the mirror image, so
    /// min y = -max |y|; x, z and the distances repeat).
    pub fn of(tr: &StmTrajectory, p1: Vec3, p2: Vec3, symmetric: bool) -> Result<Self> {
        let pos = |x: &Vec6| Vec3::new(x[0], x[1], x[2]);
        let samples = scan(tr)?;
        let top = |f: &dyn Fn(&Vec6) -> f64| refine_max(tr, &samples, &f).map(|(_, v)| v);
        let mut min = Vec3::zeros();
        let mut max = Vec3::zeros();
        for k in 0..3 {
            max[k] = top(&|x| x[k])?;
            min[k] = -top(&|x| -x[k])?;
        }
        if symmetric {
            let ymax = max[1].abs().max(min[1].abs());
            max[1] = ymax;
            min[1] = -ymax;
        }
        let closest = [-top(&|x| -(pos(x) - p1).norm())?, -top(&|x| -(pos(x) - p2).norm())?];
        let farthest_p2 = top(&|x| (pos(x) - p2).norm())?;
        Ok(Extents { min, max, closest, farthest_p2 })
    }

    /// The mirror image z -> -z.
    pub fn mirrored(&self) -> Self {
        let mut e = *self;
        e.min.z = -self.max.z;
        e.max.z = -self.min.z;
        e
    }
}

/// Where samples of one period go.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sampling {
    /// Evenly spaced in time.
    UniformTime,
    /// Evenly spaced in arc length (position), so dense where the motion is fast (perilune).
    ArcLength,
    /// The integrator's own step boundaries (the count is the integrator's, not the caller's):
    /// short steps where the dynamics change fast.
    Steps,
}

/// `n` >= 2 (time, state) samples of the trajectory `tr` over [t0, t1] by `how`; the first is
/// at t0 and the last at t1 (except for [`Sampling::Steps`], which returns every step
/// boundary and ignores `n`).
pub fn samples(tr: &StmTrajectory, n: usize, how: Sampling) -> Result<Vec<(f64, Vec6)>> {
    let (t0, t1) = (tr.solution.t0(), tr.solution.t1());
    let n = n.max(2);
    let times: Vec<f64> = match how {
        Sampling::UniformTime => {
            (0..n).map(|k| t0 + (t1 - t0) * k as f64 / (n - 1) as f64).collect()
        }
        Sampling::Steps => tr.solution.step_times(),
        Sampling::ArcLength => {
            // Cumulative arc length at 8 points per step (Simpson on each pair of sub-intervals
            // of the speed), then inverted piecewise linearly.
            let steps = tr.solution.step_times();
            let mut ts = Vec::with_capacity(8 * steps.len());
            for w in steps.windows(2) {
                for k in 0..8 {
                    ts.push(w[0] + (w[1] - w[0]) * k as f64 / 8.0);
                }
            }
            ts.push(t1);
            let speed = |t: f64| -> Result<f64> {
                let x = tr.state_at(t)?;
                Ok(Vec3::new(x[3], x[4], x[5]).norm())
            };
            let mut s = vec![0.0; ts.len()];
            let mut v_prev = speed(ts[0])?;
            for i in 1..ts.len() {
                let (a, b) = (ts[i - 1], ts[i]);
                let vm = speed(0.5 * (a + b))?;
                let vb = speed(b)?;
                s[i] = s[i - 1] + (b - a) * (v_prev + 4.0 * vm + vb) / 6.0;
                v_prev = vb;
            }
            let total = s[s.len() - 1];
            let mut out = Vec::with_capacity(n);
            let mut j = 0;
            for k in 0..n {
                let target = total * k as f64 / (n - 1) as f64;
                while j + 2 < s.len() && s[j + 1] < target {
                    j += 1;
                }
                let (sa, sb) = (s[j], s[j + 1]);
                let f = if sb > sa { ((target - sa) / (sb - sa)).clamp(0.0, 1.0) } else { 0.0 };
                out.push(ts[j] + f * (ts[j + 1] - ts[j]));
            }
            out[0] = t0;
            out[n - 1] = t1;
            out
        }
    };
    times.into_iter().map(|t| tr.state_at(t).map(|x| (t, x))).collect()
}
