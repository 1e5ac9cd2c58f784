//! FMI 3.0 Model Exchange through the exported functions: the state machine of FMI 3.0 section 3.2
//! (Initialization Mode, Event Mode, Continuous-Time Mode, Terminated), the counts against the
//! model description, the wheel-lift event indicators and the event update, FMU states, and the
//! numbers. The independent facts: the FMI 2.0 Model Exchange face at the same states and inputs
//! (tested against central differences and the equations in tests/fmi2_model_exchange.rs and
//! tests/fmi2_structure.rs) gives the same derivatives, indicators, outputs and directional
//! derivatives bit for bit; a host that integrates the derivatives with its own fixed-step RK4
//! reaches the states of the FMI 3.0 Co-Simulation run (the FMU's internal adaptive solver; for
//! the tractor-semitrailer its exponential ETDRK4 stepper) to the two solvers' tolerance.

mod common;
use common::fmi3::Instance3;

use std::ptr;

use tanker_slosh::fmi2::api as f2;
use tanker_slosh::fmi2::types::{Fmi2Component, Fmi2EventInfo, Fmi2Status, FMI2_MODEL_EXCHANGE};
use tanker_slosh::fmi3::api::*;
use tanker_slosh::fmi3::types::*;
use tanker_slosh::fmi3::xml::EVENT_INDICATOR_VRS;
use tanker_slosh::fmu::structure::{self, N_EVENT_INDICATORS, N_STATES};
use tanker_slosh::fmu::variables::{by_name, Slot, Type, VARIABLES};

fn vr(name: &str) -> u32 {
    by_name(name).unwrap_or_else(|| panic!("{name}")).vr
}

/// An FMI 3.0 instance of either interface.
type Fmu3 = Instance3;

impl Fmu3 {
    fn new(model_exchange: bool) -> Self {
        Self::instantiate(model_exchange, tanker_slosh::fmi3::instantiation_token())
    }
    /// Initialized with `setup`; Model Exchange: after the first event update, in Continuous-Time
    /// Mode; Co-Simulation: in Step Mode.
    fn ready(model_exchange: bool, setup: &[(&str, f64)]) -> Self {
        let f = Self::new(model_exchange);
        for (n, v) in setup {
            f.set(n, *v);
        }
        f.ok(unsafe { fmi3EnterInitializationMode(f.c, 0, 0.0, 0.0, 0, 0.0) });
        f.ok(unsafe { fmi3ExitInitializationMode(f.c) });
        if model_exchange {
            f.update();
            f.ok(unsafe { fmi3EnterContinuousTimeMode(f.c) });
        }
        f
    }
    fn ok(&self, s: Fmi3Status) {
        assert_eq!(s, Fmi3Status::Ok, "{}", self.last());
    }
    fn last(&self) -> String {
        self.log.lock().unwrap().last().cloned().unwrap_or_default()
    }
    fn set(&self, name: &str, v: f64) {
        let r = vr(name);
        self.ok(match by_name(name).unwrap().ty {
            Type::Real => unsafe { fmi3SetFloat64(self.c, &r, 1, &v, 1) },
            Type::Boolean => unsafe { fmi3SetBoolean(self.c, &r, 1, &(v as u8), 1) },
            _ => unsafe { fmi3SetInt64(self.c, &r, 1, &(v as i64), 1) },
        });
    }
    fn reals(&self, vrs: &[u32]) -> Vec<f64> {
        let mut v = vec![f64::NAN; vrs.len()];
        self.ok(unsafe {
            fmi3GetFloat64(self.c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr(), v.len())
        });
        v
    }
    fn boolean(&self, name: &str) -> u8 {
        let mut b = 9u8;
        self.ok(unsafe { fmi3GetBoolean(self.c, &vr(name), 1, &mut b, 1) });
        b
    }
    fn states(&self, x: &[f64; N_STATES]) {
        self.ok(unsafe { fmi3SetContinuousStates(self.c, x.as_ptr(), N_STATES) });
    }
    fn derivatives(&self) -> [f64; N_STATES] {
        let mut d = [f64::NAN; N_STATES];
        self.ok(unsafe { fmi3GetContinuousStateDerivatives(self.c, d.as_mut_ptr(), N_STATES) });
        d
    }
    fn indicators(&self) -> [f64; N_EVENT_INDICATORS] {
        let mut z = [f64::NAN; N_EVENT_INDICATORS];
        self.ok(unsafe { fmi3GetEventIndicators(self.c, z.as_mut_ptr(), N_EVENT_INDICATORS) });
        z
    }
    /// fmi3UpdateDiscreteStates; returns terminateSimulation and checks the other outputs.
    fn update(&self) -> bool {
        let (mut need, mut term, mut nom, mut val, mut def, mut next) = (9, 9, 9, 9, 9, f64::NAN);
        self.ok(unsafe {
            fmi3UpdateDiscreteStates(
                self.c, &mut need, &mut term, &mut nom, &mut val, &mut def, &mut next,
            )
        });
        assert_eq!(
            (need, nom, val, def),
            (0, 0, 0, 0),
            "no iteration, no time event"
        );
        term != 0
    }
}

