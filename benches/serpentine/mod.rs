//! The benches' serpentine, shared by benches/core.rs, fmu.rs and steps.rs: steer 0.1 sin(0.4 t)
//! rad, steering ratio 20, fill 0.6, tank T3, 20 m/s, 1 ms communication steps; each step sets the
//! steer, steps, and reads roll angle and load-transfer ratio. Through the core ([`core`]) and
//! through the exported FMI 2.0 functions ([`Fmu`]), as a host calls them through the library.
#![allow(dead_code)] // each bench uses part of it

use std::ffi::CString;
use std::hint::black_box;
use std::ptr;

use tanker_slosh::fmi2::api::*;
use tanker_slosh::fmi2::types::*;
use tanker_slosh::fmi2::variables::by_name;
use tanker_slosh::integrate::Method;
use tanker_slosh::{Inputs, Model, ModelConfig};

/// Simulated seconds of the long serpentine benches.
pub const SECONDS: f64 = 600.0;
/// Communication step [s].
pub const STEP: f64 = 1e-3;

pub fn steer_at(t: f64) -> f64 {
    0.1 * (0.4 * t).sin()
}

/// The serpentine's configuration, with the default integrator or `method`.
pub fn config(method: Option<Method>) -> ModelConfig {
    let mut cfg = ModelConfig {
        steering_ratio: 20.0,
        ..ModelConfig::default()
    };
    if let Some(m) = method {
        cfg.solver.method = m;
    }
    cfg
}

/// What the core loop does each step besides setting the steer and stepping.
#[derive(Clone, Copy, PartialEq)]
pub enum Reads {
    /// Nothing: the state only.
    Nothing,
    /// The outputs after the step, as a master reads them.
    Outputs,
}

/// `n` steps of `step` seconds through the core: (final roll angle, right-hand sides, internal steps).
pub fn core(cfg: ModelConfig, reads: Reads, step: f64, n: usize) -> (f64, u64, u64) {
    core_with(cfg, reads, step, n, |_| {})
}

/// [`core`], calling `each` with the model after every step.
pub fn core_with(
    cfg: ModelConfig,
    reads: Reads,
    step: f64,
    n: usize,
    mut each: impl FnMut(&Model),
) -> (f64, u64, u64) {
    let mut m = Model::with_inputs(
        cfg,
        Inputs {
            fill: 0.6,
            ..Inputs::default()
        },
    )
    .unwrap();
    let mut u = m.inputs();
    let (mut evals, mut steps) = (0u64, 0u64);
    for k in 0..n {
        u.steer = steer_at(k as f64 * step);
        m.set_inputs(u).unwrap();
        let s = m.step(step).unwrap();
        evals += s.evaluations as u64;
        steps += (s.accepted + s.rejected) as u64;
        if reads != Reads::Nothing {
            let o = m.outputs();
            black_box((o.roll_angle, o.load_transfer_ratio));
        }
        each(&m);
    }
    (m.state()[2], evals, steps)
}

/// What fmi2Instantiate needs from a host without a logger or allocator.
pub struct Host {
    cb: Box<Fmi2CallbackFunctions>,
    name: CString,
    guid: CString,
}

impl Host {
    pub fn new() -> Self {
        let cb = Box::new(Fmi2CallbackFunctions {
            logger: None,
            allocate_memory: None,
            free_memory: None,
            step_finished: None,
            component_environment: ptr::null_mut(),
        });
        Host {
            cb,
            name: CString::new("bench").unwrap(),
            guid: CString::new(tanker_slosh::fmi2::guid()).unwrap(),
        }
    }

    /// A Co-Simulation instance (NULL on failure); it must be freed before the host is dropped.
    ///
    /// # Safety
    /// Call fmi2FreeInstance on the result while `self` lives.
    pub unsafe fn instantiate(&self) -> Fmi2Component {
        let resources = c"file:///tmp/TankerSlosh/resources";
        fmi2Instantiate(
            self.name.as_ptr(),
            FMI2_CO_SIMULATION,
            self.guid.as_ptr(),
            resources.as_ptr(),
            &*self.cb,
            0,
            0,
        )
    }
}

