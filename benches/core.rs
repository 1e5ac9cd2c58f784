//! Speed of the model core: one right-hand side (vehicle mode, with the structured 4x4 solve) and
//! a 600 s serpentine at 1 ms steps through the core directly.

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use tanker_slosh::integrate::Method;
use tanker_slosh::vehicle::State;
use tanker_slosh::{Inputs, Model, ModelConfig};

fn rhs(c: &mut Criterion) {
    let m = Model::with_inputs(ModelConfig::default(), Inputs { steer: 0.05, fill: 0.6, ..Inputs::default() }).unwrap();
    let x = State::from([0.01, 0.1, 0.05, 0.01, -0.2, 0.1]);
    c.bench_function("rhs_vehicle", |b| b.iter(|| black_box(m.evaluate(black_box(&x)).xdot)));
}

fn serpentine_core(c: &mut Criterion) {
    let mut g = c.benchmark_group("serpentine_600s_1ms_core");
    g.sample_size(10);
    for method in Method::ALL {
        let mut cfg = ModelConfig { steering_ratio: 20.0, ..ModelConfig::default() };
        cfg.solver.method = method;
        g.bench_function(method.name(), |b| {
            b.iter(|| {
                let mut m = Model::with_inputs(cfg, Inputs { fill: 0.6, ..Inputs::default() }).unwrap();
                let mut u = m.inputs();
                for k in 0..600_000 {
                    u.steer = 0.1 * (0.4 * (k as f64 * 1e-3)).sin();
                    m.set_inputs(u).unwrap();
                    m.step(1e-3).unwrap();
                }
                black_box(m.state()[2])
            })
        });
    }
    g.finish();
}

criterion_group!(benches, rhs, serpentine_core);
criterion_main!(benches);
