//! Speed of the FMU through its exported FMI 2.0 functions (called through the rlib, as a host
//! calls them through the shared library): one 1 ms fmi2DoStep, and a 600 s serpentine at 1 ms
//! communication steps (fmi2SetReal steer, fmi2DoStep, fmi2GetReal roll angle and load-transfer
//! ratio each step), whose real-time factor is 600 s / wall time.

use std::ffi::CString;
use std::hint::black_box;
use std::ptr;
use std::time::Instant;

use criterion::{criterion_group, criterion_main, Criterion};
use tanker_slosh::fmi2::api::*;
use tanker_slosh::fmi2::types::*;
use tanker_slosh::fmi2::variables::by_name;

/// Serpentine of the benches: steer 0.1 sin(0.4 t) rad, steering ratio 20, fill 0.6, T3, 20 m/s.
pub const SERPENTINE_SECONDS: f64 = 600.0;
pub const STEP: f64 = 1e-3;

fn steer_at(t: f64) -> f64 {
    0.1 * (0.4 * t).sin()
}

struct Fmu {
    c: Fmi2Component,
    _cb: Box<Fmi2CallbackFunctions>,
    steer: u32,
    outs: [u32; 2],
}

impl Fmu {
    fn ready() -> Self {
        let cb = Box::new(Fmi2CallbackFunctions {
            logger: None,
            allocate_memory: None,
            free_memory: None,
            step_finished: None,
            component_environment: ptr::null_mut(),
        });
        let name = CString::new("bench").unwrap();
        let guid = CString::new(tanker_slosh::fmi2::guid()).unwrap();
        let vr = |n: &str| by_name(n).unwrap_or_else(|| panic!("no variable {n}")).vr;
        unsafe {
            let c = fmi2Instantiate(name.as_ptr(), FMI2_CO_SIMULATION, guid.as_ptr(), c"file:///tmp/TankerSlosh/resources".as_ptr(), &*cb, 0, 0);
            assert!(!c.is_null());
            assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), Fmi2Status::Ok);
            for (n, v) in [("steering_ratio", 20.0), ("fill", 0.6)] {
                assert_eq!(fmi2SetReal(c, &vr(n), 1, &v), Fmi2Status::Ok, "{n}");
            }
            assert_eq!(fmi2EnterInitializationMode(c), Fmi2Status::Ok);
            assert_eq!(fmi2ExitInitializationMode(c), Fmi2Status::Ok);
            Fmu { c, _cb: cb, steer: vr("steer"), outs: [vr("roll_angle"), vr("load_transfer_ratio")] }
        }
    }

    /// The serpentine from t = 0 for `seconds`; returns the final roll angle.
    fn serpentine(&self, seconds: f64) -> f64 {
        let n = (seconds / STEP).round() as usize;
        let mut y = [0.0; 2];
        unsafe {
            for k in 0..n {
                let t = k as f64 * STEP;
                let s = steer_at(t);
                let st = fmi2SetReal(self.c, &self.steer, 1, &s);
                let sd = fmi2DoStep(self.c, t, STEP, 1);
                let sg = fmi2GetReal(self.c, self.outs.as_ptr(), 2, y.as_mut_ptr());
                debug_assert!(st == Fmi2Status::Ok && sd == Fmi2Status::Ok && sg == Fmi2Status::Ok);
                black_box(&y);
            }
        }
        y[0]
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        unsafe { fmi2FreeInstance(self.c) }
    }
}

fn do_step(c: &mut Criterion) {
    let mut g = c.benchmark_group("fmi2_do_step_1ms");
    // Inputs held: the integrator reuses its last stage (first same as last) across steps.
    g.bench_function("inputs_held", |b| {
        let f = Fmu::ready();
        unsafe { assert_eq!(fmi2SetReal(f.c, &f.steer, 1, &0.05), Fmi2Status::Ok) };
        let mut t = 0.0;
        b.iter(|| {
            let s = unsafe { fmi2DoStep(f.c, t, STEP, 1) };
            t += STEP;
            black_box(s)
        })
    });
    // The steer changes every step (a serpentine step): fmi2SetReal + fmi2DoStep + fmi2GetReal.
    g.bench_function("input_changed", |b| {
        let f = Fmu::ready();
        let mut k = 0usize;
        let mut y = [0.0; 2];
        b.iter(|| {
            let t = k as f64 * STEP;
            unsafe {
                fmi2SetReal(f.c, &f.steer, 1, &steer_at(t));
                black_box(fmi2DoStep(f.c, t, STEP, 1));
                fmi2GetReal(f.c, f.outs.as_ptr(), 2, y.as_mut_ptr());
            }
            k += 1;
            black_box(y[0])
        })
    });
    g.finish();
}

fn serpentine_fmi(c: &mut Criterion) {
    // One timed run first, for the real-time factor in plain words.
    let f = Fmu::ready();
    let t0 = Instant::now();
    let roll = f.serpentine(SERPENTINE_SECONDS);
    let wall = t0.elapsed().as_secs_f64();
    eprintln!(
        "serpentine {SERPENTINE_SECONDS} s at {STEP} s through fmi2*: {wall:.3} s wall, real-time factor {:.0}x (final roll {roll:.6e} rad)",
        SERPENTINE_SECONDS / wall
    );
    drop(f);
    let mut g = c.benchmark_group("serpentine_600s_1ms");
    g.sample_size(10);
    g.bench_function("fmi", |b| {
        b.iter(|| {
            let f = Fmu::ready();
            black_box(f.serpentine(SERPENTINE_SECONDS))
        })
    });
    g.finish();
}

criterion_group!(benches, do_step, serpentine_fmi);
criterion_main!(benches);
