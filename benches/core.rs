//! Numerical-core benchmarks: the 42-state variational right-hand side and one orbit with its
//! STM, two-body (B&S Table 1 chief) and CR3BP (the stable L2 halo). Run with
//! `cargo bench --bench core`.
//!
//! The integrator against its right-hand side (issue 17), measured 2026-12-15 17:10 UTC on
//! the 2-core machine, quiet (load average 1.7): one period of the L2 halo with STM at 1e-12
//! takes 108 accepted + 6 rejected steps and 1688 RHS evaluations, 14.8 per step (DOP853:
//! 11 new stages and the FSAL derivative per step, the 3 dense-output stages per accepted
//! step, 11 per rejected one). One RHS evaluation (CR3BP with STM) costs 0.121 us (0.073 us
//! two-body), so steps x 12 RHS = 114 x 12 x 0.121 us = 0.166 ms. The integration with the
//! end states only (`propagate_stm_ends`, what the corrector's Newton iterations use) costs
//! 0.191 ms (1.15x, within the 1.5x asked); with dense output 0.271 ms (1.63x): its 3 dense
//! stages a step are 3/12 more RHS (1.25x), and the dense coefficients (4 rows of 12 terms
//! over 42 components a step, stored) the rest. The RHS is A Phi without A's zero blocks
//! (`integrate::second_order_jacobian_times`, bit for bit the full product, signed zeros
//! included); with the full 6x6 product it was 0.28 us under a load of 10.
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
