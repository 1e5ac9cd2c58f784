//! Speed of the studies' building blocks: the quasi-static threshold table (3 methods x 5 tanks x
//! 11 fills, default semitrailer, exact centroid) and one modal solve at the default mesh.

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use tanker_slosh::modal::{ellipse_modes, ModalOptions};
use tanker_slosh::quasi_static::{threshold_table, SemitrailerParams};
use tanker_slosh::{CentroidMethod, TankPreset};

fn qs_table(c: &mut Criterion) {
    let v = SemitrailerParams::default();
    let mut g = c.benchmark_group("quasi_static");
    g.sample_size(20);
    g.bench_function("threshold_table", |b| {
        b.iter(|| black_box(threshold_table(black_box(&v), CentroidMethod::Exact).unwrap()))
    });
    g.finish();
}

fn modal(c: &mut Criterion) {
    let s = TankPreset::T3.section();
    let o = ModalOptions::default();
    let mut g = c.benchmark_group("modal");
    g.sample_size(20);
    // Fill height fraction 0.6 of the T3 ellipse.
    g.bench_function("ellipse_default_mesh", |b| {
        b.iter(|| black_box(ellipse_modes(s.a, s.b, black_box(0.6), &o).unwrap().omega[0]))
    });
    g.finish();
}

criterion_group!(benches, qs_table, modal);
criterion_main!(benches);
