//! Periodic-orbit benchmarks (issue 5). Run with `cargo bench --bench periodic`.

use criterion::{criterion_group, criterion_main, Criterion};
use relmo::astro::dynamics::cr3bp::Cr3bpModel;
use relmo::astro::floquet::monodromy;
use relmo::astro::integrate::Options;
use relmo::astro::modes::floquet::{FloquetModes, FloquetOptions};
use relmo::astro::periodic::corrector::{correct, Constraint, CorrectorOptions, Unknowns};
use relmo::astro::periodic::families::{Branch, Family, FamilyOptions};
use relmo::astro::periodic::PeriodicOrbit;
use relmo::astro::Vec6;
use std::hint::black_box;

/// The stable northern L2 halo of the B&S examples at exactly 9.504 d, at apolune.
const HALO_X0: [f64; 6] = [1.070065584137696, 0.0, 0.201560570477268, 0.0, -0.186035812031924, 0.0];
const HALO_T: f64 = 2.188611244561926;

fn periodic(c: &mut Criterion) {
    let em = Cr3bpModel::by_name("earth-moon").expect("known system");
    let x0 = Vec6::from_row_slice(&HALO_X0);
    let orbit = PeriodicOrbit::correct_guess(em, &x0, HALO_T, &CorrectorOptions::default())
        .expect("the halo corrects");
    c.bench_function("monodromy: L2 halo, one period, 42 states, 1e-12", |b| {
        b.iter(|| monodromy(black_box(&orbit), &Options::default()).expect("propagates"))
    });
    // The catalogue-style guess of DESIGN.md (5 digits), corrected at fixed period.
    let guess = Unknowns::new(1.0701, 0.2016, -0.18604, 0.5 * 2.1886);
    c.bench_function("fixed-period halo correction from a 5-digit guess", |b| {
        b.iter(|| {
            correct(
                &em.dynamics,
                black_box(guess),
                false,
                &Constraint::Period(2.1886),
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
    let mut group = c.benchmark_group("family");
    group.sample_size(10);
    group.bench_function("L2 northern halo family (bifurcation to NRHO, ~210 members)", |b| {
        b.iter(|| {
            Family::halo(em, 2, Branch::North, &FamilyOptions::default(), |_, _| {})
                .expect("builds")
        })
    });
    group.finish();
}

criterion_group!(benches, periodic);
criterion_main!(benches);
