//! Design sweeps (B&S Sec. IV.A, Fig. 7-9): the relative orbit x(t) = Psi(t) c over one
//! period while one constant varies, optionally re-scaled so that norm(c) stays that of the
//! original constants, with the initial (t0) and mid-orbit (t0 + T/2) points the figures mark.
//! The modes are evaluated once per time (on all cores) and reused for every value of the
//! sweep.

use super::FundamentalSolutions;
use crate::astro::{Error, Mat6, Result, Vec6};

/// One curve of a sweep.
#[derive(Debug, Clone)]
pub struct SweepCurve {
    /// The value given to the swept constant (before any re-scaling).
    pub value: f64,
    /// The constants used (re-scaled when asked).
    pub c: Vec6,
    /// States x(t_k) = Psi(t_k) c on the sample times.
    pub states: Vec<Vec6>,
    /// x(t0): the "dot" marker of Fig. 7-9.
    pub start: Vec6,
    /// x(t0 + T/2): the "x" marker of Fig. 7-9.
    pub mid: Vec6,
}

/// A sweep: the shared sample times and one curve per value.
#[derive(Debug, Clone)]
pub struct Sweep {
    /// Sample times (t0 to t0 + orbits T).
    pub times: Vec<f64>,
    /// One curve per swept value.
    pub curves: Vec<SweepCurve>,
}

/// `points` times evenly spaced over `orbits` periods from the epoch (both ends included).
pub fn sample_times<F: FundamentalSolutions + ?Sized>(
    modes: &F,
    orbits: f64,
    points: usize,
) -> Result<Vec<f64>> {
    if !(orbits.is_finite() && orbits > 0.0) {
        return Err(Error::invalid("orbits", format!("orbits = {orbits} must be positive")));
    }
    if points < 2 {
        return Err(Error::invalid("points", format!("points = {points} must be at least 2")));
    }
    let (t0, span) = (modes.epoch(), orbits * modes.period());
    Ok((0..points).map(|k| t0 + span * k as f64 / (points - 1) as f64).collect())
}

/// Vary constant `index` (0-based: 0 is c1) of `c0` over `values`; with `rescale` each c is
/// scaled to norm(c0) (B&S Fig. 8-9). Errors: index out of range, a re-scaled c of zero norm.
pub fn sweep<F: FundamentalSolutions + ?Sized>(
    modes: &F,
    c0: &Vec6,
    index: usize,
    values: &[f64],
    rescale: bool,
    orbits: f64,
    points: usize,
) -> Result<Sweep> {
    if index > 5 {
        return Err(Error::invalid(
            "sweep index",
            format!("index {index} out of range: 0 is c1, 5 is c6"),
        ));
    }
    let times = sample_times(modes, orbits, points)?;
    // Psi(t_k) is the costly part (a dense-output evaluation for Floquet modes): all cores.
    let psis: Vec<Mat6> = crate::astro::interrupt::par_map(&times, |&t| modes.psi(t))?
        .into_iter()
        .collect::<Result<_>>()?;
    let (t0, half) = (modes.epoch(), 0.5 * modes.period());
    let (psi0, psi_mid) = (modes.psi(t0)?, modes.psi(t0 + half)?);
    let norm0 = c0.norm();
    let mut curves = Vec::with_capacity(values.len());
    for &value in values {
        let mut c = *c0;
        c[index] = value;
        if rescale {
            let n = c.norm();
            if n.is_nan() || n <= 0.0 {
                return Err(Error::invalid(
                    "sweep",
                    format!(
                        "c{} = {value} gives norm(c) = 0, which cannot be re-scaled",
                        index + 1
                    ),
                ));
            }
            c *= norm0 / n;
        }
        curves.push(SweepCurve {
            value,
            c,
            states: psis.iter().map(|p| p * c).collect(),
            start: psi0 * c,
            mid: psi_mid * c,
        });
    }
    Ok(Sweep { times, curves })
}
