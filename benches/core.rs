//! Speed of the model core: one right-hand side (vehicle mode, with the structured 4x4 solve) and
//! a 600 s serpentine at 1 ms steps through the core directly: `core` does what the FMU's
//! master loop does (set the steer, step, read roll angle and load-transfer ratio), so that its
//! ratio to `serpentine_600s_1ms/fmi` is the FMI layer's overhead; `core_checked` also evaluates
//! the outputs right after setting the steer, as fmi2SetReal does to refuse inputs that would make
//! an output non-finite, so that its ratio to `fmi` is the cost of the FMI calls alone;
//! `state_only/<method>` only steps, for each integrator. Before measuring, the work per simulated second (right-hand-side
//! evaluations, internal steps) of each integrator is printed.

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use tanker_slosh::integrate::Method;
use tanker_slosh::vehicle::State;
use tanker_slosh::{Inputs, Model, ModelConfig};

mod serpentine;
use serpentine::{config, Reads, SECONDS, STEP};

fn rhs(c: &mut Criterion) {
    let m = Model::with_inputs(
        ModelConfig::default(),
        Inputs {
            steer: 0.05,
            fill: 0.6,
            ..Inputs::default()
        },
    )
    .unwrap();
    let x = State::from([0.01, 0.1, 0.05, 0.01, -0.2, 0.1]);
    c.bench_function("rhs_vehicle", |b| {
        b.iter(|| black_box(m.rhs(black_box(&x))))
    });
}

/// The 600 s serpentine at `step` through the core.
fn serpentine_600s(cfg: ModelConfig, reads: Reads, step: f64) -> (f64, u64, u64) {
    serpentine::core(cfg, reads, step, (SECONDS / step).round() as usize)
}

fn serpentine_core(c: &mut Criterion) {
    let d = ModelConfig::default().solver;
    eprintln!(
        "default solver: {} tolerance {:e} max_step {} s",
        d.method.name(),
        d.tolerance,
        d.max_step
    );
    for step in [1e-3, 2e-3, 5e-3, 1e-2, 1e-1] {
        for method in Method::ALL {
            let (roll, evals, steps) = serpentine_600s(config(Some(method)), Reads::Nothing, step);
            eprintln!(
                "work {}: {:.0} right-hand sides and {:.0} internal steps per simulated second at {step} s communication steps (final roll {roll:.9e})",
                method.name(),
                evals as f64 / SECONDS,
                steps as f64 / SECONDS,
            );
        }
    }
    let mut g = c.benchmark_group("serpentine_600s_1ms");
    g.sample_size(10);
    g.bench_function("core", |b| {
        b.iter(|| black_box(serpentine_600s(config(None), Reads::Outputs, STEP)))
    });
    g.bench_function("core_checked", |b| {
        b.iter(|| black_box(serpentine_600s(config(None), Reads::CheckedOutputs, STEP)))
    });
    for method in Method::ALL {
        g.bench_function(format!("state_only_{}", method.name()), |b| {
            b.iter(|| black_box(serpentine_600s(config(Some(method)), Reads::Nothing, STEP)))
        });
    }
    g.finish();
}

criterion_group!(benches, rhs, serpentine_core);
criterion_main!(benches);