/// An FMU instance initialised for the serpentine (steering ratio 20, fill 0.6), freed on drop.
pub struct Fmu {
    pub c: Fmi2Component,
    _host: Host,
    pub steer: u32,
    pub outs: [u32; 2],
}

impl Fmu {
    pub fn ready() -> Self {
        Self::ready_vehicle(1)
    }

    /// As [`Fmu::ready`] with the FMU parameter `vehicle` (1 single_unit, 2 tractor_semitrailer).
    pub fn ready_vehicle(vehicle: i32) -> Self {
        let host = Host::new();
        let vr = |n: &str| by_name(n).unwrap_or_else(|| panic!("no variable {n}")).vr;
        unsafe {
            let c = host.instantiate();
            assert!(!c.is_null());
            assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), Fmi2Status::Ok);
            assert_eq!(
                fmi2SetInteger(c, &vr("vehicle"), 1, &vehicle),
                Fmi2Status::Ok
            );
            for (n, v) in [("steering_ratio", 20.0), ("fill", 0.6)] {
                assert_eq!(fmi2SetReal(c, &vr(n), 1, &v), Fmi2Status::Ok, "{n}");
            }
            assert_eq!(fmi2EnterInitializationMode(c), Fmi2Status::Ok);
            assert_eq!(fmi2ExitInitializationMode(c), Fmi2Status::Ok);
            Fmu {
                c,
                _host: host,
                steer: vr("steer"),
                outs: [vr("roll_angle"), vr("load_transfer_ratio")],
            }
        }
    }

    /// `n` serpentine steps from t = 0 (or, with `held`, steps with the steer held at 0.05 rad);
    /// returns the final roll angle.
    pub fn serpentine(&self, n: usize, held: bool) -> f64 {
        let mut y = [0.0; 2];
        unsafe {
            if held {
                assert_eq!(fmi2SetReal(self.c, &self.steer, 1, &0.05), Fmi2Status::Ok);
            }
            for k in 0..n {
                let t = k as f64 * STEP;
                let st = if held {
                    Fmi2Status::Ok
                } else {
                    fmi2SetReal(self.c, &self.steer, 1, &steer_at(t))
                };
                let sd = fmi2DoStep(self.c, t, STEP, 1);
                let sg = fmi2GetReal(self.c, self.outs.as_ptr(), 2, y.as_mut_ptr());
                assert!(st == Fmi2Status::Ok && sd == Fmi2Status::Ok && sg == Fmi2Status::Ok);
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

/// `n` steps of 1 ms of the serpentine (steer 0.1 sin(0.4 t), ratio 20, 20 m/s, fill 0.6, T3)
/// through the articulated model (tractor tank-semitrailer, section 8), setting the steer and
/// reading the outputs each step as the single unit's `core` row does.
pub fn articulated(n: usize) -> (f64, u64) {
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
        u.steer = steer_at(k as f64 * STEP);
        m.set_inputs(u).unwrap();
        evals += m.step(STEP).unwrap().evaluations as u64;
        roll = black_box(m.outputs()).roll_angle;
    }
    (roll, evals)
}

/// The one-compartment load element (docs/model.md section 10) driven through the serpentine's
/// motion at the tank: a lateral specific force of 0.27 g sin(0.4 t) (about what the single unit's
/// serpentine reaches), a roll rate and a yaw rate; inputs set, 1 ms step, the wrench read each
/// step. Returns the last lateral force and the evaluations.
pub fn load_element(n: usize) -> (f64, u64) {
    load_element_with(tanker_slosh::liquid::LoadConfig::default(), 0.0, n)
}

/// [`load_element`] with longitudinal slosh (docs/model.md section 13, one bay) while braking
/// at 0.3 g in the serpentine.
pub fn load_element_surge(n: usize) -> (f64, u64) {
    let config = tanker_slosh::liquid::LoadConfig {
        longitudinal_slosh: true,
        ..tanker_slosh::liquid::LoadConfig::default()
    };
    load_element_with(config, -0.3 * tanker_slosh::G, n)
}

/// [`load_element`] through fmi2* (LiquidLoad.fmu's Co-Simulation, instantiated by its GUID):
/// the nine kinematic inputs set in one fmi2SetReal, fmi2DoStep, the six wrench components read
/// in one fmi2GetReal. Returns the last lateral force.
pub fn fmi_load_element(n: usize) -> f64 {
    use tanker_slosh::fmu::liquid_load::variables::by_name as load_var;
    use tanker_slosh::liquid::{KINEMATIC_INPUTS, WRENCH_OUTPUTS};
    let host = Host {
        guid: CString::new(tanker_slosh::fmi2::xml::liquid_load_guid()).unwrap(),
        ..Host::new()
    };
    let vr = |n: &str| load_var(n).unwrap_or_else(|| panic!("no variable {n}")).vr;
    let ins = KINEMATIC_INPUTS.map(vr);
    let outs = WRENCH_OUTPUTS.map(vr);
    let mut w = [0.0; 6];
    unsafe {
        let c = host.instantiate();
        assert!(!c.is_null());
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), Fmi2Status::Ok);
        assert_eq!(fmi2EnterInitializationMode(c), Fmi2Status::Ok);
        assert_eq!(fmi2ExitInitializationMode(c), Fmi2Status::Ok);
        for k in 0..n {
            let t = k as f64 * STEP;
            let u = load_motion(t, 0.0);
            let st = fmi2SetReal(c, ins.as_ptr(), 9, u.as_ptr());
            let sd = fmi2DoStep(c, t, STEP, 1);
            let sg = fmi2GetReal(c, outs.as_ptr(), 6, w.as_mut_ptr());
            assert!(st == Fmi2Status::Ok && sd == Fmi2Status::Ok && sg == Fmi2Status::Ok);
            black_box(&w);
        }
        fmi2FreeInstance(c);
    }
    w[1]
}

