//! Maneuver-plan benchmarks. Run with `cargo bench --bench control`.
//!
//! The fuel-optimal impulsive plan (SOCP with clarabel, B_c at every candidate time, the
//! certificate and the polish) on 100, 1000 and 10000 candidate times.
//! `plan_impulsive/kepler/N` is the paper's problem (Table 1 deputy to
//! c* = (0, 0, 0, 0, 3.61, 0), normalised spherical modes, Psi(t) evaluated at every candidate);
//! `plan_impulsive/kepler/stages/*` its stages one by one; `plan_impulsive/cw/N` the same on
//! the CW modes of B&S Eq. 15 (cheap Psi(t)), and `full_socp/N` one cone per candidate in a
//! single clarabel solve (no working set).
//!
//! Measured 2026-12-15 on the shared 2-core machine under a load average of 9-10 (other
//! builds running: every figure here is about 2x what a quiet machine gives; issue 17 quotes
//! 3.7 ms for the 100-point plan from the chief). Medians:
//!
//! | stage (kepler) | N = 100 | N = 1000 | N = 10000 |
//! |---|---|---|---|
//! | whole plan | 8.7 ms | 23.0 ms | 69.8 ms |
//! | B_c stack (Psi(t)^-1; measured serial, now on all cores) | 0.19 ms | 1.8 ms | 14.6 ms |
//! | row scaling and range | 0.011 ms | 0.083 ms | 0.67 ms |
//! | working-set rounds (clarabel) | 8.5 ms (3 solves, final set 40) | 20.9 ms (5, 65) | 41.0 ms (8, 94) |
//! | certificate (switching function, Eq. 62-63) | 0.008 ms | 0.031 ms | 0.21 ms |
//! | chief -> normalised modes -> c0 (once) | 0.34 ms | | |
//!
//! One clarabel solve on 32 candidates costs 2.3 ms here (14 interior-point iterations; the
//! KKT factorisation and its iterative refinement are 60 % of it). So the plan is the
//! clarabel solves: ~97 % at N = 100. The cost is linear in N through the B_c stack and the
//! switching function; the number of rounds grows slowly (3, 5, 8). The target of issue 17
//! (1.2 ms from the chief, "one solve of the final working set plus Psi(t)") needs fewer or
//! cheaper solves (a better first working set; the dual of Eq. 61 as the posed problem, whose
//! KKT system is half the size): either changes clarabel's iterates and so the printed
//! digits of every plan (gap, iterations, solves), which this change was not to do. Left
//! for a decision; `full_socp` (6.9 ms at 100, 104 ms at 1000) shows why the working set
//! stays.
//!
//! `two_burn_scan_100` (4950 pairs, all cores): 20.8 ms under that load.

#[path = "../tests/common/mod.rs"]
mod common;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use relmo::astro::constants::EARTH;
use relmo::astro::control::grid;
use relmo::astro::control::impulsive::{plan_impulsive, stages, ImpulsiveOptions};
use relmo::astro::control::two_burn::two_burn_scan;
use relmo::astro::dynamics::twobody::TwoBody;
use relmo::astro::elements::oe_diff::deputy_lvlh_at_epoch;
use relmo::astro::modes::cw::CwModes;
use relmo::astro::modes::kepler::SphericalModes;
use relmo::astro::modes::{FundamentalSolutions, Normalized};
use relmo::astro::Vec6;
use std::hint::black_box;

