//! Periodic-orbit benchmarks: the monodromy, a fixed-period correction, the Floquet
//! decomposition (B&S's stable halo and the 9:2 NRHO) and a whole family. Run with
//! `cargo bench --bench periodic`.
//!
//! Issue 17's item "fixed-period halo correction + monodromy + Floquet modes" (stable L2
//! halo, 5-digit guess, T = 9.504 d), measured 2026-12-15 17:10 UTC on the 2-core machine,
//! quiet (load average 1.7, nothing else running). Medians:
//!
//! | stage | time |
//! |---|---|
//! | whole item (target <= 0.9 ms) | 0.711 ms |
//! | Newton iterations: 3 + the converged check = 4 half periods with STM, end states only | 0.356 ms |
//! | the orbit: one full period with STM, dense (monodromy, closure, extents) | 0.262 ms |
//! | Floquet modes: eigen-decomposition, Jordan pair, modes (period reused) | 0.016 ms |
//!
//! The rest (~0.08 ms) is the orbit's record (extents, Jacobi constant, labels). The same
//! item was 0.915 ms on the quiet machine before the structured variational product (A Phi
//! without A's zero blocks, bit for bit the full product: `integrate::second_order_jacobian_times`,
//! the 42-state RHS 2x cheaper), 1.4 ms in the issue, ~2.5-3.0 ms under load before the
//! earlier savings (both bit-identical): the corrector's Newton iterations skip the 3
//! dense-output stages of each step (they need only x(T/2) and Phi(T/2)), and the Floquet
//! modes take the orbit's own one-period propagation instead of integrating it again (so the
//! "monodromy" bench below measures that reuse). The rest is the integrator
//! (`benches/core.rs`).

#[path = "../tests/common/mod.rs"]
mod common;

use criterion::{criterion_group, criterion_main, Criterion};
use relmo::astro::dynamics::cr3bp::Cr3bpModel;
use relmo::astro::integrate::{propagate_stm, Options};
use relmo::astro::modes::floquet::{FloquetModes, FloquetOptions};
use relmo::astro::monodromy::monodromy;
use relmo::astro::periodic::corrector::{correct, correct_ends, Constraint, CorrectorOptions};
use relmo::astro::periodic::families::{Branch, Family, FamilyOptions};
use relmo::astro::periodic::PeriodicOrbit;
use std::hint::black_box;

fn periodic(c: &mut Criterion) {
    let em = common::earth_moon();
    let (x0, period) = common::stable_l2_halo();
    let orbit = PeriodicOrbit::correct_guess(em, &x0, period, &CorrectorOptions::default())
        .expect("the halo corrects");
    c.bench_function("monodromy: L2 halo, one period, 42 states, 1e-12", |b| {
        b.iter(|| monodromy(black_box(&orbit), &Options::default()).expect("propagates"))
    });
    // The catalogue-style guess of DESIGN.md (5 digits), corrected at fixed period.
    let guess = common::stable_l2_halo_guess();
    // The whole of issue 17's item: correction at fixed period, the orbit (one full period
    // with its STM: the monodromy), its Floquet modes (which reuse that propagation).
    let state = relmo::astro::Vec6::new(guess[0], 0.0, guess[1], 0.0, guess[2], 0.0);
    let fixed = |x: &relmo::astro::Vec6| {
        PeriodicOrbit::correct_guess(em, x, period, &CorrectorOptions::default()).expect("corrects")
    };
    let o = fixed(&state);
    println!("fixed-period correction: {} Newton iterations", o.iterations);
    c.bench_function("fixed-period halo correction + monodromy + Floquet modes", |b| {
        b.iter(|| {
            let o = fixed(black_box(&state));
            FloquetModes::new(&o, &FloquetOptions::default()).expect("decomposes")
        })
    });
    // Its stages: the Newton iterations (half-period STM, end states only), the full period
    // with its STM (dense), the decomposition of the monodromy with the modes.
    c.bench_function("stage: Newton iterations (half periods, end states only)", |b| {
        b.iter(|| {
            correct_ends(
                &em.dynamics,
                black_box(guess),
                false,
                &Constraint::Period(period),
                &CorrectorOptions::default(),
            )
            .expect("converges")
        })
    });
    c.bench_function("stage: one full period with STM (dense)", |b| {
        b.iter(|| {
            propagate_stm(&em.dynamics, 0.0, black_box(o.state0), o.period, &Options::default())
        })
    });
    c.bench_function("stage: Floquet modes of the corrected orbit (eigen, modes)", |b| {
        b.iter(|| FloquetModes::new(black_box(&o), &FloquetOptions::default()).expect("decomposes"))
    });
    c.bench_function("fixed-period halo correction from a 5-digit guess", |b| {
        b.iter(|| {
            correct(
                &em.dynamics,
                black_box(guess),
                false,
                &Constraint::Period(period),
                &CorrectorOptions::default(),
            )
            .expect("converges")
        })
    });
    c.bench_function("Floquet decomposition (monodromy, eigenvectors, basis)", |b| {
        b.iter(|| {
            FloquetModes::new(black_box(&orbit), &FloquetOptions::default()).expect("decomposes")
        })
    });
    // The 9:2 L2 southern NRHO (JPL catalogue state, 6.550 d): a flip pair, P 2T-periodic.
    // Target (issue 12): under 5 ms.
    let jpl = relmo::astro::dynamics::cr3bp::Cr3bpModel::by_name("earth-moon-jpl").expect("named");
    let nrho = relmo::astro::Vec6::new(
        1.0194950346315226,
        0.0,
        -0.18029589057453502,
        0.0,
        -0.09768627834860942,
        0.0,
    );
    let nrho =
        PeriodicOrbit::correct_guess(jpl, &nrho, 1.4777635110415546, &CorrectorOptions::default())
            .expect("the NRHO corrects");
    c.bench_function("Floquet modes of the 9:2 NRHO (flip pair, 1e-12)", |b| {
        b.iter(|| {
            FloquetModes::new(black_box(&nrho), &FloquetOptions::default()).expect("decomposes")
        })
    });
    // Issue 12: the Earth-Moon L2 halo family from its bifurcation (root-finding on the planar
    // Lyapunov family included) through the NRHO range to the lunar surface, target < 1 s on
    // one core; and the Sun-Earth L1 family to the Earth's surface for the small-mu case.
    let mut group = c.benchmark_group("family");
    group.sample_size(10);
    group.bench_function("Earth-Moon L2 halo family, bifurcation to the lunar surface", |b| {
        b.iter(|| {
            Family::halo(em, 2, Branch::North, &FamilyOptions::default(), |_, _| {})
                .expect("builds")
        })
    });
    let se = Cr3bpModel::by_name("sun-earth").expect("known system");
    group.bench_function("Sun-Earth L1 halo family, bifurcation to the Earth's surface", |b| {
        b.iter(|| {
            Family::halo(se, 1, Branch::North, &FamilyOptions::default(), |_, _| {})
                .expect("builds")
        })
    });
    group.finish();
}

criterion_group!(benches, periodic);
criterion_main!(benches);
