//! SVG rendering benchmark. Run with `cargo bench --bench render`.
//! Two 20k-point series are thinned to what the pixels show and written as SVG text.

use criterion::{criterion_group, criterion_main, Criterion};
use relmo::plot::{render_svg, Figure2d, Series};
use std::hint::black_box;

fn figure(c: &mut Criterion) {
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

criterion_group!(benches, figure);
criterion_main!(benches);
