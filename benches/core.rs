//! Numerical-core benchmarks: the 42-state variational right-hand side and one orbit with its
//! STM, two-body (B&S Table 1 chief) and CR3BP (the stable L2 halo). Run with
//! `cargo bench --bench core`.

#[path = "../tests/common/mod.rs"]
mod common;

use criterion::{criterion_group, criterion_main, Criterion};
use relmo::astro::constants::EARTH_MOON;
use relmo::astro::dynamics::cr3bp::Cr3bp;
use relmo::astro::dynamics::twobody::TwoBody;
use relmo::astro::dynamics::Dynamics;
use relmo::astro::integrate::{propagate_stm, propagate_stm_ends, Options};
use relmo::astro::{Mat6, Vec6};
use std::hint::black_box;

/// The 42-state variational right-hand side, as the integrator evaluates it.
fn stm_rhs<D: Dynamics>(model: &D, x: &Vec6, phi: &Mat6) -> (Vec6, Mat6) {
    (model.derivative(0.0, x), model.jacobian(0.0, x) * phi)
}

fn rhs(c: &mut Criterion) {
    let two = TwoBody::earth();
    let x = common::table1_chief().to_state(two.mu);
    let phi = Mat6::identity();
    c.bench_function("rhs two-body + STM (42 states)", |b| {
        b.iter(|| stm_rhs(black_box(&two), black_box(&x), black_box(&phi)))
    });
    let em = Cr3bp { mu: EARTH_MOON.mu };
    let (x, _) = common::stable_l2_halo();
    c.bench_function("rhs CR3BP + STM (42 states)", |b| {
        b.iter(|| stm_rhs(black_box(&em), black_box(&x), black_box(&phi)))
    });
}

fn orbits(c: &mut Criterion) {
    let two = TwoBody::earth();
    let el = common::table1_chief();
    let (x0, period) = (el.to_state(two.mu), el.period(two.mu));
    let opts = Options::default();
    c.bench_function("one Keplerian orbit with STM, 1e-12", |b| {
        b.iter(|| propagate_stm(&two, 0.0, black_box(x0), period, &opts).unwrap())
    });
    let em = Cr3bp { mu: EARTH_MOON.mu };
    let (x0, period) = common::stable_l2_halo();
    let st = propagate_stm(&em, 0.0, x0, period, &opts).unwrap().solution.stats();
    let steps = st.n_accepted + st.n_rejected;
    println!(
        "CR3BP L2 halo period with STM: {} accepted + {} rejected steps, {} RHS evaluations \
         ({:.2} per step; 12 stages + 3 dense-output stages per accepted step)",
        st.n_accepted,
        st.n_rejected,
        st.n_eval,
        st.n_eval as f64 / steps as f64
    );
    c.bench_function("one CR3BP L2 halo period with STM, 1e-12", |b| {
        b.iter(|| propagate_stm(&em, 0.0, black_box(x0), period, &opts).unwrap())
    });
    c.bench_function("one CR3BP L2 halo period with STM, 1e-12, end states only", |b| {
        b.iter(|| propagate_stm_ends(&em, 0.0, black_box(x0), period, &opts).unwrap())
    });
}

criterion_group!(benches, rhs, orbits);
criterion_main!(benches);
