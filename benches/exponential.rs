//! Cost of the tractor-semitrailer's exponential stepper's matrices (docs/model.md section 8.8):
//! `etdrk4/linear_part` (A from 48 right-hand sides), `etdrk4/new_1ms` (A and every ETDRK4 matrix
//! of a 1 ms step), and 1 ms steps through `articulated::Model` with the fills held
//! (`articulated_1ms/held_fill`: the matrices are built once) against a tank being drained
//! (`articulated_1ms/drained_tank`: set_fill with a new value before every step, so that every
//! step rebuilds the bodies and the matrices); `articulated_1ms/fill_change_only` is the set_fill
//! alone. One iteration is one step: its time against 1 ms is the multiple of real time.

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use tanker_slosh::articulated::exponential::{linear_part, Etdrk4};
use tanker_slosh::articulated::{ArticulatedConfig, Inputs, Model};

const STEP: f64 = 1e-3;

/// The default tractor-semitrailer (paper preset, T3, 20 m/s, fills 0.6) with a small steer.
fn model() -> Model {
    let inputs = Inputs {
        steer: 0.02,
        ..Inputs::default()
    };
    Model::with_inputs(ArticulatedConfig::default(), inputs).unwrap()
}

/// The fill of the i-th step of the drained tank: 0.6 down to 0.5 over 10,000 steps, and again.
fn drained(i: u64) -> f64 {
    0.6 - 0.1 * (i % 10_000) as f64 / 10_000.0
}

fn etdrk4(c: &mut Criterion) {
    let m = model();
    let mut g = c.benchmark_group("etdrk4");
    g.bench_function("linear_part", |b| {
        b.iter(|| black_box(linear_part(black_box(m.bodies()))))
    });
    g.bench_function("new_1ms", |b| {
        b.iter(|| black_box(Etdrk4::new(black_box(m.bodies()), STEP)))
    });
    g.finish();
}

fn steps(c: &mut Criterion) {
    let mut g = c.benchmark_group("articulated_1ms");
    let mut held = model();
    held.step(STEP).unwrap();
    g.bench_function("held_fill", |b| {
        b.iter(|| black_box(held.step(STEP).unwrap()))
    });
    let mut drain = model();
    let mut i = 0u64;
    g.bench_function("drained_tank", |b| {
        b.iter(|| {
            i += 1;
            drain.set_fill(0, drained(i)).unwrap();
            black_box(drain.step(STEP).unwrap())
        })
    });
    let mut fill = model();
    let mut j = 0u64;
    g.bench_function("fill_change_only", |b| {
        b.iter(|| {
            j += 1;
            black_box(fill.set_fill(0, drained(j))).unwrap()
        })
    });
    g.finish();
}

criterion_group!(benches, etdrk4, steps);
criterion_main!(benches);