fn impulsive(c: &mut Criterion) {
    let chief = common::table1_chief();
    let delta = common::table1_delta();
    let mu = EARTH.mu;
    let kep = Normalized::new(SphericalModes::new(&chief, mu, 0.0).expect("modes")).expect("norm");
    let x0 = deputy_lvlh_at_epoch(&TwoBody::new(mu), &chief, &delta).expect("deputy");
    let kc0 = kep.constants(&x0, 0.0).expect("c0");
    let kc1 = Vec6::new(0.0, 0.0, 0.0, 0.0, 3.61, 0.0);
    let mut group = c.benchmark_group("plan_impulsive/kepler");
    group.sample_size(20);
    for points in [100usize, 1000, 10000] {
        let opts = ImpulsiveOptions::on(grid(1590.6, 12724.7, points).expect("grid"));
        group.bench_with_input(BenchmarkId::from_parameter(points), &opts, |b, o| {
            b.iter(|| plan_impulsive(&kep, black_box(&kc0), black_box(&kc1), o).expect("plan"))
        });
    }
    group.finish();
    // The stages of the plan, one by one (the same private functions plan_impulsive runs).
    let mut group = c.benchmark_group("plan_impulsive/kepler/stages");
    group.sample_size(20);
    let dc = kc1 - kc0;
    for points in [100usize, 1000, 10000] {
        let times = grid(1590.6, 12724.7, points).expect("grid");
        let bs = stages::control_matrices(&kep, &times).expect("B_c");
        let (eta, rounds, ws) = stages::socp(&bs, &dc).expect("socp");
        println!(
            "plan_impulsive/kepler/{points}: {rounds} clarabel solve(s), final working set {ws}"
        );
        group.bench_function(format!("B_c stack/{points}"), |b| {
            b.iter(|| stages::control_matrices(&kep, black_box(&times)).expect("B_c"))
        });
        group.bench_function(format!("scaling/{points}"), |b| {
            b.iter(|| stages::scaling_only(black_box(&bs), &dc).expect("scaling"))
        });
        group.bench_function(format!("working-set rounds/{points}"), |b| {
            b.iter(|| stages::socp(black_box(&bs), &dc).expect("socp"))
        });
        group.bench_function(format!("certificate/{points}"), |b| {
            b.iter(|| stages::certificate(black_box(&bs), &dc, &eta))
        });
        if points == 100 {
            let even: Vec<usize> = (0..32).map(|k| k * (points - 1) / 31).collect();
            group.bench_function("one clarabel solve, 32 candidates", |b| {
                b.iter(|| stages::one_solve(black_box(&bs), &dc, &even).expect("solve"))
            });
        }
    }
    group.finish();
    c.bench_function("kepler chief -> normalised spherical modes -> c0", |b| {
        b.iter(|| {
            let m =
                Normalized::new(SphericalModes::new(black_box(&chief), mu, 0.0).expect("modes"))
                    .expect("norm");
            let x0 = deputy_lvlh_at_epoch(&TwoBody::new(mu), &chief, &delta).expect("deputy");
            m.constants(&x0, 0.0).expect("c0")
        })
    });
    let mut group = c.benchmark_group("full_socp/kepler");
    group.sample_size(10);
    for points in [100usize, 1000] {
        let mut opts = ImpulsiveOptions::on(grid(1590.6, 12724.7, points).expect("grid"));
        opts.working_set = false;
        group.bench_with_input(BenchmarkId::from_parameter(points), &opts, |b, o| {
            b.iter(|| plan_impulsive(&kep, black_box(&kc0), black_box(&kc1), o).expect("plan"))
        });
    }
    group.finish();

    let cw = CwModes::new((EARTH.mu / 8600f64.powi(3)).sqrt(), 0.0).expect("valid mean motion");
    let n = cw.n;
    let c0 = Vec6::new(1.0, 2e-4, 0.6 * n, -0.3 * n, 0.5 * n, 0.2 * n);
    let c1 = Vec6::new(0.0, 0.0, 0.3 * n, 0.0, 0.0, 0.0);
    let mut group = c.benchmark_group("plan_impulsive/cw");
    group.sample_size(20);
    for points in [100usize, 1000, 10000] {
        let times = grid(1590.6, 12724.7, points).expect("grid");
        let opts = ImpulsiveOptions::on(times);
        group.bench_with_input(BenchmarkId::from_parameter(points), &opts, |b, o| {
            b.iter(|| plan_impulsive(&cw, black_box(&c0), black_box(&c1), o).expect("plan"))
        });
    }
    group.finish();
    let times = grid(1590.6, 12724.7, 100).expect("grid");
    c.bench_function("two_burn_scan_100", |b| {
        b.iter(|| two_burn_scan(&cw, black_box(&c0), &c1, &times).expect("scan"))
    });
}

criterion_group!(benches, impulsive);
criterion_main!(benches);
