//! Speed of the model core: one right-hand side (vehicle mode, with the structured 4x4 solve), the
//! same through Model Exchange's fmi2SetContinuousStates + fmi2GetDerivatives (`me_derivatives`), and
//! a 600 s serpentine at 1 ms steps through the core directly: `core` does what the FMU's
//! master loop does (set the steer, step, read roll angle and load-transfer ratio), so that its
//! ratio to `serpentine_600s_1ms/fmi` is the FMI layer's overhead (the core's `set_inputs` refuses
//! a steer that would make an output non-finite, as fmi2SetReal does, with the same check);
//! `state_only/<method>` only steps, for each integrator. Before measuring, the work per simulated second (right-hand-side
//! evaluations, internal steps) of each integrator is printed.

use criterion::{criterion_group, criterion_main, Criterion};
use std::ffi::CString;
use std::hint::black_box;
use std::time::Instant;
use tanker_slosh::fmi2::api::*;
use tanker_slosh::fmi2::structure::N_STATES;
use tanker_slosh::fmi2::types::*;
use tanker_slosh::fmi2::variables::by_name;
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

/// Model Exchange's fmi2SetContinuousStates + fmi2GetDerivatives against one core right-hand side
/// at the same states (two states alternating, so that neither side can reuse a result), and the
/// exact directional derivative (one Dual evaluation). Before criterion's rows, an interleaved
/// timing (blocks of each, alternating, median of the block ratios) prints the ratio, which a
/// machine loaded by other jobs distorts less than two separate rows.
fn me_derivatives(c: &mut Criterion) {
    let m = Model::with_inputs(
        ModelConfig::default(),
        Inputs {
            steer: 0.05,
            fill: 0.6,
            ..Inputs::default()
        },
    )
    .unwrap();
    let xs = [
        [0.01, 0.1, 0.05, 0.01, -0.2, 0.1],
        [0.011, 0.1, 0.049, 0.012, -0.19, 0.1],
    ];
    let states = xs.map(State::from);
    // The host's 24 continuous states: the single unit's six, then the tractor-semitrailer's (0).
    let xs = xs.map(|x| {
        let mut v = [0.0; N_STATES];
        v[..6].copy_from_slice(&x);
        v
    });
    let me = MeInstance::new();
    let mut d = [0.0; N_STATES];
    let mut k = 0usize;
    let mut core_call = || {
        k ^= 1;
        black_box(m.rhs(black_box(&states[k])))
    };
    let mut j = 0usize;
    let mut me_call = || {
        j ^= 1;
        unsafe {
            fmi2SetContinuousStates(me.c, xs[j].as_ptr(), N_STATES);
            fmi2GetDerivatives(me.c, d.as_mut_ptr(), N_STATES);
        }
        black_box(d[1])
    };
    let mut i = 0usize;
    let mut set_call = || {
        i ^= 1;
        unsafe { black_box(fmi2SetContinuousStates(me.c, xs[i].as_ptr(), N_STATES)) }
    };
    let mut ratios = Vec::new();
    let mut get_ratios = Vec::new();
    let mut per = (Vec::new(), Vec::new(), Vec::new());
    for _ in 0..200 {
        let t0 = Instant::now();
        for _ in 0..2000 {
            core_call();
        }
        let t1 = Instant::now();
        for _ in 0..2000 {
            me_call();
        }
        let t2 = Instant::now();
        for _ in 0..2000 {
            set_call();
        }
        let t3 = Instant::now();
        let (a, b, e) = (
            (t1 - t0).as_secs_f64(),
            (t2 - t1).as_secs_f64(),
            (t3 - t2).as_secs_f64(),
        );
        ratios.push(b / a);
        get_ratios.push((b - e) / a);
        per.0.push(a / 2000.0);
        per.1.push(b / 2000.0);
        per.2.push(e / 2000.0);
    }
    let median = |v: &mut Vec<f64>| {
        v.sort_by(|a, b| a.partial_cmp(b).unwrap());
        v[v.len() / 2]
    };
    eprintln!(
        "interleaved (200 blocks of 2000 calls each): core rhs {:.1} ns, fmi2SetContinuousStates + fmi2GetDerivatives {:.1} ns \
         (median ratio {:.3}), fmi2SetContinuousStates alone {:.1} ns, so fmi2GetDerivatives {:.3} core right-hand sides (median)",
        median(&mut per.0) * 1e9,
        median(&mut per.1) * 1e9,
        median(&mut ratios),
        median(&mut per.2) * 1e9,
        median(&mut get_ratios)
    );
    let mut g = c.benchmark_group("me_derivatives");
    g.bench_function("core_rhs", |b| b.iter(&mut core_call));
    g.bench_function("fmi2_set_states_get_derivatives", |b| b.iter(&mut me_call));
    let dx = State::from([0.0, 1.0, 0.0, 0.0, 0.0, 0.0]);
    g.bench_function("directional_derivative_dual", |b| {
        b.iter(|| black_box(m.directional_derivative(black_box(&states[0]), &dx, 0.0, 0.0)))
    });
    g.finish();
}

