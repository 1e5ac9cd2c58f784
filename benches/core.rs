//! Speed of the model core: one right-hand side (vehicle mode, with the structured 4x4 solve) and
//! a 600 s serpentine at 1 ms steps through the core directly: `default` does what the FMU's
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

const SECONDS: f64 = 600.0;
const STEP: f64 = 1e-3;

fn steer_at(t: f64) -> f64 {
    0.1 * (0.4 * t).sin()
}

fn config(method: Option<Method>) -> ModelConfig {
    let mut cfg = ModelConfig { steering_ratio: 20.0, ..ModelConfig::default() };
    if let Some(m) = method {
        cfg.solver.method = m;
    }
    cfg
}

fn rhs(c: &mut Criterion) {
    let m = Model::with_inputs(ModelConfig::default(), Inputs { steer: 0.05, fill: 0.6, ..Inputs::default() }).unwrap();
    let x = State::from([0.01, 0.1, 0.05, 0.01, -0.2, 0.1]);
    c.bench_function("rhs_vehicle", |b| b.iter(|| black_box(m.rhs(black_box(&x)))));
}

/// The serpentine through the core; with `outputs`, reads the outputs each step as the FMU does.
fn serpentine(cfg: ModelConfig, outputs: bool) -> (f64, u64, u64) {
    serpentine_at(cfg, outputs, STEP)
}

/// The serpentine through the core doing what the FMU does: after setting the steer, the outputs
/// at the new input are evaluated and checked (the step reuses that evaluation's first stage).
fn serpentine_checked(cfg: ModelConfig) -> f64 {
    let mut m = Model::with_inputs(cfg, Inputs { fill: 0.6, ..Inputs::default() }).unwrap();
    let mut u = m.inputs();
    let n = (SECONDS / STEP).round() as usize;
    for k in 0..n {
        u.steer = steer_at(k as f64 * STEP);
        m.set_inputs(u).unwrap();
        m.prime();
        assert!(m.outputs().first_non_finite().is_none());
        m.step(STEP).unwrap();
        let o = m.outputs();
        black_box((o.roll_angle, o.load_transfer_ratio));
    }
    m.state()[2]
}

fn serpentine_at(cfg: ModelConfig, outputs: bool, step: f64) -> (f64, u64, u64) {
    let mut m = Model::with_inputs(cfg, Inputs { fill: 0.6, ..Inputs::default() }).unwrap();
    let mut u = m.inputs();
    let (mut evals, mut steps) = (0u64, 0u64);
    let n = (SECONDS / step).round() as usize;
    for k in 0..n {
        u.steer = steer_at(k as f64 * step);
        m.set_inputs(u).unwrap();
        let s = m.step(step).unwrap();
        evals += s.evaluations as u64;
        steps += (s.accepted + s.rejected) as u64;
        if outputs {
            let o = m.outputs();
            black_box((o.roll_angle, o.load_transfer_ratio));
        }
    }
    (m.state()[2], evals, steps)
}

fn serpentine_core(c: &mut Criterion) {
    let d = ModelConfig::default().solver;
    eprintln!("default solver: {} tolerance {:e} max_step {} s", d.method.name(), d.tolerance, d.max_step);
    for step in [1e-3, 2e-3, 5e-3, 1e-2, 1e-1] {
        for method in Method::ALL {
            let (roll, evals, steps) = serpentine_at(config(Some(method)), false, step);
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
    g.bench_function("core", |b| b.iter(|| black_box(serpentine(config(None), true))));
    g.bench_function("core_checked", |b| b.iter(|| black_box(serpentine_checked(config(None)))));
    for method in Method::ALL {
        g.bench_function(format!("state_only_{}", method.name()), |b| {
            b.iter(|| black_box(serpentine(config(Some(method)), false)))
        });
    }
    g.finish();
}

criterion_group!(benches, rhs, serpentine_core);
criterion_main!(benches);
