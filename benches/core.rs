//! Numerical-core benchmarks (issue: numerical core). Run with `cargo bench --bench core`.

use criterion::{criterion_group, criterion_main, Criterion};
use relmo::astro::dynamics::cr3bp::Cr3bp;
use relmo::astro::dynamics::twobody::TwoBody;
use relmo::astro::dynamics::Dynamics;
use relmo::astro::integrate::{pack_stm, propagate_stm, Options};
use relmo::astro::kepler::Elements;
use relmo::astro::{Mat6, Vec6};
use std::hint::black_box;

/// The stable northern L2 halo of the B&S examples (T = 9.504 d), at apolune.
const HALO_X0: [f64; 6] = [1.070065584137696, 0.0, 0.201560570477268, 0.0, -0.186035812031924, 0.0];
const HALO_T: f64 = 2.188611244561926;
const EM_MU: f64 = 0.012150585609624;

/// The Table 1 chief of B&S: a 8600 km, e 0.2, i 25 deg, argp 270.001 deg, f 90 deg.
fn table1_chief() -> Elements {
    Elements::new(8600.0, 0.2, 25f64.to_radians(), 0.0, 270.001f64.to_radians(), 90f64.to_radians())
        .expect("valid elements")
}

/// The 42-state variational right-hand side, as the integrator evaluates it.
fn stm_rhs<D: Dynamics>(model: &D, x: &Vec6, phi: &Mat6) -> (Vec6, Mat6) {
    (model.derivative(0.0, x), model.jacobian(0.0, x) * phi)
}

fn rhs(c: &mut Criterion) {
    let two = TwoBody::earth();
    let x = table1_chief().to_state(two.mu);
    let phi = Mat6::identity();
    c.bench_function("rhs two-body + STM (42 states)", |b| {
        b.iter(|| stm_rhs(black_box(&two), black_box(&x), black_box(&phi)))
    });
    let em = Cr3bp { mu: EM_MU };
    let x = Vec6::from_row_slice(&HALO_X0);
    c.bench_function("rhs CR3BP + STM (42 states)", |b| {
        b.iter(|| stm_rhs(black_box(&em), black_box(&x), black_box(&phi)))
    });
    let _ = pack_stm(&x, &phi);
}

fn orbits(c: &mut Criterion) {
    let two = TwoBody::earth();
    let el = table1_chief();
    let (x0, period) = (el.to_state(two.mu), el.period(two.mu));
    let opts = Options::default();
    c.bench_function("one Keplerian orbit with STM, 1e-12", |b| {
        b.iter(|| propagate_stm(&two, 0.0, black_box(x0), period, &opts).unwrap())
    });
    let em = Cr3bp { mu: EM_MU };
    let x0 = Vec6::from_row_slice(&HALO_X0);
    c.bench_function("one CR3BP L2 halo period with STM, 1e-12", |b| {
        b.iter(|| propagate_stm(&em, 0.0, black_box(x0), HALO_T, &opts).unwrap())
    });
}

fn figure(c: &mut Criterion) {
    use relmo::plot::{render_svg, Figure2d, Series};
    let pts: Vec<[f64; 2]> = (0..20_000)
        .map(|i| {
            let t = i as f64 * 1e-3;
            [t.cos() * (1.0 + 0.1 * t), t.sin()]
        })
        .collect();
    let fig = Figure2d::new("20k").series(Series::new(pts.clone())).series(Series::new(pts));
    c.bench_function("render a 2 x 20k-point SVG figure", |b| {
        b.iter(|| render_svg(black_box(&fig)))
    });
}

criterion_group!(benches, rhs, orbits, figure);
criterion_main!(benches);
