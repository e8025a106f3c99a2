//! Keplerian mode benchmarks on the B&S Table 1 chief. Run with `cargo bench --bench modes`.
//! Goal: modes + Eq. 26 normalisation for a new chief under 1 ms (a scipy version: 0.13 s).

#[path = "../tests/common/mod.rs"]
mod common;

use criterion::{criterion_group, criterion_main, Criterion};
use relmo::astro::constants::EARTH;
use relmo::astro::dynamics::twobody::TwoBody;
use relmo::astro::elements::oe_diff::deputy_lvlh_at_epoch;
use relmo::astro::modes::kepler::SphericalModes;
use relmo::astro::modes::{FundamentalSolutions, Normalized};
use std::hint::black_box;

fn modes(c: &mut Criterion) {
    let chief = common::table1_chief();
    c.bench_function("spherical modes + Eq. 26 normalisation (new chief)", |b| {
        b.iter(|| {
            Normalized::new(SphericalModes::new(black_box(&chief), EARTH.mu, 0.0).unwrap()).unwrap()
        })
    });
    let m = Normalized::new(SphericalModes::new(&chief, EARTH.mu, 0.0).unwrap()).unwrap();
    let x0 =
        deputy_lvlh_at_epoch(&TwoBody::new(EARTH.mu), &chief, &common::table1_delta()).unwrap();
    c.bench_function("modal constants of one state (epoch)", |b| {
        b.iter(|| m.constants(black_box(&x0), 0.0).unwrap())
    });
    c.bench_function("modal constants of one state (t = T/3, LU solve)", |b| {
        b.iter(|| m.constants(black_box(&x0), m.period() / 3.0).unwrap())
    });
    let times: Vec<f64> = (0..1000).map(|k| m.period() * k as f64 / 1000.0).collect();
    c.bench_function("Psi(t) at 1000 times", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for t in &times {
                acc += m.psi(black_box(*t)).unwrap()[(0, 0)];
            }
            acc
        })
    });
}

criterion_group!(benches, modes);
criterion_main!(benches);