/// The FMI 2.0 Model Exchange twin (tests/common's logger).
struct Fmu2 {
    c: Fmi2Component,
    _log: Box<common::Log>,
    _cb: Box<tanker_slosh::fmi2::types::Fmi2CallbackFunctions>,
}

impl Drop for Fmu2 {
    fn drop(&mut self) {
        unsafe { f2::fmi2FreeInstance(self.c) }
    }
}

impl Fmu2 {
    fn ready(setup: &[(&str, f64)]) -> Self {
        let log = Box::new(common::Log::default());
        let guid = tanker_slosh::fmi2::guid();
        let (c, cb) = common::instantiate2(c"me2", FMI2_MODEL_EXCHANGE, &guid, &log);
        let ok = |s: Fmi2Status| assert_eq!(s, Fmi2Status::Ok);
        unsafe {
            ok(f2::fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0));
            for (n, v) in setup {
                let r = vr(n);
                ok(match by_name(n).unwrap().ty {
                    Type::Real => f2::fmi2SetReal(c, &r, 1, v),
                    Type::Boolean => f2::fmi2SetBoolean(c, &r, 1, &(*v as i32)),
                    _ => f2::fmi2SetInteger(c, &r, 1, &(*v as i32)),
                });
            }
            ok(f2::fmi2EnterInitializationMode(c));
            ok(f2::fmi2ExitInitializationMode(c));
            let mut ev: Fmi2EventInfo = std::mem::zeroed();
            ok(f2::fmi2NewDiscreteStates(c, &mut ev));
            ok(f2::fmi2EnterContinuousTimeMode(c));
        }
        Fmu2 {
            c,
            _log: log,
            _cb: cb,
        }
    }
}

