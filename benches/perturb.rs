//! Osculating modal constants under J2 (B&S Eq. 29-33, Table 1 chief and deputy). Run with
//! `cargo bench --bench perturb`.
//! Goal: J2 c(t) over 3 orbits with 1500 outputs under 10 ms (a scipy version: ~0.8 s).

#[path = "../tests/common/mod.rs"]
mod common;

use criterion::{criterion_group, criterion_main, Criterion};
use relmo::astro::constants::EARTH;
use relmo::astro::dynamics::j2::J2Gravity;
use relmo::astro::elements::oe_diff::deputy_lvlh_at_epoch;
use relmo::astro::integrate::Options;
use relmo::astro::kepler::Elements;
use relmo::astro::modes::kepler::SphericalModes;
use relmo::astro::modes::osculating::history::{history, HistorySpec};
use relmo::astro::modes::osculating::Model;
use relmo::astro::modes::{FundamentalSolutions, Normalized};
use relmo::astro::Result;
use std::hint::black_box;

fn modes_about(el: &Elements, t0: f64) -> Result<Box<dyn FundamentalSolutions>> {
    Ok(Box::new(Normalized::new(SphericalModes::new(el, EARTH.mu, t0)?)?))
}

fn perturb(c: &mut Criterion) {
    let chief = common::table1_chief();
    let g = J2Gravity::earth();
    let x0 = deputy_lvlh_at_epoch(&g, &chief, &common::table1_delta()).expect("deputy");
    let period = chief.period(EARTH.mu);
    let mut group = c.benchmark_group("J2 c(t), 3 orbits, 1500 outputs");
    group.sample_size(20);
    for (model, tol) in [
        (Model::Linear, 1e-12),
        (Model::Linear, 1e-10),
        (Model::Stm, 1e-12),
        (Model::Nonlinear, 1e-12),
        (Model::FirstOrder, 1e-12),
        (Model::Truth, 1e-13),
    ] {
        let spec = HistorySpec {
            model,
            t_end: 3.0 * period,
            points: 1500,
            reinit: vec![],
            opts: Options::with_tol(tol, tol),
        };
        group.bench_function(
            format!("{} (tol {tol:e}; includes modes + Eq. 26)", model.name()),
            |b| {
                b.iter(|| {
                    history(&g, black_box(&chief), 0.0, &x0, &modes_about, &spec).expect("history")
                })
            },
        );
    }
    group.finish();
}

criterion_group!(benches, perturb);
criterion_main!(benches);
