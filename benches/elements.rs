//! Geometric relative elements and single shooting (Elliott & Bosanac). Run with
//! `cargo bench --bench elements`. Goals: one shooting solve per example under 20 ms; the
//! two-revolution NRHO natural-motion run with 20001 element conversions under 50 ms.

#[path = "../tests/common/mod.rs"]
mod common;

use criterion::{criterion_group, criterion_main, Criterion};
use relmo::astro::control::shooting::{shoot, JacobianMethod};
use relmo::astro::elements::geometric::{ElementSet, GeometricElements, ModeChoice};
use relmo::astro::periodic::families::Selector;
use std::hint::black_box;

fn elements(c: &mut Criterion) {
    let em = common::earth_moon();
    let km = common::km;
    let (halos, dros) = (common::l2_south_halos(), common::dros());
    let nrho = halos.select(&Selector::Period(em.days_to_tu(6.1)), None).expect("NRHO");
    let halo = halos.select(&Selector::Period(em.days_to_tu(14.47)), None).expect("halo");
    let dro = dros.select(&Selector::Period(em.days_to_tu(4.77)), None).expect("DRO");

    // The element set itself: LVLH monodromy (rtol 1e-13), eigen-decomposition, normalisation.
    c.bench_function(
        "geometric element set of the NRHO (monodromy, eigenvector, Eq. 26-31)",
        |b| {
            b.iter(|| {
                GeometricElements::new(black_box(&nrho), ModeChoice::Default).expect("builds")
            })
        },
    );

    // Fig. 6-8: two revolutions of nonlinear natural motion, 20001 element conversions.
    let ge = GeometricElements::new(&nrho, ModeChoice::Default).expect("NRHO elements");
    let w0 = ElementSet { eps: km(10.0), ..Default::default() }.to_nonsingular();
    let t1 = 2.0 * ge.period();
    c.bench_function("NRHO natural motion, 2 revolutions, 20001 element conversions", |b| {
        b.iter(|| ge.natural_motion(black_box(&w0), 0.0, t1, 20001, false).expect("runs"))
    });

    // Example 1: halo reconfiguration 20 km -> 5 km, TOF 0.1 T.
    let ge1 = GeometricElements::new(&halo, ModeChoice::Default).expect("halo elements");
    let mut p1 = common::eb_example1(halo.period);
    c.bench_function("Example 1 shooting solve (forward differences)", |b| {
        b.iter(|| shoot(&ge1, black_box(&p1)).expect("converges"))
    });
    p1.jacobian = JacobianMethod::Stm;
    c.bench_function("Example 1 shooting solve (STM Jacobian)", |b| {
        b.iter(|| shoot(&ge1, black_box(&p1)).expect("converges"))
    });

    // Example 2: DRO deployment from the target to eps 30 km, TOF 0.5 T.
    let ge2 = GeometricElements::new(&dro, ModeChoice::InPlane).expect("DRO elements");
    let mut p2 = common::eb_example2(dro.period);
    c.bench_function("Example 2 shooting solve (forward differences)", |b| {
        b.iter(|| shoot(&ge2, black_box(&p2)).expect("converges"))
    });
    p2.jacobian = JacobianMethod::Stm;
    c.bench_function("Example 2 shooting solve (STM Jacobian)", |b| {
        b.iter(|| shoot(&ge2, black_box(&p2)).expect("converges"))
    });
}

criterion_group!(benches, elements);
criterion_main!(benches);