/// FMI 3.0 section 3.2: Event Mode after initialization, Continuous-Time Mode from Event Mode and
/// back; the continuous states are set only in Continuous-Time Mode, the event update only in
/// Event Mode; Co-Simulation's fmi3DoStep is refused in a Model Exchange instance and the Model
/// Exchange functions in a Co-Simulation one. The counts equal the model description's.
#[test]
fn model_exchange_state_machine_and_counts() {
    let md = tanker_slosh::fmi3::model_description();
    let count = |tag: &str| md.matches(&format!("<{tag} ")).count();
    let f = Fmu3::new(true);
    let (mut nx, mut nz) = (0usize, 0usize);
    f.ok(unsafe { fmi3GetNumberOfContinuousStates(f.c, &mut nx) });
    f.ok(unsafe { fmi3GetNumberOfEventIndicators(f.c, &mut nz) });
    assert_eq!(
        (nx, nz),
        (count("ContinuousStateDerivative"), count("EventIndicator"))
    );
    // The single unit's six states and the tractor-semitrailer's other 18; a pair of wheel-lift
    // indicators per axle group of the tractor-semitrailer (the single unit uses the first), and
    // one pendulum-bound indicator per compartment.
    assert_eq!((nx, nz), (24, 10));

    let x = [0.0; N_STATES];
    assert_eq!(
        unsafe { fmi3SetContinuousStates(f.c, x.as_ptr(), N_STATES) },
        Fmi3Status::Error
    );
    assert!(
        f.last()
            .contains("illegal call sequence (state Instantiated)"),
        "{}",
        f.last()
    );
    f.ok(unsafe { fmi3Reset(f.c) });
    f.ok(unsafe { fmi3EnterInitializationMode(f.c, 0, 0.0, 2.0, 0, 0.0) });
    f.ok(unsafe { fmi3ExitInitializationMode(f.c) });
    // Event Mode: the time may be set, the states not.
    f.ok(unsafe { fmi3SetTime(f.c, 2.0) });
    assert_eq!(
        unsafe { fmi3SetContinuousStates(f.c, x.as_ptr(), N_STATES) },
        Fmi3Status::Error
    );
    assert!(f.last().contains("(state Event Mode)"), "{}", f.last());
    f.ok(unsafe { fmi3Reset(f.c) });
    f.ok(unsafe { fmi3EnterInitializationMode(f.c, 0, 0.0, 2.0, 0, 0.0) });
    f.ok(unsafe { fmi3ExitInitializationMode(f.c) });
    assert!(!f.update());
    f.ok(unsafe { fmi3EnterContinuousTimeMode(f.c) });
    let mut x6 = [0.0; N_STATES];
    x6[..6].copy_from_slice(&[0.0, 0.01, 0.02, 0.0, 0.01, 0.0]);
    f.states(&x6);
    f.ok(unsafe { fmi3SetTime(f.c, 2.5) });
    assert_eq!(f.reals(&[tanker_slosh::fmi3::xml::TIME_VR]), [2.5]);
    let (mut enter, mut term) = (9u8, 9u8);
    f.ok(unsafe { fmi3CompletedIntegratorStep(f.c, 1, &mut enter, &mut term) });
    assert_eq!((enter, term), (0, 0));
    // Not in Continuous-Time Mode: the event update, a fixed parameter, fmi3DoStep.
    let (mut a, mut b, mut c, mut d, mut e, mut t) = (0, 0, 0, 0, 0, 0.0);
    let s =
        unsafe { fmi3UpdateDiscreteStates(f.c, &mut a, &mut b, &mut c, &mut d, &mut e, &mut t) };
    assert_eq!(s, Fmi3Status::Error);
    f.ok(unsafe { fmi3Reset(f.c) });
    f.ok(unsafe { fmi3EnterInitializationMode(f.c, 0, 0.0, 0.0, 0, 0.0) });
    f.ok(unsafe { fmi3ExitInitializationMode(f.c) });
    f.ok(unsafe { fmi3EnterContinuousTimeMode(f.c) });
    let s = unsafe { fmi3SetFloat64(f.c, &vr("speed"), 1, &10.0, 1) };
    assert_eq!(s, Fmi3Status::Error, "no parameter in Continuous-Time Mode");
    assert!(
        f.last().contains("parameters change only in event mode"),
        "{}",
        f.last()
    );
    f.ok(unsafe { fmi3Reset(f.c) });
    f.ok(unsafe { fmi3EnterInitializationMode(f.c, 0, 0.0, 0.0, 0, 0.0) });
    f.ok(unsafe { fmi3ExitInitializationMode(f.c) });
    let (mut ev, mut te, mut early, mut last) = (0, 0, 0, 0.0);
    let s = unsafe { fmi3DoStep(f.c, 0.0, 0.01, 0, &mut ev, &mut te, &mut early, &mut last) };
    assert_eq!(s, Fmi3Status::Error);
    assert!(
        f.last().contains(
            "a Co-Simulation function, but this instance was instantiated for Model Exchange"
        ),
        "{}",
        f.last()
    );
    // A tunable parameter in Event Mode, then Continuous-Time Mode, Event Mode, Terminated.
    f.ok(unsafe { fmi3Reset(f.c) });
    f.ok(unsafe { fmi3EnterInitializationMode(f.c, 0, 0.0, 0.0, 0, 0.0) });
    f.ok(unsafe { fmi3ExitInitializationMode(f.c) });
    f.set("speed", 15.0);
    f.ok(unsafe { fmi3EnterContinuousTimeMode(f.c) });
    f.ok(unsafe { fmi3EnterEventMode(f.c) });
    f.ok(unsafe { fmi3Terminate(f.c) });
    f.derivatives();

    let cs = Fmu3::ready(false, &[]);
    let s = unsafe { fmi3GetNumberOfContinuousStates(cs.c, &mut nx) };
    assert_eq!(s, Fmi3Status::Error);
    assert!(
        cs.last().contains("a Model Exchange function"),
        "{}",
        cs.last()
    );
}

