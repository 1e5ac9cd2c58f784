//! A fixed workload for instruction counts (not a criterion bench): `valgrind --tool=callgrind`
//! on this binary gives repeatable costs where wall-clock timing on a loaded machine does not.
//!
//!   steps <what> <n> [method]   what = rhs | core | fmi | fmi_held | instantiate; n = evaluations,
//!                               1 ms steps or fmi2Instantiate + fmi2FreeInstance pairs;
//!                               method (core only) = auto | dopri5 | rk4 | bs3 (default auto)
//!
//! `core` and `fmi` run the first n steps of the benches' serpentine (steer set, step, roll angle
//! and load-transfer ratio read each step); `fmi_held` steps with the steer held. Each prints the
//! work done so that instructions per step or per evaluation follow from callgrind's total (minus
//! the cost of `<what> 0`, the setup).

use std::ffi::CString;
use std::hint::black_box;
use std::ptr;

use tanker_slosh::fmi2::api::*;
use tanker_slosh::fmi2::types::*;
use tanker_slosh::fmi2::variables::by_name;
use tanker_slosh::integrate::Method;
use tanker_slosh::vehicle::State;
use tanker_slosh::{Inputs, Model, ModelConfig};

const STEP: f64 = 1e-3;

fn steer_at(t: f64) -> f64 {
    0.1 * (0.4 * t).sin()
}

/// What fmi2Instantiate needs from a host without a logger or allocator.
struct Host {
    cb: Fmi2CallbackFunctions,
    name: CString,
    guid: CString,
}

impl Host {
    fn new() -> Self {
        let cb = Fmi2CallbackFunctions {
            logger: None,
            allocate_memory: None,
            free_memory: None,
            step_finished: None,
            component_environment: ptr::null_mut(),
        };
        Host { cb, name: CString::new("steps").unwrap(), guid: CString::new(tanker_slosh::fmi2::guid()).unwrap() }
    }

    /// A Co-Simulation instance (NULL on failure); it must be freed before the host is dropped.
    unsafe fn instantiate(&self) -> Fmi2Component {
        let resources = c"file:///tmp/TankerSlosh/resources";
        fmi2Instantiate(self.name.as_ptr(), FMI2_CO_SIMULATION, self.guid.as_ptr(), resources.as_ptr(), &self.cb, 0, 0)
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    // `cargo bench` passes --bench; ignore flags.
    let args: Vec<&str> = args.iter().skip(1).filter(|a| !a.starts_with("--")).map(|s| s.as_str()).collect();
    let what = args.first().copied().unwrap_or("fmi");
    let n: usize = args.get(1).map(|s| s.parse().expect("n")).unwrap_or(10_000);
    match what {
        "rhs" => {
            let m = Model::with_inputs(ModelConfig::default(), Inputs { steer: 0.05, fill: 0.6, ..Inputs::default() })
                .unwrap();
            let mut x = State::from([0.01, 0.1, 0.05, 0.01, -0.2, 0.1]);
            let mut acc = 0.0;
            for i in 0..n {
                x[0] = 0.01 + 1e-9 * i as f64;
                acc += m.rhs(black_box(&x))[3];
            }
            println!("rhs x{n}: {acc}");
        }
        "core" => {
            let mut cfg = ModelConfig { steering_ratio: 20.0, ..ModelConfig::default() };
            if let Some(name) = args.get(2) {
                cfg.solver.method = *Method::ALL.iter().find(|m| m.name() == *name).expect("method: auto | dopri5 | rk4 | bs3");
            }
            let mut m = Model::with_inputs(cfg, Inputs { fill: 0.6, ..Inputs::default() }).unwrap();
            let mut u = m.inputs();
            let mut evals = 0u64;
            for k in 0..n {
                u.steer = steer_at(k as f64 * STEP);
                m.set_inputs(u).unwrap();
                evals += m.step(STEP).unwrap().evaluations as u64;
                let o = m.outputs();
                black_box((o.roll_angle, o.load_transfer_ratio));
            }
            println!("core x{n}: {evals} evaluations, roll {}", m.state()[2]);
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
            println!("instantiate x{n}: {:.2} us per fmi2Instantiate + fmi2FreeInstance", t.elapsed().as_secs_f64() * 1e6 / n.max(1) as f64);
        }
        "fmi" | "fmi_held" => {
            let host = Host::new();
            let vr = |n: &str| by_name(n).unwrap().vr;
            let (steer, outs) = (vr("steer"), [vr("roll_angle"), vr("load_transfer_ratio")]);
            let mut y = [0.0; 2];
            unsafe {
                let c = host.instantiate();
                assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), Fmi2Status::Ok);
                assert_eq!(fmi2SetReal(c, &vr("steering_ratio"), 1, &20.0), Fmi2Status::Ok);
                assert_eq!(fmi2EnterInitializationMode(c), Fmi2Status::Ok);
                assert_eq!(fmi2ExitInitializationMode(c), Fmi2Status::Ok);
                if what == "fmi_held" {
                    assert_eq!(fmi2SetReal(c, &steer, 1, &0.05), Fmi2Status::Ok);
                }
                for k in 0..n {
                    let t = k as f64 * STEP;
                    if what == "fmi" {
                        assert_eq!(fmi2SetReal(c, &steer, 1, &steer_at(t)), Fmi2Status::Ok);
                    }
                    assert_eq!(fmi2DoStep(c, t, STEP, 1), Fmi2Status::Ok);
                    assert_eq!(fmi2GetReal(c, outs.as_ptr(), 2, y.as_mut_ptr()), Fmi2Status::Ok);
                }
                fmi2FreeInstance(c);
            }
            println!("{what} x{n}: roll {}", y[0]);
        }
        _ => panic!("what = rhs | core | fmi | fmi_held | instantiate"),
    }
}