/// A Model Exchange instance in continuous-time mode (steer 0.05, fill 0.6), freed on drop.
struct MeInstance {
    c: Fmi2Component,
    _cb: Box<Fmi2CallbackFunctions>,
}

impl MeInstance {
    fn new() -> Self {
        let cb = Box::new(Fmi2CallbackFunctions {
            logger: None,
            allocate_memory: None,
            free_memory: None,
            step_finished: None,
            component_environment: std::ptr::null_mut(),
        });
        let guid = CString::new(tanker_slosh::fmi2::guid()).unwrap();
        let vr = |n: &str| by_name(n).unwrap().vr;
        unsafe {
            let c = fmi2Instantiate(
                c"bench".as_ptr(),
                FMI2_MODEL_EXCHANGE,
                guid.as_ptr(),
                c"file:///tmp".as_ptr(),
                &*cb,
                0,
                0,
            );
            assert!(!c.is_null());
            fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0);
            for (n, v) in [("steer", 0.05), ("fill", 0.6)] {
                assert_eq!(fmi2SetReal(c, &vr(n), 1, &v), Fmi2Status::Ok);
            }
            fmi2EnterInitializationMode(c);
            fmi2ExitInitializationMode(c);
            let mut ev = Fmi2EventInfo {
                new_discrete_states_needed: 0,
                terminate_simulation: 0,
                nominals_of_continuous_states_changed: 0,
                values_of_continuous_states_changed: 0,
                next_event_time_defined: 0,
                next_event_time: 0.0,
            };
            fmi2NewDiscreteStates(c, &mut ev);
            assert_eq!(fmi2EnterContinuousTimeMode(c), Fmi2Status::Ok);
            MeInstance { c, _cb: cb }
        }
    }
}

impl Drop for MeInstance {
    fn drop(&mut self) {
        unsafe { fmi2FreeInstance(self.c) };
    }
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
    for method in Method::ALL {
        g.bench_function(format!("state_only_{}", method.name()), |b| {
            b.iter(|| black_box(serpentine_600s(config(Some(method)), Reads::Nothing, STEP)))
        });
    }
    g.finish();
}

/// The articulated step against the single unit's, 1 ms steps, the same serpentine over 60 s; the
/// two rows alternate sample by sample within one group so that load on the machine hits both.
fn articulated_vs_single(c: &mut Criterion) {
    let n = 60_000;
    let (_, e) = serpentine::articulated(n);
    let (_, e1, _) = serpentine::core(config(None), Reads::Outputs, STEP, n);
    eprintln!("work per 60 s: articulated {e} right-hand sides, single unit {e1}");
    let mut g = c.benchmark_group("serpentine_60s_1ms");
    g.sample_size(10);
    g.bench_function("single_unit", |b| {
        b.iter(|| black_box(serpentine::core(config(None), Reads::Outputs, STEP, n)))
    });
    g.bench_function("tractor_semitrailer", |b| {
        b.iter(|| black_box(serpentine::articulated(n)))
    });
    g.finish();
}

criterion_group!(benches, rhs, me_derivatives, serpentine_core);
criterion_group!(articulated, articulated_vs_single);
criterion_main!(benches, articulated);