/// At the same parameters, inputs and states, the FMI 3.0 face gives what the FMI 2.0 face gives,
/// bit for bit: derivatives, event indicators (and their variables), every Real output, the
/// discrete outputs after an event, and the directional derivatives of every unknown with respect
/// to every state and input.
#[test]
fn equals_the_fmi2_model_exchange_face() {
    let mut seed = 0x2545_f491_4f6c_dd1du64;
    let mut rnd = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed % 2_000_001) as f64 / 1_000_000.0 - 1.0
    };
    let outputs: Vec<u32> = VARIABLES
        .iter()
        .filter(|v| matches!(v.slot, Slot::Output(_) | Slot::Derivative(_)))
        .map(|v| v.vr)
        .collect();
    let knowns: Vec<u32> = (0..N_STATES)
        .map(|i| structure::state_variable(i).vr)
        .chain(["steer", "a_y", "fill"].iter().map(|n| vr(n)))
        .collect();
    // Both vehicles in every mode with linear tyres; the single unit with magic_formula tyres
    // (bilateral contact: the wheel-lift model in Model Exchange) in modes vehicle and
    // roll_plane (it needs a roll).
    for (vehicle, mode, tyres) in [1.0, 2.0]
        .into_iter()
        .flat_map(|v| [(v, 1.0, 1.0), (v, 2.0, 1.0), (v, 3.0, 1.0)])
        .chain([(1.0, 1.0, 2.0), (1.0, 2.0, 2.0)])
    {
        for k in 0..4 {
            let setup = [
                ("tyres", tyres),
                ("road_friction", if tyres == 2.0 { 0.4 } else { 1.0 }),
                ("vehicle", vehicle),
                ("compartment_fills", 1.0 + (k % 2) as f64),
                ("fill_3", 0.65 + 0.15 * rnd()),
                ("mode", mode),
                ("slosh_damping_ratio", 0.05),
                ("steer", 0.05 * rnd()),
                ("a_y", 3.0 * rnd()),
                ("fill", 0.65 + 0.15 * rnd()),
            ];
            let f3 = Fmu3::ready(true, &setup);
            let f2 = Fmu2::ready(&setup);
            // The tractor-semitrailer's states smaller (its tyres lift at about 0.01 rad).
            let scale = if vehicle == 1.0 { 0.2 } else { 0.005 };
            let x: [f64; N_STATES] = std::array::from_fn(|i| scale * rnd() * (1 + i % 2) as f64);
            let t = 0.5 * k as f64;
            f3.states(&x);
            f3.ok(unsafe { fmi3SetTime(f3.c, t) });
            let mut d2 = [f64::NAN; N_STATES];
            let mut z2 = [f64::NAN; N_EVENT_INDICATORS];
            let mut o2 = vec![f64::NAN; outputs.len()];
            unsafe {
                assert_eq!(
                    f2::fmi2SetContinuousStates(f2.c, x.as_ptr(), N_STATES),
                    Fmi2Status::Ok
                );
                assert_eq!(f2::fmi2SetTime(f2.c, t), Fmi2Status::Ok);
                assert_eq!(
                    f2::fmi2GetDerivatives(f2.c, d2.as_mut_ptr(), N_STATES),
                    Fmi2Status::Ok
                );
                assert_eq!(
                    f2::fmi2GetEventIndicators(f2.c, z2.as_mut_ptr(), N_EVENT_INDICATORS),
                    Fmi2Status::Ok
                );
                assert_eq!(
                    f2::fmi2GetReal(f2.c, outputs.as_ptr(), outputs.len(), o2.as_mut_ptr()),
                    Fmi2Status::Ok
                );
            }
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&f3.derivatives()), bits(&d2), "mode {mode}");
            assert_eq!(bits(&f3.indicators()), bits(&z2), "mode {mode}");
            assert_eq!(bits(&f3.reals(&EVENT_INDICATOR_VRS)), bits(&z2));
            assert_eq!(bits(&f3.reals(&outputs)), bits(&o2), "mode {mode}");
            for kn in &knowns {
                let one = 1.0;
                let mut s3 = vec![f64::NAN; outputs.len()];
                let mut s2 = vec![f64::NAN; outputs.len()];
                f3.ok(unsafe {
                    fmi3GetDirectionalDerivative(
                        f3.c,
                        outputs.as_ptr(),
                        outputs.len(),
                        kn,
                        1,
                        &one,
                        1,
                        s3.as_mut_ptr(),
                        s3.len(),
                    )
                });
                let st = unsafe {
                    f2::fmi2GetDirectionalDerivative(
                        f2.c,
                        outputs.as_ptr(),
                        outputs.len(),
                        kn,
                        1,
                        &one,
                        s2.as_mut_ptr(),
                    )
                };
                assert_eq!(st, Fmi2Status::Ok);
                assert_eq!(bits(&s3), bits(&s2), "d/d {}", VARIABLES[*kn as usize].name);
            }
            // The discrete outputs after an event.
            f3.ok(unsafe { fmi3EnterEventMode(f3.c) });
            f3.update();
            let mut ev: Fmi2EventInfo = unsafe { std::mem::zeroed() };
            let (mut l2, mut v2) = (9, 9);
            unsafe {
                assert_eq!(f2::fmi2EnterEventMode(f2.c), Fmi2Status::Ok);
                assert_eq!(f2::fmi2NewDiscreteStates(f2.c, &mut ev), Fmi2Status::Ok);
                assert_eq!(
                    f2::fmi2GetBoolean(f2.c, &vr("wheel_lift"), 1, &mut l2),
                    Fmi2Status::Ok
                );
                assert_eq!(
                    f2::fmi2GetBoolean(f2.c, &vr("valid"), 1, &mut v2),
                    Fmi2Status::Ok
                );
            }
            assert_eq!(
                (f3.boolean("wheel_lift") as i32, f3.boolean("valid") as i32),
                (l2, v2)
            );
        }
    }
    // A seed count other than the knowns' is refused with the counts named.
    let f = Fmu3::ready(true, &[]);
    let mut out = [0.0; 1];
    let s = unsafe {
        fmi3GetDirectionalDerivative(
            f.c,
            &outputs[0],
            1,
            &knowns[0],
            1,
            [1.0, 2.0].as_ptr(),
            2,
            out.as_mut_ptr(),
            1,
        )
    };
    assert_eq!(s, Fmi3Status::Error);
    assert!(
        f.last()
            .contains("nSeed = 2 is invalid: must equal nKnowns = 1"),
        "{}",
        f.last()
    );
}