/// The load benches' motion at the tank at time `t` with the longitudinal specific force `fx`:
/// the nine kinematic inputs in the order of `KINEMATIC_INPUTS` (specific force, angular velocity,
/// angular acceleration): a lateral 0.27 g sin(0.4 t), a roll rate 0.02 cos(0.4 t) and a yaw rate
/// 0.1 sin(0.4 t) with their derivatives.
#[inline(always)]
fn load_motion(t: f64, fx: f64) -> [f64; 9] {
    let (s, c) = (0.4 * t).sin_cos();
    let g = tanker_slosh::G;
    [
        fx,
        0.27 * g * s,
        g,
        0.02 * c,
        0.0,
        0.1 * s,
        -0.008 * s,
        0.0,
        0.04 * c,
    ]
}

fn load_element_with(config: tanker_slosh::liquid::LoadConfig, fx: f64, n: usize) -> (f64, u64) {
    use tanker_slosh::liquid::{LiquidLoad, LoadInputs};
    let mut e = LiquidLoad::new(config, LoadInputs::default()).unwrap();
    let mut u = e.inputs();
    let (mut evals, mut force) = (0, 0.0);
    for k in 0..n {
        let m = load_motion(k as f64 * STEP, fx);
        u.motion.specific_force = [m[0], m[1], m[2]];
        u.motion.angular_velocity = [m[3], m[4], m[5]];
        u.motion.angular_acceleration = [m[6], m[7], m[8]];
        e.set_inputs(u).unwrap();
        evals += e.step(STEP).unwrap().evaluations as u64;
        force = black_box(e.outputs()).wrench.force[1];
    }
    (force, evals)
}
