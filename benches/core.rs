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

/// `n` steps of 1 ms of the serpentine (steer 0.1 sin(0.4 t), ratio 20, 20 m/s, fill 0.6, T3)
/// through the articulated model (tractor tank-semitrailer, section 8), setting the steer and
/// reading the outputs each step as the single unit's `core` row does.
fn articulated_serpentine(n: usize) -> (f64, u64) {
    use tanker_slosh::articulated::{ArticulatedConfig, Inputs as AInputs, Model as AModel};
    let cfg = ArticulatedConfig {
        steering_ratio: 20.0,
        ..ArticulatedConfig::default()
    };
    let mut m = AModel::with_inputs(
        cfg,
        AInputs {
            fills: [0.6; 4],
            ..AInputs::default()
        },
    )
    .unwrap();
    let mut u = m.inputs();
    let mut evals = 0;
    let mut roll = 0.0;
    for k in 0..n {
        u.steer = serpentine::steer_at(k as f64 * STEP);
        m.set_inputs(u).unwrap();
        evals += m.step(STEP).unwrap().evaluations as u64;
        roll = black_box(m.outputs()).roll_angle;
    }
    (roll, evals)
}

/// The articulated step against the single unit's, 1 ms steps, the same serpentine over 60 s; the
/// two rows alternate sample by sample within one group so that load on the machine hits both.
fn articulated_vs_single(c: &mut Criterion) {
    let n = 60_000;
    let (_, e) = articulated_serpentine(n);
    let (_, e1, _) = serpentine::core(config(None), Reads::Outputs, STEP, n);
    eprintln!("work per 60 s: articulated {e} right-hand sides, single unit {e1}");
    let mut g = c.benchmark_group("serpentine_60s_1ms");
    g.sample_size(10);
    g.bench_function("single_unit", |b| {
        b.iter(|| black_box(serpentine::core(config(None), Reads::Outputs, STEP, n)))
    });
    g.bench_function("tractor_semitrailer", |b| {
        b.iter(|| black_box(articulated_serpentine(n)))
    });
    g.finish();
}

criterion_group!(benches, rhs, serpentine_core);
criterion_group!(articulated, articulated_vs_single);
criterion_main!(benches, articulated);