/// A host integrating the FMI 3.0 derivatives with its own fixed-step classical RK4 (h = 1 ms)
/// reaches, after 4 s of a 0.08 rad step steer, the states of the FMI 3.0 Co-Simulation run (the
/// FMU's internal error-controlled solver at solver.tolerance = 1e-8) to 1e-8 of their range: the
/// two are different integrations of the same right-hand side. With linear tyres (section 5's
/// model) and with magic_formula tyres (the wheel-lift model, bilateral contact).
#[test]
fn host_integration_equals_co_simulation() {
    for tyres in [1.0, 2.0] {
        host_integration_equals_co_simulation_with(tyres);
    }
}

fn host_integration_equals_co_simulation_with(tyres: f64) {
    let setup = [
        ("steering_ratio", 20.0),
        ("fill", 0.7),
        ("steer", 0.08),
        ("tyres", tyres),
    ];
    let me = Fmu3::ready(true, &setup);
    let cs = Fmu3::ready(false, &setup);
    let h = 1e-3;
    let n = 4000;
    let mut x = [0.0; N_STATES];
    for k in 0..n {
        let t = k as f64 * h;
        me.ok(unsafe { fmi3SetTime(me.c, t) });
        // The equations are autonomous: the time is set once per step.
        x = common::rk4_step(t, &x, h, |_, x| {
            me.states(x);
            me.derivatives()
        });
    }
    let mut t = 0.0;
    for _ in 0..400 {
        let (mut ev, mut te, mut early, mut last) = (0, 0, 0, 0.0);
        cs.ok(unsafe { fmi3DoStep(cs.c, t, 0.01, 0, &mut ev, &mut te, &mut early, &mut last) });
        t += 0.01;
    }
    let state_vrs: Vec<u32> = (0..N_STATES)
        .map(|i| structure::state_variable(i).vr)
        .collect();
    let y = cs.reals(&state_vrs);
    let range = y.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(range > 1e-3, "the run moves: {y:?}");
    let worst = x
        .iter()
        .zip(&y)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0f64, f64::max);
    eprintln!(
        "tyres {tyres}: host RK4 vs Co-Simulation after 4 s: max |dx| = {worst:.2e} (range {range:.3})"
    );
    assert!(worst < 1e-8 * range, "{x:?} vs {y:?}");
}

