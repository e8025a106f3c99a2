//! Keplerian mode benchmarks on the B&S Table 1 chief. Run with `cargo bench --bench modes`.
//! Goal: modes + Eq. 26 normalisation for a new chief under 1 ms (a scipy version: 0.13 s);
//! the default (ROE) modes + constants of one chief under 0.1 ms, and the nonlinear relative
//! motion of one LEO orbit with J2 (`propagate`) under 1 ms (issue 13).

#[path = "../tests/common/mod.rs"]
mod common;

use criterion::{criterion_group, criterion_main, Criterion};
use relmo::astro::constants::EARTH;
use relmo::astro::dynamics::twobody::TwoBody;
use relmo::astro::elements::oe_diff::deputy_lvlh_at_epoch;
use relmo::astro::kepler::chief::KeplerChief;
use relmo::astro::modes::conditioning::Conditioning;
use relmo::astro::modes::kepler::SphericalModes;
use relmo::astro::modes::roe::RoeModes;
use relmo::astro::modes::{FundamentalSolutions, Normalized};
use relmo::astro::Vec6;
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

fn default_modes(c: &mut Criterion) {
    let chief = common::table1_chief();
    let x0 =
        deputy_lvlh_at_epoch(&TwoBody::new(EARTH.mu), &chief, &common::table1_delta()).unwrap();
    c.bench_function("ROE modes + Eq. 26 + constants (new chief)", |b| {
        b.iter(|| {
            let m = RoeModes::new(black_box(&chief), EARTH.mu, 0.0).unwrap().normalized().unwrap();
            m.constants(black_box(&x0), 0.0).unwrap()
        })
    });
    let m = RoeModes::new(&chief, EARTH.mu, 0.0).unwrap().normalized().unwrap();
    c.bench_function("conditioning figures of the ROE modes (cond, cancellation)", |b| {
        b.iter(|| Conditioning::of(black_box(&m)).unwrap())
    });
}

fn propagate(c: &mut Criterion) {
    let el = common::elements(6878.0, 0.001, 97.4, 0.0, 0.0, 0.0);
    let chief = KeplerChief::of_body(&el, EARTH, true).unwrap();
    let x0 = Vec6::new(-0.5, 0.0, 0.0, 0.0, 1.1e-3, 5.5e-4);
    let t = chief.period();
    c.bench_function("propagate one LEO orbit with J2 (states + STM, 2 samples)", |b| {
        b.iter(|| chief.relative_motion(black_box(&x0), 0.0, t, 2).unwrap())
    });
}

criterion_group!(benches, modes, default_modes, propagate);
criterion_main!(benches);
