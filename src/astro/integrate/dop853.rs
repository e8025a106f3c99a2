//! The DOP853 stepper (Hairer's `DP86CO`): step-size control, the 12 + 4 stages, the error
//! estimate and the dense-output coefficients of every accepted step.
//!
//! This file is long because `integrate_impl` is one loop over Hairer's stages: splitting it
//! would scatter the order of operations that keeps results identical bit for bit (and the
//! AVX2 copy of the loop) across functions.

use super::events::Observer;
use super::options::Options;
use super::solution::{Solution, Stats};
use super::state::OdeState;
use super::tableau::*;
use crate::astro::{Error, Result};

/// Hairer's `SAFE`.
const SAFE: f64 = 0.9;
/// 1 / `FAC1` (FAC1 = 0.333): a step shrinks at most by this factor.
const FACC1: f64 = 1.0 / 0.333;
/// 1 / `FAC2` (FAC2 = 6): a step grows at most 6 times.
const FACC2: f64 = 1.0 / 6.0;
/// Hairer's PI-control `BETA`; 0 (plain control) is dop853's default.
const BETA: f64 = 0.0;
/// Error exponent 1/8 - 0.2 BETA (`EXPO1`).
const EXPO1: f64 = 1.0 / 8.0 - BETA * 0.2;
/// Consecutive non-finite step attempts (each shrinking h by 1/3) before giving up.
const MAX_NONFINITE_RETRIES: usize = 40;

/// A right-hand side must not change the dimension of its output (possible with `DVector`).
fn check_dims<S: OdeState>(k: &[S], n: usize, t: f64) -> Result<()> {
    match k.iter().find(|s| s.dim() != n) {
        Some(bad) => Err(Error::invalid(
            "right-hand side",
            format!(
                "at t = {t} it wrote a derivative of dimension {} for a state of {n}",
                bad.dim()
            ),
        )),
        None => Ok(()),
    }
}

fn all_finite(x: &[f64]) -> bool {
    x.iter().all(|v| v.is_finite())
}

fn check_tolerance(name: &'static str, value: f64) -> Result<()> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(Error::invalid(name, format!("{value} must be positive and finite")))
    }
}

/// Hairer's `HINIT`: a first step from the size of x0, f(t0, x0) and an estimate of the second
/// derivative by one explicit Euler step (Hairer, Nørsett & Wanner, Sec. II.4).
#[allow(clippy::too_many_arguments)] // private helper: the solver's buffers
fn initial_step<S: OdeState, F: FnMut(f64, &S, &mut S)>(
    f: &mut F,
    t0: f64,
    y0: &S,
    f0: &S,
    dir: f64,
    hmax: f64,
    opts: &Options,
    y1: &mut S,
    f1: &mut S,
) -> f64 {
    let (rtol, atol) = (opts.rtol, opts.atol);
    let (mut dnf, mut dny) = (0.0, 0.0);
    for (&y, &d) in y0.components().iter().zip(f0.components()) {
        let sk = atol + rtol * y.abs();
        dnf += (d / sk) * (d / sk);
        dny += (y / sk) * (y / sk);
    }
    let mut h = if dnf <= 1e-10 || dny <= 1e-10 { 1e-6 } else { (dny / dnf).sqrt() * 0.01 };
    h = h.min(hmax);
    y1.set_stage(y0, dir * h, [(1.0, f0)]);
    f(t0 + dir * h, y1, f1);
    let mut der2 = 0.0;
    for ((&y, &a), &b) in y0.components().iter().zip(f0.components()).zip(f1.components()) {
        let sk = atol + rtol * y.abs();
        der2 += ((b - a) / sk) * ((b - a) / sk);
    }
    let der2 = der2.sqrt() / h;
    // f64::max ignores a NaN operand, so a non-finite f1 falls back on the f0 estimate.
    let der12 = der2.max(dnf.sqrt());
    let h1 = if der12 <= 1e-15 { (1e-6f64).max(h * 1e-3) } else { (0.01 / der12).powf(1.0 / 8.0) };
    let h = (100.0 * h).min(h1).min(hmax);
    dir * h
}