/// The wheel lift of Model Exchange: the indicators are 1 - LTR and 1 + LTR of the states the
/// host sets; wheel_lift changes only in fmi3UpdateDiscreteStates, which with stop_on_wheel_lift
/// asks to terminate; fmi3CompletedIntegratorStep says so too from then on. An FMU state taken
/// after the event restores the held wheel_lift in a fresh instance.
#[test]
fn wheel_lift_events_and_fmu_states() {
    let f = Fmu3::ready(
        true,
        &[("mode", 2.0), ("a_y", 6.0), ("stop_on_wheel_lift", 1.0)],
    );
    let mut x = [0.0; N_STATES];
    let mut z = [0.0; N_EVENT_INDICATORS];
    for phi in [0.0, 0.05, 0.1, 0.2, 0.3] {
        x[2] = phi;
        f.states(&x);
        z = f.indicators();
        let ltr = f.reals(&[vr("load_transfer_ratio")])[0];
        // The single unit's pair; the tractor-semitrailer's other axle groups are constant here.
        let mut want = [1.0; N_EVENT_INDICATORS];
        (want[0], want[1]) = (1.0 - ltr, 1.0 + ltr);
        assert_eq!(z, want);
        assert_eq!(f.boolean("wheel_lift"), 0, "held between events");
        if ltr.abs() >= 1.0 {
            break;
        }
    }
    assert!(
        z[0] < 0.0 || z[1] < 0.0,
        "no state with abs(LTR) >= 1: {z:?}"
    );
    f.ok(unsafe { fmi3EnterEventMode(f.c) });
    assert!(f.update(), "stop_on_wheel_lift: terminateSimulation");
    assert_eq!(f.boolean("wheel_lift"), 1);
    f.ok(unsafe { fmi3EnterContinuousTimeMode(f.c) });
    let (mut enter, mut term) = (9u8, 9u8);
    f.ok(unsafe { fmi3CompletedIntegratorStep(f.c, 1, &mut enter, &mut term) });
    assert_eq!((enter, term), (0, 1));
    // Back at rest between events: wheel_lift stays held, in the instance and in a restored copy.
    f.states(&[0.0; N_STATES]);
    assert_eq!(f.boolean("wheel_lift"), 1);
    let z_rest = f.indicators();
    let mut s: Fmi3FmuState = ptr::null_mut();
    f.ok(unsafe { fmi3GetFMUState(f.c, &mut s) });
    let mut n = 0;
    f.ok(unsafe { fmi3SerializedFMUStateSize(f.c, s, &mut n) });
    let mut bytes = vec![0u8; n];
    f.ok(unsafe { fmi3SerializeFMUState(f.c, s, bytes.as_mut_ptr(), n) });
    f.ok(unsafe { fmi3FreeFMUState(f.c, &mut s) });
    let g = Fmu3::new(true);
    let mut t: Fmi3FmuState = ptr::null_mut();
    g.ok(unsafe { fmi3DeserializeFMUState(g.c, bytes.as_ptr(), n, &mut t) });
    g.ok(unsafe { fmi3SetFMUState(g.c, t) });
    g.ok(unsafe { fmi3FreeFMUState(g.c, &mut t) });
    assert_eq!(g.boolean("wheel_lift"), 1);
    assert_eq!(
        g.indicators(),
        z_rest,
        "the host's states travel with the FMU state"
    );
    // The state of a Model Exchange instance is refused by a Co-Simulation one.
    let cs = Fmu3::new(false);
    let mut u: Fmi3FmuState = ptr::null_mut();
    let st = unsafe { fmi3DeserializeFMUState(cs.c, bytes.as_ptr(), n, &mut u) };
    assert_eq!(st, Fmi3Status::Error);
    assert!(
        cs.last()
            .contains("instantiated as fmi3InstantiateCoSimulation"),
        "{}",
        cs.last()
    );
}

