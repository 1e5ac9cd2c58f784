//! A fixed workload for instruction counts (not a criterion bench): `valgrind --tool=callgrind`
//! on this binary gives repeatable costs where wall-clock timing on a loaded machine does not.
//!
//!   steps <what> <n> [method]
//!     what = rhs | rhs_chain | reference | core | load | fmi_load | load_surge | articulated | fmi | fmi_held | fmi_articulated | instantiate
//!     n = evaluations, 1 ms steps or fmi2Instantiate + fmi2FreeInstance pairs
//!     method (core only) = auto | dopri5 | rk4 | bs3 (default auto)
//!
//! `rhs` evaluates independent right-hand sides (throughput), `rhs_chain` each at the previous
//! one's Euler step (latency, as in a Runge-Kutta step); `reference` is the serpentine's reference
//! solution for benches/c/reference_rk4.c (DOPRI5 at tolerance 1e-12, peak roll).
//! `articulated` runs the same serpentine through the tractor tank-semitrailer (docs/model.md
//! section 8); `load` the one-compartment load element (section 10) under the serpentine's motion
//! at the tank (`load_surge`: with longitudinal slosh, section 13, braking at 0.3 g). `core` and `fmi` run the first n steps of the benches' serpentine (steer set, step, roll angle
//! and load-transfer ratio read each step); `fmi_held` steps with the steer held; `fmi_articulated` is the `articulated` row through fmi2*. Each prints the
//! work done so that instructions per step or per evaluation follow from callgrind's total (minus
//! the cost of `<what> 0`, the setup).

use std::hint::black_box;

use tanker_slosh::fmi2::api::*;
use tanker_slosh::integrate::Method;
use tanker_slosh::vehicle::State;
use tanker_slosh::{Inputs, Model, ModelConfig};

mod serpentine;
use serpentine::{Fmu, Host, Reads, STEP};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    // `cargo bench` passes --bench; ignore flags.
    let args: Vec<&str> = args
        .iter()
        .skip(1)
        .filter(|a| !a.starts_with("--"))
        .map(|s| s.as_str())
        .collect();
    let what = args.first().copied().unwrap_or("fmi");
    let n: usize = args.get(1).map(|s| s.parse().expect("n")).unwrap_or(10_000);
    match what {
        "rhs" => {
            let m = rhs_model(ModelConfig::default());
            let mut x = State::from([0.01, 0.1, 0.05, 0.01, -0.2, 0.1]);
            let mut acc = 0.0;
            for i in 0..n {
                x[0] = 0.01 + 1e-9 * i as f64;
                acc += m.rhs(black_box(&x))[3];
            }
            println!("rhs x{n}: {acc}");
        }
        "rhs_chain" => {
            // Each evaluation at the previous one's Euler step: the latency of one right-hand side
            // with the calls chained, as in a Runge-Kutta step (benches/c/reference_rk4.c chain).
            let m = rhs_model(serpentine::config(None));
            let mut x = State::from([0.001, 0.01, 0.005, 0.001, -0.02, 0.01]);
            let t = std::time::Instant::now();
            for _ in 0..n {
                x += m.rhs(&x) * 1e-6;
            }
            println!(
                "rhs_chain x{n}: {:.1} ns per chained right-hand side, roll {}",
                t.elapsed().as_secs_f64() * 1e9 / n.max(1) as f64,
                x[2]
            );
        }
        "reference" => {
            // The project's reference solution of the serpentine for benches/c/reference_rk4.c:
            // the core with Dormand-Prince 5(4) at tolerance 1e-12, the steer sampled at the start
            // of each 1 ms step and held; peak |roll| over the 1 ms grid.
            let mut cfg = serpentine::config(Some(Method::Dopri5));
            cfg.solver.tolerance = 1e-12;
            let mut peak = 0.0f64;
            let (roll, _, _) = serpentine::core_with(cfg, Reads::Nothing, STEP, n, |m| {
                peak = peak.max(m.state()[2].abs())
            });
            println!("reference x{n}: peak roll {peak:.12e}, final roll {roll:.12e}");
        }
        "core" => {
            let method = args.get(2).map(|name| {
                *Method::ALL
                    .iter()
                    .find(|m| m.name() == *name)
                    .expect("method: auto | dopri5 | rk4 | bs3")
            });
            let (roll, evals, _) =
                serpentine::core(serpentine::config(method), Reads::Outputs, STEP, n);
            println!("core x{n}: {evals} evaluations, roll {roll}");
        }
        "load" => {
            let (force, evals) = serpentine::load_element(n);
            println!("load x{n}: {evals} evaluations, lateral force {force}");
        }
        "fmi_load" => {
            let force = serpentine::fmi_load_element(n);
            println!("fmi_load x{n}: lateral force {force}");
        }
        "load_surge" => {
            let (force, evals) = serpentine::load_element_surge(n);
            println!("load_surge x{n}: {evals} evaluations, lateral force {force}");
        }
        "articulated" => {
            let (roll, evals) = serpentine::articulated(n);
            println!("articulated x{n}: {evals} evaluations, roll {roll}");
        }
        "instantiate" => {
            let host = Host::new();
            let t = std::time::Instant::now();
            for _ in 0..n {
                unsafe {
                    let c = host.instantiate();
                    assert!(!c.is_null());
                    fmi2FreeInstance(black_box(c));
                }
            }
            println!(
                "instantiate x{n}: {:.2} us per fmi2Instantiate + fmi2FreeInstance",
                t.elapsed().as_secs_f64() * 1e6 / n.max(1) as f64
            );
        }
        "fmi" | "fmi_held" => {
            let roll = Fmu::ready().serpentine(n, what == "fmi_held");
            println!("{what} x{n}: roll {roll}");
        }
        "fmi_articulated" => {
            // The `articulated` row's serpentine through fmi2* (vehicle = tractor_semitrailer).
            let roll = Fmu::ready_vehicle(2).serpentine(n, false);
            println!("{what} x{n}: roll {roll}");
        }
        _ => panic!("what = rhs | rhs_chain | reference | core | load | fmi_load | load_surge | articulated | fmi | fmi_held | fmi_articulated | instantiate"),
    }
}

/// The model the right-hand-side benches evaluate: steer 0.05 rad, fill 0.6.
fn rhs_model(cfg: ModelConfig) -> Model {
    let inputs = Inputs {
        steer: 0.05,
        fill: 0.6,
        ..Inputs::default()
    };
    Model::with_inputs(cfg, inputs).unwrap()
}