/// The DOP853 driver shared by all public entry points.
///
/// On x86-64 CPUs with AVX2 the driver runs in a copy compiled for AVX2 (wider vectors in the
/// stage combinations, about twice as fast there). Only AVX2 is enabled, not FMA, so every
/// operation rounds as in the baseline build and the results do not depend on the CPU.
pub(super) fn integrate<S, F, O>(
    f: F,
    t0: f64,
    x0: S,
    t1: f64,
    opts: &Options,
    obs: &mut O,
) -> Result<Solution<S>>
where
    S: OdeState,
    F: FnMut(f64, &S, &mut S),
    O: Observer<S>,
{
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: `integrate_avx2` only requires AVX2, which the running CPU has (detected
            // just above).
            return unsafe { integrate_avx2(f, t0, x0, t1, opts, obs) };
        }
    }
    integrate_impl(f, t0, x0, t1, opts, obs)
}

/// [`integrate_impl`] compiled with AVX2 enabled.
///
/// # Safety
/// The CPU must support AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn integrate_avx2<S, F, O>(
    f: F,
    t0: f64,
    x0: S,
    t1: f64,
    opts: &Options,
    obs: &mut O,
) -> Result<Solution<S>>
where
    S: OdeState,
    F: FnMut(f64, &S, &mut S),
    O: Observer<S>,
{
    integrate_impl(f, t0, x0, t1, opts, obs)
}