/// The tractor-semitrailer through the FMI 3.0 faces: a host's fixed-step RK4 (h = 0.1 ms) on
/// fmi3GetContinuousStateDerivatives reaches, after 2 s of a step steer (road wheel 0.004 rad,
/// individual fills), the 24 states of the FMI 3.0 Co-Simulation run (the exponential ETDRK4
/// stepper, an independent integration) to 1e-9 of their range; the wheel-lift run (road wheel
/// 0.09 rad) sees an indicator cross zero in the 0.1 ms Co-Simulation step that first reports the
/// lift; an FMU state taken there restores the host's states bit for bit in a fresh instance.
#[test]
fn articulated_host_integration_events_and_fmu_states() {
    let setup = [
        ("vehicle", 2.0),
        ("compartment_fills", 2.0),
        ("fill_1", 0.7),
        ("fill_2", 0.5),
        ("fill_3", 0.8),
        ("fill_4", 0.6),
        ("slosh_damping_ratio", 0.05),
        ("steering_ratio", 20.0),
        ("steer", 0.08),
    ];
    let h = 1e-4;
    let rk4 = |me: &Fmu3, t: f64, x: &[f64; N_STATES]| {
        let xn = common::rk4_step(t, x, h, |t, x| {
            me.ok(unsafe { fmi3SetTime(me.c, t) });
            me.states(x);
            me.derivatives()
        });
        me.ok(unsafe { fmi3SetTime(me.c, t + h) });
        me.states(&xn);
        xn
    };
    let step = |cs: &Fmu3, t: f64, dt: f64| {
        let (mut ev, mut te, mut early, mut last) = (0, 0, 0, 0.0);
        unsafe { fmi3DoStep(cs.c, t, dt, 0, &mut ev, &mut te, &mut early, &mut last) }
    };
    let state_vrs: Vec<u32> = (0..N_STATES)
        .map(|i| structure::state_variable(i).vr)
        .collect();
    let me = Fmu3::ready(true, &setup);
    let cs = Fmu3::ready(false, &setup);
    let mut x = [0.0; N_STATES];
    for k in 0..20_000 {
        x = rk4(&me, k as f64 * h, &x);
    }
    for k in 0..2000 {
        cs.ok(step(&cs, k as f64 * 1e-3, 1e-3));
    }
    let y = cs.reals(&state_vrs);
    let range = y.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let worst = x
        .iter()
        .zip(&y)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0f64, f64::max);
    eprintln!("tractor-semitrailer, FMI 3.0: host RK4 vs Co-Simulation after 2 s: max |dx| = {worst:.2e} (range {range:.3})");
    assert!(range > 1e-3 && worst < 1e-9 * range, "{x:?} vs {y:?}");

    let lift = [
        ("vehicle", 2.0),
        ("fill", 0.7),
        ("steer", 0.09),
        ("stop_on_wheel_lift", 1.0),
    ];
    let cs = Fmu3::ready(false, &lift);
    let n_cs = (0..40_000)
        .find(|k| {
            let s = step(&cs, *k as f64 * h, h);
            cs.boolean("wheel_lift") == 1 && s == Fmi3Status::Discard
        })
        .expect("Co-Simulation: no wheel lift within 4 s")
        + 1;
    let me = Fmu3::ready(true, &lift);
    let mut x = [0.0; N_STATES];
    let mut n_me = 0;
    for k in 0..40_000 {
        x = rk4(&me, k as f64 * h, &x);
        if me.indicators().iter().any(|z| *z <= 0.0) {
            n_me = k + 1;
            break;
        }
    }
    eprintln!("tractor-semitrailer, FMI 3.0: wheel lift in the Co-Simulation step ending at {:.4} s, indicator crossing in the Model Exchange step ending at {:.4} s", n_cs as f64 * h, n_me as f64 * h);
    assert_eq!(n_me, n_cs);
    assert_eq!(me.boolean("wheel_lift"), 0, "held until the event");
    let before = (me.derivatives(), me.indicators(), me.reals(&state_vrs));
    let mut s: Fmi3FmuState = ptr::null_mut();
    me.ok(unsafe { fmi3GetFMUState(me.c, &mut s) });
    let mut n = 0;
    me.ok(unsafe { fmi3SerializedFMUStateSize(me.c, s, &mut n) });
    let mut bytes = vec![0u8; n];
    me.ok(unsafe { fmi3SerializeFMUState(me.c, s, bytes.as_mut_ptr(), n) });
    me.ok(unsafe { fmi3FreeFMUState(me.c, &mut s) });
    me.ok(unsafe { fmi3EnterEventMode(me.c) });
    assert!(me.update(), "stop_on_wheel_lift: terminateSimulation");
    assert_eq!(me.boolean("wheel_lift"), 1);
    let g = Fmu3::ready(true, &[]);
    let mut t: Fmi3FmuState = ptr::null_mut();
    g.ok(unsafe { fmi3DeserializeFMUState(g.c, bytes.as_ptr(), n, &mut t) });
    g.ok(unsafe { fmi3SetFMUState(g.c, t) });
    g.ok(unsafe { fmi3FreeFMUState(g.c, &mut t) });
    let mut xs = [f64::NAN; N_STATES];
    g.ok(unsafe { fmi3GetContinuousStates(g.c, xs.as_mut_ptr(), N_STATES) });
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&xs), bits(&x));
    assert_eq!(bits(&g.derivatives()), bits(&before.0));
    assert_eq!(bits(&g.indicators()), bits(&before.1));
    assert_eq!(bits(&g.reals(&state_vrs)), bits(&before.2));
    assert_eq!(
        g.boolean("wheel_lift"),
        0,
        "the state was taken before the event"
    );
}