/// The DOP853 stepping loop (Hairer's `DP86CO`).
#[inline(always)]
fn integrate_impl<S, F, O>(
    mut f: F,
    t0: f64,
    x0: S,
    t1: f64,
    opts: &Options,
    obs: &mut O,
) -> Result<Solution<S>>
where
    S: OdeState,
    F: FnMut(f64, &S, &mut S),
    O: Observer<S>,
{
    if !t0.is_finite() {
        return Err(Error::invalid("initial time", format!("{t0} is not finite")));
    }
    if !t1.is_finite() {
        return Err(Error::invalid("final time", format!("{t1} is not finite")));
    }
    check_tolerance("relative tolerance", opts.rtol)?;
    check_tolerance("absolute tolerance", opts.atol)?;
    if let Some(h) = opts.h_initial {
        check_tolerance("initial step", h.abs())?;
    }
    if let Some(h) = opts.h_max {
        check_tolerance("maximum step", h)?;
    }
    let n = x0.dim();
    if n == 0 {
        return Err(Error::invalid("initial state", "the state has no components"));
    }
    if !all_finite(x0.components()) {
        return Err(Error::invalid("initial state", format!("{:?} is not finite", x0)));
    }
    obs.start(t0, &x0);
    if t0 == t1 {
        return Ok(Solution::trivial(t0, x0));
    }

    let dir = if t1 > t0 { 1.0 } else { -1.0 };
    let span = (t1 - t0).abs();
    let hmax = opts.h_max.unwrap_or(span);
    // Below this |h| the step no longer changes t meaningfully (Hairer: 0.1|h| <= |t| uround).
    let h_floor_scale = 10.0 * f64::EPSILON;

    let mut stats = Stats::default();
    let dense = obs.dense();
    let mut sol = Solution {
        final_state: x0.clone(),
        x0: x0.clone(),
        t0,
        t1,
        times: vec![t0],
        h: Vec::new(),
        cont: Vec::with_capacity(if dense { 8 * n * 64 } else { 0 }),
        stats,
        dense,
    };

    // Stage buffers, allocated once: k[0..12] the 12 stages (k[0] = f(t, y)), k[12] the
    // derivative at the new point, k[13..16] the dense-output stages (0-based Hairer k_{j+1}).
    let mut k: [S; 16] = std::array::from_fn(|_| x0.zeros_like());
    let mut ys = x0.zeros_like();
    let mut incr = x0.zeros_like();
    let mut ynew = x0.zeros_like();
    let mut y = x0;
    let mut t = t0;

    f(t, &y, &mut k[0]);
    stats.n_eval += 1;
    check_dims(&k[..1], n, t)?;
    if !all_finite(k[0].components()) {
        return Err(Error::Integration {
            t,
            reason: "the right-hand side is not finite at the initial state".into(),
        });
    }

    let mut h = match opts.h_initial {
        Some(h0) => dir * h0.abs().min(hmax),
        None => {
            let (k0, rest) = k.split_at_mut(1);
            stats.n_eval += 1;
            initial_step(&mut f, t, &y, &k0[0], dir, hmax, opts, &mut ys, &mut rest[0])
        }
    };
    if !(h.is_finite() && h != 0.0) {
        h = dir * (1e-6 * span).min(hmax);
    }

    let mut facold: f64 = 1e-4;
    let mut reject = false;
    let mut n_steps = 0usize;
    let mut nonfinite_retries = 0usize;

    loop {
        // Ctrl-C and the run's time/operation budget stop a long integration (one poll a step).
        crate::astro::interrupt::check()?;
        if n_steps >= opts.max_steps {
            return Err(Error::Integration {
                t,
                reason: format!(
                    "maximum number of steps ({}) reached before t1 = {t1} (h = {h:.3e})",
                    opts.max_steps
                ),
            });
        }
        if h.abs() <= h_floor_scale * t.abs().max(span) {
            let why = if nonfinite_retries > 0 {
                " after the right-hand side returned non-finite values"
            } else {
                ""
            };
            return Err(Error::Integration {
                t,
                reason: format!("step size underflow (h = {h:.3e}){why}"),
            });
        }
        let mut last = false;
        if dir * (t + 1.01 * h - t1) > 0.0 {
            h = t1 - t;
            last = true;
        }
        n_steps += 1;

        // ---- the 12 stages (Hairer's dop853 tableau, 0-based stage index) ----
        {
            ys.set_stage(&y, h, [(A21, &k[0])]);
            f(t + C2 * h, &ys, &mut k[1]);
            ys.set_stage(&y, h, [(A31, &k[0]), (A32, &k[1])]);
            f(t + C3 * h, &ys, &mut k[2]);
            ys.set_stage(&y, h, [(A41, &k[0]), (A43, &k[2])]);
            f(t + C4 * h, &ys, &mut k[3]);
            ys.set_stage(&y, h, [(A51, &k[0]), (A53, &k[2]), (A54, &k[3])]);
            f(t + C5 * h, &ys, &mut k[4]);
            ys.set_stage(&y, h, [(A61, &k[0]), (A64, &k[3]), (A65, &k[4])]);
            f(t + C6 * h, &ys, &mut k[5]);
            ys.set_stage(&y, h, [(A71, &k[0]), (A74, &k[3]), (A75, &k[4]), (A76, &k[5])]);
            f(t + C7 * h, &ys, &mut k[6]);
            ys.set_stage(
                &y,
                h,
                [(A81, &k[0]), (A84, &k[3]), (A85, &k[4]), (A86, &k[5]), (A87, &k[6])],
            );
            f(t + C8 * h, &ys, &mut k[7]);
            ys.set_stage(
                &y,
                h,
                [
                    (A91, &k[0]),
                    (A94, &k[3]),
                    (A95, &k[4]),
                    (A96, &k[5]),
                    (A97, &k[6]),
                    (A98, &k[7]),
                ],
            );
            f(t + C9 * h, &ys, &mut k[8]);
            ys.set_stage(
                &y,
                h,
                [
                    (A101, &k[0]),
                    (A104, &k[3]),
                    (A105, &k[4]),
                    (A106, &k[5]),
                    (A107, &k[6]),
                    (A108, &k[7]),
                    (A109, &k[8]),
                ],
            );
            f(t + C10 * h, &ys, &mut k[9]);
            ys.set_stage(
                &y,
                h,
                [
                    (A111, &k[0]),
                    (A114, &k[3]),
                    (A115, &k[4]),
                    (A116, &k[5]),
                    (A117, &k[6]),
                    (A118, &k[7]),
                    (A119, &k[8]),
                    (A1110, &k[9]),
                ],
            );
            f(t + C11 * h, &ys, &mut k[10]);
            ys.set_stage(
                &y,
                h,
                [
                    (A121, &k[0]),
                    (A124, &k[3]),
                    (A125, &k[4]),
                    (A126, &k[5]),
                    (A127, &k[6]),
                    (A128, &k[7]),
                    (A129, &k[8]),
                    (A1210, &k[9]),
                    (A1211, &k[10]),
                ],
            );
            f(t + h, &ys, &mut k[11]);
            stats.n_eval += 11;
            check_dims(&k[..12], n, t)?;

            // 8th-order increment and solution.
            incr.set_combination(
                1.0,
                [
                    (B1, &k[0]),
                    (B6, &k[5]),
                    (B7, &k[6]),
                    (B8, &k[7]),
                    (B9, &k[8]),
                    (B10, &k[9]),
                    (B11, &k[10]),
                    (B12, &k[11]),
                ],
            );
        }
        ynew.set_stage(&y, h, [(1.0, &incr)]);

        // ---- error estimate: 5th-order (ER) and 3rd-order (B - BHH) parts, Hairer's norm ----
        let (mut err5, mut err3) = (0.0, 0.0);
        let mut finite = true;
        {
            let yv = &y.components()[..n];
            let yn = &ynew.components()[..n];
            let inc = &incr.components()[..n];
            let k0 = &k[0].components()[..n];
            let k5 = &k[5].components()[..n];
            let k6 = &k[6].components()[..n];
            let k7 = &k[7].components()[..n];
            let k8 = &k[8].components()[..n];
            let k9 = &k[9].components()[..n];
            let k10 = &k[10].components()[..n];
            let k11 = &k[11].components()[..n];
            for i in 0..n {
                finite &= yn[i].is_finite();
                let sk = opts.atol + opts.rtol * yv[i].abs().max(yn[i].abs());
                let e3 = inc[i] - BHH1 * k0[i] - BHH2 * k8[i] - BHH3 * k11[i];
                let e5 = ER1 * k0[i]
                    + ER6 * k5[i]
                    + ER7 * k6[i]
                    + ER8 * k7[i]
                    + ER9 * k8[i]
                    + ER10 * k9[i]
                    + ER11 * k10[i]
                    + ER12 * k11[i];
                err3 += (e3 / sk) * (e3 / sk);
                err5 += (e5 / sk) * (e5 / sk);
            }
        }
        let mut deno = err5 + 0.01 * err3;
        if deno <= 0.0 {
            deno = 1.0;
        }
        let err = h.abs() * err5 * (1.0 / (n as f64 * deno)).sqrt();

        if !(finite && err.is_finite()) {
            // An infinite error: shrink as far as one rejection may, and retry.
            nonfinite_retries += 1;
            if nonfinite_retries > MAX_NONFINITE_RETRIES {
                return Err(Error::Integration {
                    t,
                    reason: format!(
                        "non-finite state or derivative in {nonfinite_retries} consecutive step \
                         attempts (h = {h:.3e})"
                    ),
                });
            }
            stats.n_rejected += 1;
            reject = true;
            h /= FACC1;
            continue;
        }

        // ---- step-size control (Hairer's dop853, with FAC1 = 0.333, FAC2 = 6) ----
        let fac11 = err.powf(EXPO1);
        let fac = if BETA > 0.0 { fac11 / facold.powf(BETA) } else { fac11 };
        // err is finite here (checked above), so fac is not NaN and clamp cannot panic.
        let fac = (fac / SAFE).clamp(FACC2, FACC1);
        let mut hnew = h / fac;

        if err > 1.0 {
            stats.n_rejected += 1;
            reject = true;
            h /= FACC1.min(fac11 / SAFE);
            continue;
        }

        // ---- accepted: derivative at the new point and the 3 dense-output stages ----
        let t_new = if last { t1 } else { t + h };
        f(t_new, &ynew, &mut k[12]);
        if !dense {
            stats.n_eval += 1;
            check_dims(&k[12..13], n, t)?;
        } else {
            ys.set_stage(
                &y,
                h,
                [
                    (A141, &k[0]),
                    (A147, &k[6]),
                    (A148, &k[7]),
                    (A149, &k[8]),
                    (A1410, &k[9]),
                    (A1411, &k[10]),
                    (A1412, &k[11]),
                    (A1413, &k[12]),
                ],
            );
            f(t + C14 * h, &ys, &mut k[13]);
            ys.set_stage(
                &y,
                h,
                [
                    (A151, &k[0]),
                    (A156, &k[5]),
                    (A157, &k[6]),
                    (A158, &k[7]),
                    (A1511, &k[10]),
                    (A1512, &k[11]),
                    (A1513, &k[12]),
                    (A1514, &k[13]),
                ],
            );
            f(t + C15 * h, &ys, &mut k[14]);
            ys.set_stage(
                &y,
                h,
                [
                    (A161, &k[0]),
                    (A166, &k[5]),
                    (A167, &k[6]),
                    (A168, &k[7]),
                    (A169, &k[8]),
                    (A1613, &k[12]),
                    (A1614, &k[13]),
                    (A1615, &k[14]),
                ],
            );
            f(t + C16 * h, &ys, &mut k[15]);
            stats.n_eval += 4;
            check_dims(&k[12..], n, t)?;
        }
        let new_stages = if dense { &k[12..16] } else { &k[12..13] };
        if !new_stages.iter().all(|s| all_finite(s.components())) {
            nonfinite_retries += 1;
            if nonfinite_retries > MAX_NONFINITE_RETRIES {
                return Err(Error::Integration {
                    t,
                    reason: format!(
                        "non-finite derivative in {nonfinite_retries} consecutive step attempts \
                         (h = {h:.3e})"
                    ),
                });
            }
            stats.n_rejected += 1;
            reject = true;
            h /= FACC1;
            continue;
        }
        nonfinite_retries = 0;
        facold = err.max(1e-4);
        stats.n_accepted += 1;

        // ---- dense-output coefficients (Hairer's CONT(1..8)) ----
        if dense {
            let base = sol.cont.len();
            sol.cont.resize(base + 8 * n, 0.0);
            let dst = &mut sol.cont[base..];
            let (c0, rest) = dst.split_at_mut(n);
            let (c1, rest) = rest.split_at_mut(n);
            let (c2, rest) = rest.split_at_mut(n);
            let (c3, rest) = rest.split_at_mut(n);
            let (c4, rest) = rest.split_at_mut(n);
            let (c5, rest) = rest.split_at_mut(n);
            let (c6, c7) = rest.split_at_mut(n);
            let yv = &y.components()[..n];
            let yn = &ynew.components()[..n];
            let k0 = &k[0].components()[..n];
            let k12 = &k[12].components()[..n];
            for i in 0..n {
                let ydiff = yn[i] - yv[i];
                let bspl = h * k0[i] - ydiff;
                c0[i] = yv[i];
                c1[i] = ydiff;
                c2[i] = bspl;
                c3[i] = ydiff - h * k12[i] - bspl;
            }
            // ys is free now: build each row there (fixed-size kernel), then store it.
            macro_rules! dense_row {
                ($out:expr, $d:ident) => {
                    ys.set_combination(
                        h,
                        [
                            ($d[0], &k[0]),
                            ($d[1], &k[5]),
                            ($d[2], &k[6]),
                            ($d[3], &k[7]),
                            ($d[4], &k[8]),
                            ($d[5], &k[9]),
                            ($d[6], &k[10]),
                            ($d[7], &k[11]),
                            ($d[8], &k[12]),
                            ($d[9], &k[13]),
                            ($d[10], &k[14]),
                            ($d[11], &k[15]),
                        ],
                    );
                    $out.copy_from_slice(ys.components());
                };
            }
            dense_row!(c4, D4);
            dense_row!(c5, D5);
            dense_row!(c6, D6);
            dense_row!(c7, D7);
        }
        sol.times.push(t_new);
        sol.h.push(h);

        // Advance: y <- ynew, k[0] <- f(t_new, y_new) (FSAL).
        std::mem::swap(&mut y, &mut ynew);
        k.swap(0, 12);
        t = t_new;

        if let Some((te, xe)) = obs.step(&sol, t, &y) {
            if let Some(end) = sol.times.last_mut() {
                *end = te;
            }
            sol.t1 = te;
            sol.final_state = xe;
            sol.stats = stats;
            return Ok(sol);
        }
        if last {
            sol.final_state = y;
            sol.stats = stats;
            return Ok(sol);
        }

        if hnew.abs() > hmax {
            hnew = dir * hmax;
        }
        if reject {
            hnew = dir * hnew.abs().min(h.abs());
        }
        reject = false;
        h = hnew;
    }
}
