//! Model Exchange through the exported functions: the call table of FMI 2.0 section 3.2.3, the
//! wheel-lift event indicators and event iteration, FMU states in continuous-time mode, and the
//! exact directional derivatives. The independent facts: a derivative of a smooth function equals
//! its central difference to O(h^2) (the directional derivatives are automatic differentiation,
//! the differences plain evaluations of fmi2GetDerivatives and fmi2GetReal); the event indicators
//! are 1 -+ LTR with the LTR that fmi2GetReal reports; a restored state gives back the same
//! derivatives bit for bit. For the tractor-semitrailer: a host's RK4 on fmi2GetDerivatives
//! reaches the states of the Co-Simulation FMU, whose exponential ETDRK4 stepper is another
//! integrator of the same equations; the first indicator to cross zero does so in the
//! Co-Simulation step that first reports wheel lift, on the same axle.

mod common;

use std::ffi::CString;
use std::ptr;

use common::{callbacks, Log};
use tanker_slosh::fmi2::api::*;
use tanker_slosh::fmi2::structure::{self, N_EVENT_INDICATORS, N_STATES};
use tanker_slosh::fmi2::types::*;
use tanker_slosh::fmi2::variables::{by_name, Slot, Type, VARIABLES};

struct Me {
    c: Fmi2Component,
    log: Box<Log>,
    _cb: Box<Fmi2CallbackFunctions>,
}

impl Drop for Me {
    fn drop(&mut self) {
        unsafe { fmi2FreeInstance(self.c) };
    }
}

fn vr(name: &str) -> u32 {
    by_name(name).unwrap_or_else(|| panic!("{name}")).vr
}

impl Me {
    fn new(ty: i32) -> Self {
        let log = Box::new(Log::default());
        let cb = Box::new(callbacks(&log));
        let n = CString::new("me").unwrap();
        let g = CString::new(tanker_slosh::fmi2::guid()).unwrap();
        let c = unsafe {
            fmi2Instantiate(
                n.as_ptr(),
                ty,
                g.as_ptr(),
                c"file:///tmp/TankerSlosh/resources".as_ptr(),
                &*cb,
                0,
                1,
            )
        };
        assert!(!c.is_null());
        Me { c, log, _cb: cb }
    }
    /// An instance of interface `ty` after initialization with `setup`.
    fn initialized(ty: i32, setup: &[(&str, f64)]) -> Self {
        let f = Self::new(ty);
        assert_eq!(
            unsafe { fmi2SetupExperiment(f.c, 0, 0.0, 0.0, 0, 0.0) },
            Fmi2Status::Ok
        );
        for (n, v) in setup {
            f.set(n, *v);
        }
        assert_eq!(unsafe { fmi2EnterInitializationMode(f.c) }, Fmi2Status::Ok);
        assert_eq!(unsafe { fmi2ExitInitializationMode(f.c) }, Fmi2Status::Ok);
        f
    }
    /// A Model Exchange instance after initialization with `setup`, in continuous-time mode.
    fn ready(setup: &[(&str, f64)]) -> Self {
        let f = Self::initialized(FMI2_MODEL_EXCHANGE, setup);
        let mut ev = event_info();
        assert_eq!(
            unsafe { fmi2NewDiscreteStates(f.c, &mut ev) },
            Fmi2Status::Ok
        );
        assert_eq!(unsafe { fmi2EnterContinuousTimeMode(f.c) }, Fmi2Status::Ok);
        f
    }
    fn set(&self, name: &str, v: f64) {
        let r = vr(name);
        let s = match by_name(name).unwrap().ty {
            Type::Real => unsafe { fmi2SetReal(self.c, &r, 1, &v) },
            Type::Boolean => unsafe { fmi2SetBoolean(self.c, &r, 1, &(v as i32)) },
            _ => unsafe { fmi2SetInteger(self.c, &r, 1, &(v as i32)) },
        };
        assert_eq!(s, Fmi2Status::Ok, "{name} = {v}: {}", self.last());
    }
    fn real(&self, name: &str) -> f64 {
        let mut v = f64::NAN;
        assert_eq!(
            unsafe { fmi2GetReal(self.c, &vr(name), 1, &mut v) },
            Fmi2Status::Ok,
            "{}",
            self.last()
        );
        v
    }
    fn states(&self, x: &[f64; N_STATES]) {
        assert_eq!(
            unsafe { fmi2SetContinuousStates(self.c, x.as_ptr(), N_STATES) },
            Fmi2Status::Ok,
            "{}",
            self.last()
        );
    }
    fn derivatives(&self) -> [f64; N_STATES] {
        let mut d = [f64::NAN; N_STATES];
        assert_eq!(
            unsafe { fmi2GetDerivatives(self.c, d.as_mut_ptr(), N_STATES) },
            Fmi2Status::Ok,
            "{}",
            self.last()
        );
        d
    }
    /// The bytes of the FMU state `s` of this instance ([`common::serialized`]).
    fn serialized(&self, s: Fmi2FmuState) -> Vec<u8> {
        common::serialized(self.c, s)
    }
    /// fmi2DeSerializeFMUstate of `bytes` into this instance ([`common::deserialized`]).
    fn deserialized(&self, bytes: &[u8]) -> (Fmi2Status, Fmi2FmuState) {
        common::deserialized(self.c, bytes)
    }
    fn last(&self) -> String {
        self.log
            .msgs
            .lock()
            .unwrap()
            .last()
            .map(|m| m.text.clone())
            .unwrap_or_default()
    }
}

/// The host's state vector with the single unit's six states `x` (the others, unused, 0).
fn unit(x: [f64; 6]) -> [f64; N_STATES] {
    let mut s = [0.0; N_STATES];
    s[..6].copy_from_slice(&x);
    s
}

fn event_info() -> Fmi2EventInfo {
    Fmi2EventInfo {
        new_discrete_states_needed: 9,
        terminate_simulation: 9,
        nominals_of_continuous_states_changed: 9,
        values_of_continuous_states_changed: 9,
        next_event_time_defined: 9,
        next_event_time: 0.0,
    }
}

/// The unknowns of the directional derivatives: der(...) and every Real output.
fn unknowns() -> Vec<u32> {
    VARIABLES
        .iter()
        .filter(|v| matches!(v.slot, Slot::Derivative(_) | Slot::Output(_)))
        .map(|v| v.vr)
        .collect()
}

/// der(...) then the Real outputs at the instance's current states and inputs.
fn values(f: &Me) -> Vec<f64> {
    let u = unknowns();
    let mut v = vec![f64::NAN; u.len()];
    assert_eq!(
        unsafe { fmi2GetReal(f.c, u.as_ptr(), u.len(), v.as_mut_ptr()) },
        Fmi2Status::Ok,
        "{}",
        f.last()
    );
    v
}

const INPUTS: [&str; 7] = [
    "steer", "a_y", "fill", "fill_1", "fill_2", "fill_3", "fill_4",
];

/// Every column of the Jacobian (24 states, seven inputs) from fmi2GetDirectionalDerivative
/// against central differences of fmi2GetDerivatives / fmi2GetReal, in every mode, for both
/// vehicles (the single unit's: automatic differentiation; the tractor-semitrailer's: a
/// fourth-order difference quotient inside the FMU, against the host's second-order one at
/// another step).
#[test]
fn directional_derivatives_equal_central_differences() {
    let mut seed = 0x9e37_79b9_7f4a_7c15u64;
    let mut rnd = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed % 2_000_001) as f64 / 1_000_000.0 - 1.0
    };
    let u = unknowns();
    let mut worst = [0.0f64; 2];
    for vehicle in [1.0, 2.0] {
        for mode in [1.0, 2.0, 3.0] {
            for k in 0..3 {
                let base: Vec<f64> = [0.05, 3.0, 0.15, 0.15, 0.15, 0.15, 0.15]
                    .iter()
                    .enumerate()
                    .map(|(i, s)| if i >= 2 { 0.65 } else { 0.0 } + s * rnd())
                    .collect();
                let mut setup = vec![
                    ("vehicle", vehicle),
                    ("compartment_fills", 1.0 + (k % 2) as f64),
                    ("mode", mode),
                    ("slosh_damping_ratio", 0.05),
                ];
                setup.extend(INPUTS.iter().copied().zip(base.iter().copied()));
                let f = Me::ready(&setup);
                // The tractor-semitrailer's states smaller (its tyres lift at about 0.01 rad).
                let scale = if vehicle == 1.0 { 0.2 } else { 0.004 };
                let x: [f64; N_STATES] =
                    std::array::from_fn(|i| scale * rnd() * if i % 2 == 1 { 2.0 } else { 1.0 });
                f.states(&x);
                let knowns: Vec<u32> = (0..N_STATES)
                    .map(|i| structure::state_variable(i).vr)
                    .chain(INPUTS.iter().map(|n| vr(n)))
                    .collect();
                for (j, kn) in knowns.iter().enumerate() {
                    let mut ad = vec![f64::NAN; u.len()];
                    let one = 1.0;
                    let st = unsafe {
                        fmi2GetDirectionalDerivative(
                            f.c,
                            u.as_ptr(),
                            u.len(),
                            kn,
                            1,
                            &one,
                            ad.as_mut_ptr(),
                        )
                    };
                    assert_eq!(st, Fmi2Status::Ok, "{}", f.last());
                    let h = if vehicle == 1.0 { 1e-5 } else { 1e-6 };
                    let at = |d: f64| {
                        if j < N_STATES {
                            let mut xs = x;
                            xs[j] += d;
                            f.states(&xs);
                        } else {
                            f.set(INPUTS[j - N_STATES], base[j - N_STATES] + d);
                        }
                        values(&f)
                    };
                    let (p, m) = (at(h), at(-h));
                    let v0 = at(0.0);
                    for (i, r) in u.iter().enumerate() {
                        let cd = (p[i] - m[i]) / (2.0 * h);
                        let name = VARIABLES[*r as usize].name;
                        // O(h^2) truncation and rounding 1e-16 |f| / h, relative to the column's size.
                        let scale = 1.0 + cd.abs().max(ad[i].abs()) + v0[i].abs() * 1e-3;
                        let e = (ad[i] - cd).abs() / scale;
                        let w = &mut worst[vehicle as usize - 1];
                        *w = w.max(e);
                        assert!(
                            e < 1e-5,
                            "vehicle {vehicle} mode {mode}: d {name} / d {}: FMU {} central {cd}",
                            VARIABLES[*kn as usize].name,
                            ad[i]
                        );
                    }
                }
            }
        }
    }
    eprintln!(
        "largest |FMU - central| / (1 + |value|): single unit {:.1e}, tractor-semitrailer {:.1e}",
        worst[0], worst[1]
    );
}

/// The event indicators are 1 - LTR and 1 + LTR; wheel_lift changes only in fmi2NewDiscreteStates,
/// and with stop_on_wheel_lift that event asks to terminate.
#[test]
fn event_indicators_locate_wheel_lift_and_wheel_lift_changes_only_at_events() {
    let f = Me::ready(&[("mode", 2.0), ("a_y", 6.0), ("stop_on_wheel_lift", 1.0)]);
    let mut z = [0.0; N_EVENT_INDICATORS];
    let lift = |f: &Me| {
        let mut b = -1;
        assert_eq!(
            unsafe { fmi2GetBoolean(f.c, &vr("wheel_lift"), 1, &mut b) },
            Fmi2Status::Ok
        );
        b
    };
    // A roll angle where the LTR exceeds 1: the indicator changes sign, wheel_lift waits for the event.
    let mut x = [0.0; N_STATES];
    for phi in [0.0, 0.05, 0.1, 0.2, 0.3] {
        x[2] = phi;
        f.states(&x);
        assert_eq!(
            unsafe { fmi2GetEventIndicators(f.c, z.as_mut_ptr(), N_EVENT_INDICATORS) },
            Fmi2Status::Ok
        );
        let ltr = f.real("load_transfer_ratio");
        // The single unit's pair; the tractor-semitrailer's other axle groups and its pendulum
        // bounds are constant here.
        let mut want = [1.0; N_EVENT_INDICATORS];
        (want[0], want[1]) = (1.0 - ltr, 1.0 + ltr);
        assert_eq!(z, want);
        assert_eq!(lift(&f), 0, "wheel_lift held between events");
        if ltr.abs() >= 1.0 {
            break;
        }
    }
    assert!(
        z[0] < 0.0 || z[1] < 0.0,
        "no state with abs(LTR) >= 1 found: {z:?}"
    );
    let (mut enter, mut term) = (9, 9);
    assert_eq!(
        unsafe { fmi2CompletedIntegratorStep(f.c, 1, &mut enter, &mut term) },
        Fmi2Status::Ok
    );
    assert_eq!((enter, term), (0, 0));
    assert_eq!(unsafe { fmi2EnterEventMode(f.c) }, Fmi2Status::Ok);
    let mut ev = event_info();
    assert_eq!(
        unsafe { fmi2NewDiscreteStates(f.c, &mut ev) },
        Fmi2Status::Ok
    );
    assert_eq!(lift(&f), 1);
    assert_eq!(ev.terminate_simulation, 1);
    assert_eq!(
        (
            ev.new_discrete_states_needed,
            ev.values_of_continuous_states_changed,
            ev.next_event_time_defined
        ),
        (0, 0, 0)
    );
    assert_eq!(unsafe { fmi2Terminate(f.c) }, Fmi2Status::Ok);
}

/// The Model Exchange table: the continuous states are set only in continuous-time mode, events
/// only from event mode, and Co-Simulation's fmi2DoStep never in a Model Exchange instance.
#[test]
fn model_exchange_call_sequence() {
    let f = Me::new(FMI2_MODEL_EXCHANGE);
    let x = [0.0; N_STATES];
    let mut n = [0.0; N_STATES];
    assert_eq!(
        unsafe { fmi2GetNominalsOfContinuousStates(f.c, n.as_mut_ptr(), N_STATES) },
        Fmi2Status::Ok
    );
    assert_eq!(n, [1.0; N_STATES]);
    assert_eq!(unsafe { fmi2EnterInitializationMode(f.c) }, Fmi2Status::Ok);
    assert_eq!(
        unsafe { fmi2GetContinuousStates(f.c, n.as_mut_ptr(), N_STATES) },
        Fmi2Status::Ok
    );
    assert_eq!(n, [0.0; N_STATES], "at rest");
    assert_eq!(unsafe { fmi2ExitInitializationMode(f.c) }, Fmi2Status::Ok);
    // Event mode: states cannot be set yet.
    assert_eq!(
        unsafe { fmi2SetContinuousStates(f.c, x.as_ptr(), N_STATES) },
        Fmi2Status::Error
    );
    assert!(
        f.last().contains("illegal call sequence (state eventMode)"),
        "{}",
        f.last()
    );
    let f = Me::ready(&[]);
    assert_eq!(unsafe { fmi2SetTime(f.c, 0.5) }, Fmi2Status::Ok);
    assert_eq!(
        unsafe { fmi2SetContinuousStates(f.c, x.as_ptr(), 5) },
        Fmi2Status::Error
    );
    assert!(
        f.last().contains("nx = 5 is invalid: must be 24"),
        "{}",
        f.last()
    );
    let f = Me::ready(&[]);
    assert_eq!(unsafe { fmi2DoStep(f.c, 0.0, 0.01, 1) }, Fmi2Status::Error);
    assert!(
        f.last().contains("a Co-Simulation function"),
        "{}",
        f.last()
    );
    let f = Me::ready(&[]);
    // Parameters change in event mode, not in continuous-time mode.
    let (r, v) = (vr("speed"), 25.0);
    assert_eq!(unsafe { fmi2SetReal(f.c, &r, 1, &v) }, Fmi2Status::Error);
    let f = Me::ready(&[]);
    assert_eq!(unsafe { fmi2EnterEventMode(f.c) }, Fmi2Status::Ok);
    assert_eq!(unsafe { fmi2SetReal(f.c, &r, 1, &v) }, Fmi2Status::Ok);
}

/// An FMU state taken in continuous-time mode restores the host's time and states exactly, in the
/// same instance and, serialized, in another; a Co-Simulation instance refuses it.
#[test]
fn fmu_state_in_continuous_time_mode_round_trips() {
    let f = Me::ready(&[("steer", 0.04)]);
    let x = unit([0.01, 0.05, 0.02, -0.03, 0.1, 0.2]);
    assert_eq!(unsafe { fmi2SetTime(f.c, 1.25) }, Fmi2Status::Ok);
    f.states(&x);
    let want = f.derivatives();
    let mut s: Fmi2FmuState = ptr::null_mut();
    assert_eq!(unsafe { fmi2GetFMUstate(f.c, &mut s) }, Fmi2Status::Ok);
    f.states(&[0.0; N_STATES]);
    assert_ne!(f.derivatives(), want);
    assert_eq!(unsafe { fmi2SetFMUstate(f.c, s) }, Fmi2Status::Ok);
    assert_eq!(f.derivatives(), want);
    let mut got = [0.0; N_STATES];
    assert_eq!(
        unsafe { fmi2GetContinuousStates(f.c, got.as_mut_ptr(), N_STATES) },
        Fmi2Status::Ok
    );
    assert_eq!(got, x);
    let bytes = f.serialized(s);
    let g = Me::ready(&[]);
    let (st, mut t) = g.deserialized(&bytes);
    assert_eq!(st, Fmi2Status::Ok);
    assert_eq!(unsafe { fmi2SetFMUstate(g.c, t) }, Fmi2Status::Ok);
    assert_eq!(g.derivatives(), want);
    assert_eq!(g.real("steer"), 0.04);
    let cs = Me::new(FMI2_CO_SIMULATION);
    assert_eq!(cs.deserialized(&bytes).0, Fmi2Status::Error);
    assert!(
        cs.last().contains("continuousTimeMode of Model Exchange"),
        "{}",
        cs.last()
    );
    unsafe {
        fmi2FreeFMUstate(f.c, &mut s);
        fmi2FreeFMUstate(g.c, &mut t);
    }
}

/// The discrete output `valid` changes only at events (FMI 2.0 section 3.2.3), so an FMU state
/// taken between events must carry the value decided at the last event, not the one of the
/// current states: a roll angle of 0.3 rad (past the 0.15 rad limit of docs/limits.md) decided at
/// an event makes `valid` false; states back at rest keep it false until the next event, in the
/// instance and in a fresh instance that restores the serialized state.
#[test]
fn held_valid_travels_with_the_serialized_state() {
    let a = Me::ready(&[]);
    let valid = |m: &Me| {
        let mut v = 9;
        assert_eq!(
            unsafe { fmi2GetBoolean(m.c, &vr("valid"), 1, &mut v) },
            Fmi2Status::Ok
        );
        v
    };
    a.states(&unit([0.0, 0.0, 0.3, 0.0, 0.0, 0.0]));
    assert_eq!(unsafe { fmi2EnterEventMode(a.c) }, Fmi2Status::Ok);
    let mut ev = event_info();
    assert_eq!(
        unsafe { fmi2NewDiscreteStates(a.c, &mut ev) },
        Fmi2Status::Ok
    );
    assert_eq!(unsafe { fmi2EnterContinuousTimeMode(a.c) }, Fmi2Status::Ok);
    a.states(&[0.0; N_STATES]);
    assert_eq!(valid(&a), 0, "held since the event");

    let mut s: Fmi2FmuState = ptr::null_mut();
    assert_eq!(unsafe { fmi2GetFMUstate(a.c, &mut s) }, Fmi2Status::Ok);
    let bytes = a.serialized(s);
    unsafe { fmi2FreeFMUstate(a.c, &mut s) };

    let b = Me::new(FMI2_MODEL_EXCHANGE);
    let (st, mut t) = b.deserialized(&bytes);
    assert_eq!(st, Fmi2Status::Ok, "{}", b.last());
    assert_eq!(unsafe { fmi2SetFMUstate(b.c, t) }, Fmi2Status::Ok);
    unsafe { fmi2FreeFMUstate(b.c, &mut t) };
    assert_eq!(valid(&b), 0, "restored from the serialized state");
    // The next event decides it again from the states (at rest: valid).
    assert_eq!(unsafe { fmi2EnterEventMode(b.c) }, Fmi2Status::Ok);
    assert_eq!(
        unsafe { fmi2NewDiscreteStates(b.c, &mut ev) },
        Fmi2Status::Ok
    );
    assert_eq!(valid(&b), 1);
}

// ---- The tractor-semitrailer in Model Exchange -------------------------------------------------

/// A Co-Simulation instance after initialization with `setup`.
fn co_simulation(setup: &[(&str, f64)]) -> Me {
    Me::initialized(FMI2_CO_SIMULATION, setup)
}

impl Me {
    /// fmi2CompletedIntegratorStep after a host's step; when it asks for event mode, the event
    /// iteration and back to continuous-time mode. Returns whether it asked.
    fn completed_step(&self) -> bool {
        let (mut enter, mut term) = (9, 9);
        assert_eq!(
            unsafe { fmi2CompletedIntegratorStep(self.c, 1, &mut enter, &mut term) },
            Fmi2Status::Ok
        );
        assert_eq!(term, 0);
        if enter == 0 {
            return false;
        }
        assert_eq!(unsafe { fmi2EnterEventMode(self.c) }, Fmi2Status::Ok);
        let mut ev = event_info();
        assert_eq!(
            unsafe { fmi2NewDiscreteStates(self.c, &mut ev) },
            Fmi2Status::Ok
        );
        assert_eq!(
            unsafe { fmi2EnterContinuousTimeMode(self.c) },
            Fmi2Status::Ok
        );
        true
    }

    fn reals(&self, vrs: &[u32]) -> Vec<f64> {
        let mut v = vec![f64::NAN; vrs.len()];
        assert_eq!(
            unsafe { fmi2GetReal(self.c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr()) },
            Fmi2Status::Ok,
            "{}",
            self.last()
        );
        v
    }
    fn indicators(&self) -> [f64; N_EVENT_INDICATORS] {
        let mut z = [f64::NAN; N_EVENT_INDICATORS];
        assert_eq!(
            unsafe { fmi2GetEventIndicators(self.c, z.as_mut_ptr(), N_EVENT_INDICATORS) },
            Fmi2Status::Ok,
            "{}",
            self.last()
        );
        z
    }
    fn continuous_states(&self) -> [f64; N_STATES] {
        let mut x = [f64::NAN; N_STATES];
        assert_eq!(
            unsafe { fmi2GetContinuousStates(self.c, x.as_mut_ptr(), N_STATES) },
            Fmi2Status::Ok,
            "{}",
            self.last()
        );
        x
    }
    fn boolean(&self, name: &str) -> i32 {
        let mut b = 9;
        assert_eq!(
            unsafe { fmi2GetBoolean(self.c, &vr(name), 1, &mut b) },
            Fmi2Status::Ok
        );
        b
    }
    fn step(&self, t: f64, h: f64) -> Fmi2Status {
        unsafe { fmi2DoStep(self.c, t, h, 1) }
    }
}

/// One classical RK4 step of the host through fmi2SetTime/fmi2SetContinuousStates/
/// fmi2GetDerivatives.
fn rk4(f: &Me, t: f64, x: &[f64; N_STATES], h: f64) -> [f64; N_STATES] {
    common::rk4_step(t, x, h, |t, x| {
        assert_eq!(unsafe { fmi2SetTime(f.c, t) }, Fmi2Status::Ok);
        f.states(x);
        f.derivatives()
    })
}

fn state_vrs() -> Vec<u32> {
    (0..N_STATES)
        .map(|i| structure::state_variable(i).vr)
        .collect()
}

/// The tractor-semitrailer's step steer (road-wheel angle 0.004 rad at 20 m/s, sloshing liquid
/// with individual fills): a host's fixed-step classical RK4 at h = 0.1 ms on fmi2GetDerivatives
/// against the Co-Simulation FMU, whose exponential ETDRK4 stepper (1 ms internal steps, the stiff
/// linear part exact) is an independent integration of the same equations. All 24 states and the
/// articulated outputs agree every 0.1 s over 3 s to 1e-9 of each quantity's range over the run
/// (measured: 8.0e-11, unsprung_roll_rate_2).
#[test]
fn articulated_host_rk4_equals_co_simulation() {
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
    let me = Me::ready(&setup);
    let cs = co_simulation(&setup);
    let mut watch = state_vrs();
    watch.extend(
        [
            "load_transfer_ratio_1",
            "load_transfer_ratio_2",
            "load_transfer_ratio_3",
            "trailer_yaw_rate",
            "trailer_lateral_acceleration",
            "lateral_acceleration",
            "slosh_force",
            "slosh_moment",
        ]
        .iter()
        .map(|n| vr(n)),
    );
    let mut x = me.continuous_states();
    assert_eq!(x, [0.0; N_STATES], "at rest");
    let h = 1e-4;
    let (mut me_rows, mut cs_rows) = (Vec::new(), Vec::new());
    for k in 0..30 {
        let t0 = 0.1 * k as f64;
        for j in 0..1000 {
            x = rk4(&me, t0 + j as f64 * h, &x, h);
        }
        assert_eq!(unsafe { fmi2SetTime(me.c, t0 + 0.1) }, Fmi2Status::Ok);
        me.states(&x);
        // Every state variable reads back the host's state bit for bit (the sideslip too, which
        // the model holds as v_1 = beta V).
        let back = me.reals(&state_vrs());
        for (i, (a, b)) in back.iter().zip(&x).enumerate() {
            assert_eq!(
                a.to_bits(),
                b.to_bits(),
                "state {i} ({})",
                structure::STATE_NAMES[i]
            );
        }
        me_rows.push(me.reals(&watch));
        for j in 0..100 {
            assert_eq!(
                cs.step(t0 + j as f64 * 1e-3, 1e-3),
                Fmi2Status::Ok,
                "{}",
                cs.last()
            );
        }
        cs_rows.push(cs.reals(&watch));
    }
    let mut worst = (0.0f64, "");
    for (c, r) in watch.iter().enumerate() {
        let name = VARIABLES[*r as usize].name;
        let range = cs_rows.iter().fold(0.0f64, |m, row| m.max(row[c].abs()));
        assert!(range > 0.0, "{name} moves");
        let d = me_rows
            .iter()
            .zip(&cs_rows)
            .fold(0.0f64, |m, (a, b)| m.max((a[c] - b[c]).abs()));
        if d / range > worst.0 {
            worst = (d / range, name);
        }
    }
    eprintln!(
        "tractor-semitrailer: host RK4 (0.1 ms) vs Co-Simulation ETDRK4 (1 ms), 3 s: largest difference {:.2e} of the range ({})",
        worst.0, worst.1
    );
    assert!(worst.0 < 1e-9, "{worst:?}");
}

/// Wheel lift of the tractor-semitrailer (a 0.09 rad road-wheel step at 20 m/s, fill 0.7): the
/// host integrates fmi2GetDerivatives with RK4 at 0.1 ms and watches the six event indicators; the
/// first to cross zero does so inside the 0.1 ms Co-Simulation step that first reports wheel_lift,
/// on the axle whose load_transfer_ratio_i the Co-Simulation run finds at +-1. The event update
/// there sets wheel_lift and, with stop_on_wheel_lift, terminateSimulation.
#[test]
fn articulated_event_indicators_cross_where_co_simulation_reports_wheel_lift() {
    let setup = [
        ("vehicle", 2.0),
        ("fill", 0.7),
        ("steer", 0.09),
        ("stop_on_wheel_lift", 1.0),
    ];
    let me = Me::ready(&setup);
    let cs = co_simulation(&setup);
    let h = 1e-4;
    // Co-Simulation: the first step that reports the lift, and which axle.
    let ltr_vrs: Vec<u32> = (1..=3)
        .map(|i| vr(&format!("load_transfer_ratio_{i}")))
        .collect();
    let mut n_cs = None;
    for k in 0..40_000 {
        let s = cs.step(k as f64 * h, h);
        if cs.boolean("wheel_lift") == 1 {
            assert_eq!(s, Fmi2Status::Discard, "stop_on_wheel_lift");
            n_cs = Some(k + 1);
            break;
        }
        assert_eq!(s, Fmi2Status::Ok, "{}", cs.last());
    }
    let n_cs = n_cs.expect("Co-Simulation: no wheel lift within 4 s");
    let ltr = cs.reals(&ltr_vrs);
    let axle = ltr
        .iter()
        .position(|l| l.abs() == 1.0)
        .expect("an axle at +-1");
    let sign = ltr[axle];
    // Model Exchange: the host's RK4 with a zero-crossing check after each step.
    let mut x = me.continuous_states();
    let mut z = me.indicators();
    assert_eq!(z[..6], [1.0; 6], "at rest");
    let mut crossing = None;
    for k in 0..40_000 {
        let t = k as f64 * h;
        let xn = rk4(&me, t, &x, h);
        assert_eq!(unsafe { fmi2SetTime(me.c, t + h) }, Fmi2Status::Ok);
        me.states(&xn);
        let zn = me.indicators();
        if let Some(i) = (0..N_EVENT_INDICATORS).find(|i| zn[*i] <= 0.0) {
            // Linear interpolation of the indicator inside the step.
            let tc = t + h * z[i] / (z[i] - zn[i]);
            crossing = Some((k + 1, i, tc));
            assert_eq!(me.boolean("wheel_lift"), 0, "held until the event");
            break;
        }
        (x, z) = (xn, zn);
    }
    let (n_me, i, tc) = crossing.expect("Model Exchange: no indicator crossed zero within 4 s");
    eprintln!(
        "tractor-semitrailer wheel lift: Co-Simulation step ({:.4}, {:.4}] s, axle {} at {sign}; \
         Model Exchange indicator {} crosses at {tc:.6} s",
        (n_cs - 1) as f64 * h,
        n_cs as f64 * h,
        axle + 1,
        i + 1
    );
    assert_eq!(n_me, n_cs, "the same 0.1 ms step");
    assert_eq!(
        i,
        2 * axle + usize::from(sign < 0.0),
        "the same axle and side"
    );
    assert!(tc > (n_cs - 1) as f64 * h && tc <= n_cs as f64 * h);
    assert_eq!(unsafe { fmi2EnterEventMode(me.c) }, Fmi2Status::Ok);
    let mut ev = event_info();
    assert_eq!(
        unsafe { fmi2NewDiscreteStates(me.c, &mut ev) },
        Fmi2Status::Ok
    );
    assert_eq!(me.boolean("wheel_lift"), 1);
    assert_eq!(ev.terminate_simulation, 1);
}

/// The tractor-semitrailer's pendulum bound in Model Exchange (docs/limits.md): at a steering-wheel
/// step of 1.6 rad (20 m/s, fill 0.5; issue 30's case, where the liquid once circled its tank) the
/// host integrates fmi2GetDerivatives with RK4 at 0.1 ms and watches the four pendulum-bound
/// indicators (pi/2)^2 - theta_c^2. The first to cross zero does so inside the 0.1 ms step that
/// Co-Simulation refuses with fmi2Discard (the step that would end past pi/2), for the same
/// compartment; the event update there asks the host to terminate and says why (a message of
/// status warning).
#[test]
fn articulated_pendulum_bound_ends_model_exchange_where_co_simulation_stops() {
    use tanker_slosh::fmu::structure::N_BOUND_INDICATORS;
    let setup = [("vehicle", 2.0), ("fill", 0.5), ("steer", 1.6)];
    let me = Me::ready(&setup);
    let cs = co_simulation(&setup);
    let h = 1e-4;
    let mut n_cs = None;
    for k in 0..100_000 {
        let s = cs.step(k as f64 * h, h);
        if s == Fmi2Status::Discard {
            assert!(cs.last().contains("past its bound pi/2"), "{}", cs.last());
            n_cs = Some(k + 1);
            break;
        }
        assert!(
            matches!(s, Fmi2Status::Ok | Fmi2Status::Warning),
            "{}",
            cs.last()
        );
    }
    let n_cs = n_cs.expect("Co-Simulation: the pendulum bound within 10 s");
    let compartment = (1..=4)
        .find(|c| cs.last().contains(&format!("compartment {c} ")))
        .expect("the message names the compartment");
    let first = N_EVENT_INDICATORS - N_BOUND_INDICATORS;
    let mut x = me.continuous_states();
    let mut z = me.indicators();
    assert!(
        z[first..].iter().all(|z| *z > 0.0),
        "inside the bound at rest"
    );
    let mut crossing = None;
    for k in 0..n_cs + 10 {
        let t = k as f64 * h;
        let xn = rk4(&me, t, &x, h);
        assert_eq!(unsafe { fmi2SetTime(me.c, t + h) }, Fmi2Status::Ok);
        me.states(&xn);
        let zn = me.indicators();
        if let Some(i) = (first..N_EVENT_INDICATORS).find(|i| zn[*i] <= 0.0) {
            crossing = Some((k + 1, i - first + 1, t + h * z[i] / (z[i] - zn[i])));
            break;
        }
        (x, z) = (xn, zn);
    }
    let (n_me, c, tc) = crossing.expect("Model Exchange: no pendulum-bound indicator crossed");
    eprintln!(
        "tractor-semitrailer pendulum bound: Co-Simulation refuses the step ({:.4}, {:.4}] s, \
         compartment {compartment}; Model Exchange indicator of compartment {c} crosses at {tc:.6} s",
        (n_cs - 1) as f64 * h,
        n_cs as f64 * h
    );
    assert_eq!(
        (n_me, c),
        (n_cs, compartment),
        "the same 0.1 ms step and compartment"
    );
    assert_eq!(unsafe { fmi2EnterEventMode(me.c) }, Fmi2Status::Ok);
    let mut ev = event_info();
    assert_eq!(
        unsafe { fmi2NewDiscreteStates(me.c, &mut ev) },
        Fmi2Status::Ok,
        "{}",
        me.last()
    );
    assert_eq!(ev.terminate_simulation, 1);
    assert!(
        me.last()
            .contains(&format!("compartment {c}'s pendulum angle"))
            && me.last().contains("terminateSimulation"),
        "{}",
        me.last()
    );
}

/// The bad-input rules of Co-Simulation hold in Model Exchange for the tractor-semitrailer: a fill
/// outside [0, 1], a non-finite input or state is refused with the variable, value and limit
/// named, and the last good values stay (the same inputs, states, derivatives and outputs read
/// afterwards, bit for bit).
#[test]
fn articulated_bad_input_refused_in_model_exchange() {
    let setup = [
        ("vehicle", 2.0),
        ("compartment_fills", 2.0),
        ("steer", 0.02),
    ];
    let x: [f64; N_STATES] = std::array::from_fn(|i| 1e-3 * ((i % 5) as f64 - 2.0));
    let reals: Vec<u32> = VARIABLES
        .iter()
        .filter(|v| v.ty == Type::Real)
        .map(|v| v.vr)
        .collect();
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    let cases: [(&str, f64, &str); 5] = [
        ("fill_2", 1.5, "fill_2 = 1.5 is invalid"),
        ("fill_4", -0.1, "fill_4 = -0.1 is invalid"),
        ("steer", f64::NAN, "steer = NaN is invalid: must be finite"),
        ("a_y", f64::INFINITY, "a_y = inf is invalid: must be finite"),
        (
            "roll_rate_1",
            f64::NAN,
            "x[7] (roll_rate_1) = NaN is invalid: must be finite",
        ),
    ];
    for (name, v, says) in cases {
        let f = Me::ready(&setup);
        f.states(&x);
        let want = f.reals(&reals);
        let status = if name == "roll_rate_1" {
            let mut bad = x;
            bad[7] = v;
            unsafe { fmi2SetContinuousStates(f.c, bad.as_ptr(), N_STATES) }
        } else {
            unsafe { fmi2SetReal(f.c, &vr(name), 1, &v) }
        };
        assert_eq!(status, Fmi2Status::Error, "{name} = {v}");
        assert!(f.last().contains(says), "{name}: {}", f.last());
        assert_eq!(
            bits(&f.reals(&reals)),
            bits(&want),
            "{name}: last good values kept"
        );
    }
    // A fixed parameter is refused after initialization (here in event mode), as in Co-Simulation.
    let f = Me::ready(&setup);
    assert_eq!(unsafe { fmi2EnterEventMode(f.c) }, Fmi2Status::Ok);
    assert_eq!(
        unsafe { fmi2SetInteger(f.c, &vr("vehicle"), 1, &1) },
        Fmi2Status::Error
    );
    assert!(f.last().contains("fixed parameter"), "{}", f.last());
    // Before initialization the vehicle is a parameter of Model Exchange like any other.
    let g = Me::new(FMI2_MODEL_EXCHANGE);
    assert_eq!(
        unsafe { fmi2SetInteger(g.c, &vr("vehicle"), 1, &2) },
        Fmi2Status::Ok,
        "{}",
        g.last()
    );
}

/// An FMU state of a tractor-semitrailer Model Exchange instance in continuous-time mode restores
/// the host's time and all 24 states bit for bit (the sideslip state too, which the model holds as
/// v_1 = beta V), with the same derivatives, event indicators and outputs, in the same instance
/// and, serialized, in a fresh one; a Co-Simulation instance refuses it.
#[test]
fn articulated_fmu_state_round_trips_bit_for_bit() {
    let f = Me::ready(&[
        ("vehicle", 2.0),
        ("compartment_fills", 2.0),
        ("fill_3", 0.45),
        ("slosh_damping_ratio", 0.1),
        ("steer", 0.03),
    ]);
    let mut seed = 0x1234_5678_9abc_def1u64;
    let mut rnd = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed % 2_000_001) as f64 / 1_000_000.0 - 1.0
    };
    let x: [f64; N_STATES] = std::array::from_fn(|_| 0.004 * rnd());
    assert_eq!(unsafe { fmi2SetTime(f.c, 1.25) }, Fmi2Status::Ok);
    f.states(&x);
    let all: Vec<u32> = VARIABLES
        .iter()
        .filter(|v| v.ty == Type::Real)
        .map(|v| v.vr)
        .collect();
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    let snap = |m: &Me| {
        let mut v = m.continuous_states().to_vec();
        v.extend(m.derivatives());
        v.extend(m.indicators());
        v.extend(m.reals(&all));
        bits(&v)
    };
    let want = snap(&f);
    assert_eq!(bits(&f.continuous_states()), bits(&x));
    let mut s: Fmi2FmuState = ptr::null_mut();
    assert_eq!(unsafe { fmi2GetFMUstate(f.c, &mut s) }, Fmi2Status::Ok);
    f.states(&[0.002; N_STATES]);
    assert_eq!(unsafe { fmi2SetTime(f.c, 3.0) }, Fmi2Status::Ok);
    assert_ne!(snap(&f), want);
    assert_eq!(unsafe { fmi2SetFMUstate(f.c, s) }, Fmi2Status::Ok);
    assert_eq!(snap(&f), want, "restored in the same instance");
    let bytes = f.serialized(s);
    // A fresh instance with the defaults (vehicle = single_unit) takes everything from the state.
    let g = Me::ready(&[]);
    let (st, mut t) = g.deserialized(&bytes);
    assert_eq!(st, Fmi2Status::Ok, "{}", g.last());
    assert_eq!(unsafe { fmi2SetFMUstate(g.c, t) }, Fmi2Status::Ok);
    assert_eq!(snap(&g), want, "restored from the serialized state");
    let mut vehicle = 0;
    assert_eq!(
        unsafe { fmi2GetInteger(g.c, &vr("vehicle"), 1, &mut vehicle) },
        Fmi2Status::Ok
    );
    assert_eq!(vehicle, 2);
    let cs = Me::new(FMI2_CO_SIMULATION);
    assert_eq!(cs.deserialized(&bytes).0, Fmi2Status::Error);
    unsafe {
        fmi2FreeFMUstate(f.c, &mut s);
        fmi2FreeFMUstate(g.c, &mut t);
    }
}

// ---- The single unit with magic_formula tyres (bilateral contact) in Model Exchange ----------

/// The core's wheel-lift model of the FMU's default configuration in `mode` with magic_formula
/// tyres on a road of friction `friction`, bilateral contact, at the host's six states `x` and
/// the inputs (steer, a_y, fill), in its contact phase.
fn magic_formula_core(
    mode: tanker_slosh::Mode,
    friction: f64,
    x: &[f64; N_STATES],
    (steer, a_y, fill): (f64, f64, f64),
) -> tanker_slosh::vehicle::lift::LiftModel {
    use tanker_slosh::vehicle::lift::{Drive, LiftConfig, LiftModel, Phase};
    let cfg = tanker_slosh::ModelConfig {
        mode,
        ..tanker_slosh::ModelConfig::default()
    };
    let lift = LiftConfig {
        tyres: tanker_slosh::tyre::Tyres::MagicFormula,
        road_friction: friction,
        ..LiftConfig::default()
    };
    let mut m = LiftModel::new(cfg, lift, fill).unwrap();
    let mut s = [0.0; 8];
    s[..6].copy_from_slice(&x[..6]);
    m.set_state(
        0.0,
        s,
        Phase::Contact,
        Drive {
            steer,
            a_y,
            tilt: 0.0,
        },
    )
    .unwrap();
    m
}

/// Model Exchange takes `tyres = magic_formula` with bilateral contact: at random states and
/// inputs in modes vehicle and roll_plane, fmi2GetDerivatives (before and after the outputs are
/// read: `Plant::me_rhs` and the synced model) is the core `LiftModel::evaluate`'s derivative bit
/// for bit (the states a mode lacks zeroed, as setting them in the core does), and the outputs
/// `load_transfer_ratio` (unclipped), `lateral_acceleration`, `sliding`, the lift heights (0) and
/// the indicators 1 -+ LTR are the core's at those states. At a state past |LTR| = 1 the event
/// turns `valid` false with the wheel-lift model's reason logged, and with `stop_on_wheel_lift`
/// asks to terminate. An FMU state carries it bit for bit. Unilateral contact is still refused,
/// saying why.
#[test]
fn magic_formula_derivatives_and_outputs_are_the_lift_models() {
    use tanker_slosh::Mode;
    let mut seed = 0x51_7cc1_b727_220au64;
    let mut rnd = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed % 2_000_001) as f64 / 1_000_000.0 - 1.0
    };
    let mut slid = 0;
    for (mode, code) in [(Mode::Vehicle, 1.0), (Mode::RollPlane, 2.0)] {
        for k in 0..6 {
            let friction = [1.0, 0.5, 0.3][k % 3];
            let (steer, a_y, fill) = (0.3 * rnd(), 3.0 * rnd(), 0.6 + 0.2 * rnd());
            let f = Me::ready(&[
                ("mode", code),
                ("tyres", 2.0),
                ("road_friction", friction),
                ("steer", steer),
                ("a_y", a_y),
                ("fill", fill),
            ]);
            let x: [f64; N_STATES] = std::array::from_fn(|i| {
                if i < 6 {
                    0.1 * rnd() * (1 + i % 2) as f64
                } else {
                    0.0
                }
            });
            f.states(&x);
            let before = f.derivatives();
            let m = magic_formula_core(mode, friction, &x, (steer, a_y, fill));
            let o = m.outputs();
            let ltr = f.real("load_transfer_ratio");
            let after = f.derivatives();
            let core: Vec<u64> = m.evaluation().xdot.as_slice()[..6]
                .iter()
                .map(|v| v.to_bits())
                .collect();
            for d in [before, after] {
                let bits: Vec<u64> = d[..6].iter().map(|v| v.to_bits()).collect();
                assert_eq!(bits, core, "mode {code} k {k}");
                assert!(d[6..].iter().all(|v| *v == 0.0));
            }
            assert_eq!(ltr.to_bits(), o.load_transfer_ratio.to_bits());
            assert_eq!(
                f.real("lateral_acceleration").to_bits(),
                o.lateral_acceleration.to_bits()
            );
            for n in ["lift_height_1", "lift_height_2", "lift_height_3"] {
                assert_eq!(f.real(n), 0.0, "{n}");
            }
            assert_eq!(f.boolean("sliding") != 0, o.sliding, "mode {code} k {k}");
            assert_eq!(f.boolean("rolled_over"), 0);
            slid += usize::from(o.sliding);
            let mut want = [1.0; N_EVENT_INDICATORS];
            (want[0], want[1]) = (1.0 - ltr, 1.0 + ltr);
            assert_eq!(f.indicators(), want);
        }
    }
    assert!(slid > 0, "some state slides");
    // An FMU state in continuous-time mode carries the options and the host's states: restored
    // in the same instance and, serialized, in a fresh default one, the derivatives and outputs
    // come back bit for bit.
    let f = Me::ready(&[("tyres", 2.0), ("road_friction", 0.3), ("steer", 0.2)]);
    let x = unit([0.01, 0.05, 0.02, -0.03, 0.1, 0.2]);
    assert_eq!(unsafe { fmi2SetTime(f.c, 1.25) }, Fmi2Status::Ok);
    f.states(&x);
    let snap = |m: &Me| {
        let mut v = m.derivatives().to_vec();
        v.extend(values(m));
        v.push(f64::from(m.boolean("sliding")));
        v.iter().map(|x| x.to_bits()).collect::<Vec<_>>()
    };
    let want = snap(&f);
    let mut s: Fmi2FmuState = ptr::null_mut();
    assert_eq!(unsafe { fmi2GetFMUstate(f.c, &mut s) }, Fmi2Status::Ok);
    f.states(&[0.0; N_STATES]);
    assert_ne!(snap(&f), want);
    assert_eq!(unsafe { fmi2SetFMUstate(f.c, s) }, Fmi2Status::Ok);
    assert_eq!(snap(&f), want, "restored in the same instance");
    let bytes = f.serialized(s);
    let g = Me::ready(&[]);
    let (st, mut t) = g.deserialized(&bytes);
    assert_eq!(st, Fmi2Status::Ok, "{}", g.last());
    assert_eq!(unsafe { fmi2SetFMUstate(g.c, t) }, Fmi2Status::Ok);
    assert_eq!(snap(&g), want, "restored from the serialized state");
    unsafe {
        fmi2FreeFMUstate(f.c, &mut s);
        fmi2FreeFMUstate(g.c, &mut t);
    }
    // Past |LTR| = 1 (roll_plane, a_y = 6 m/s^2, phi = 0.3 rad): the event decides wheel_lift and
    // valid, logs the model's reason and, with stop_on_wheel_lift, asks to terminate.
    let f = Me::ready(&[
        ("mode", 2.0),
        ("tyres", 2.0),
        ("a_y", 6.0),
        ("stop_on_wheel_lift", 1.0),
    ]);
    let mut x = [0.0; N_STATES];
    x[2] = 0.3;
    f.states(&x);
    assert!(f.real("load_transfer_ratio") > 1.0);
    assert_eq!((f.boolean("wheel_lift"), f.boolean("valid")), (0, 1));
    assert_eq!(unsafe { fmi2EnterEventMode(f.c) }, Fmi2Status::Ok);
    let mut ev = event_info();
    assert_eq!(
        unsafe { fmi2NewDiscreteStates(f.c, &mut ev) },
        Fmi2Status::Ok
    );
    assert_eq!((f.boolean("wheel_lift"), f.boolean("valid")), (1, 0));
    assert_eq!(ev.terminate_simulation, 1);
    let log: Vec<String> = f
        .log
        .msgs
        .lock()
        .unwrap()
        .iter()
        .map(|m| m.text.clone())
        .collect();
    assert!(
        log.iter().any(
            |m| m.contains("the wheel-lift model leaves its range of validity")
                && m.contains("the contact is bilateral")
        ),
        "{log:?}"
    );
    // Unilateral contact: refused by name, with the reason.
    let g = Me::new(FMI2_MODEL_EXCHANGE);
    let st = unsafe { fmi2SetInteger(g.c, &vr("contact"), 1, &2) };
    assert_eq!(st, Fmi2Status::Error);
    let msg = g.last();
    assert!(
        msg.contains("contact = unilateral is invalid in Model Exchange")
            && msg.contains("new degree of freedom")
            && msg.contains("Co-Simulation"),
        "{msg}"
    );
}

/// Sets `steer` on an instance (Model Exchange: in continuous-time mode, as a host changes an
/// input between its steps).
fn set_steer(f: &Me, steer: f64) {
    let r = vr("steer");
    assert!(matches!(
        unsafe { fmi2SetReal(f.c, &r, 1, &steer) },
        Fmi2Status::Ok | Fmi2Status::Warning
    ));
}

/// A host's fixed-step RK4 on the Model Exchange derivatives with magic_formula tyres against the
/// Co-Simulation FMU with the same options (its own error-controlled solver, solver.tolerance
/// 1e-8) through a lane change, the steer held over each 10 ms: returns the largest difference
/// of each watched value over the run relative to its range, at RK4 step `h`, and the
/// Co-Simulation run's rows (watched values, then `sliding`) and the host's.
#[allow(clippy::type_complexity)]
fn magic_formula_me_against_cs(
    setup: &[(&str, f64)],
    steer: impl Fn(f64) -> f64,
    h: f64,
    watch: &[&str],
    seconds: usize,
) -> (Vec<f64>, Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let me = Me::ready(setup);
    let cs = co_simulation(setup);
    let vrs: Vec<u32> = watch.iter().map(|n| vr(n)).collect();
    let mut x = me.continuous_states();
    let (mut me_rows, mut cs_rows) = (Vec::new(), Vec::new());
    let per = (0.01 / h).round() as usize;
    for k in 0..100 * seconds {
        let t0 = 0.01 * k as f64;
        set_steer(&me, steer(t0));
        set_steer(&cs, steer(t0));
        for j in 0..per {
            x = rk4(&me, t0 + j as f64 * h, &x, h);
        }
        assert_eq!(unsafe { fmi2SetTime(me.c, t0 + 0.01) }, Fmi2Status::Ok);
        me.states(&x);
        // `sliding` is discrete: held until the step event that the host's step asks for.
        let held = me.boolean("sliding");
        if me.completed_step() {
            assert_ne!(
                me.boolean("sliding"),
                held,
                "a step event where sliding changes"
            );
        } else {
            assert_eq!(me.boolean("sliding"), held);
        }
        let mut row = me.reals(&vrs);
        row.push(f64::from(me.boolean("sliding")));
        me_rows.push(row);
        assert!(
            matches!(cs.step(t0, 0.01), Fmi2Status::Ok | Fmi2Status::Warning),
            "{}",
            cs.last()
        );
        let mut row = cs.reals(&vrs);
        row.push(f64::from(cs.boolean("sliding")));
        cs_rows.push(row);
    }
    let rel = (0..watch.len())
        .map(|i| {
            let range = cs_rows.iter().fold(0.0f64, |m, r| m.max(r[i].abs()));
            let diff = me_rows
                .iter()
                .zip(&cs_rows)
                .fold(0.0f64, |m, (a, b)| m.max((a[i] - b[i]).abs()));
            diff / range.max(1e-300)
        })
        .collect();
    (rel, me_rows, cs_rows)
}

/// The lane change of tests/fmi2_wheel_lift.rs (steer A sin(pi t) for 2 s, then 0; A = 0.2 rad at
/// the default steering ratio) with magic_formula tyres on a road of friction 0.4: the host's RK4 at
/// h = 1 ms on fmi2GetDerivatives against the Co-Simulation FMU. The six states and the outputs
/// agree every 10 ms over 4 s to 1e-8 of each value's range (measured at most 1.7e-9, roll_rate):
/// the Co-Simulation solver's tolerance is 1e-8, and RK4's own error at 1 ms is below the
/// measured difference (halving the step to 0.5 ms changes it by under 1e-11, printed); a 5%
/// error of any value would be 5e-2. An axle slides in the run (peak |LTR| 0.83, no lift), in
/// both interfaces at the same samples but at most one either side of a change.
#[test]
fn magic_formula_host_rk4_equals_co_simulation() {
    let setup = [("fill", 0.6), ("tyres", 2.0), ("road_friction", 0.4)];
    let steer = |t: f64| {
        if t < 2.0 {
            0.2 * (std::f64::consts::PI * t).sin()
        } else {
            0.0
        }
    };
    let watch = [
        "sideslip",
        "yaw_rate",
        "roll_angle",
        "roll_rate",
        "pendulum_angle",
        "pendulum_rate",
        "lateral_acceleration",
        "load_transfer_ratio",
        "slosh_force",
        "slosh_moment",
    ];
    let (rel, me_rows, cs_rows) = magic_formula_me_against_cs(&setup, steer, 1e-3, &watch, 4);
    let (fine, _, _) = magic_formula_me_against_cs(&setup, steer, 5e-4, &watch, 4);
    let peak_ltr = cs_rows.iter().fold(0.0f64, |m, r| m.max(r[7].abs()));
    let peak_ay = cs_rows.iter().fold(0.0f64, |m, r| m.max(r[6].abs()));
    eprintln!("peak |LTR| {peak_ltr:.4}, peak |a_y| {peak_ay:.4} m/s^2");
    for (i, n) in watch.iter().enumerate() {
        eprintln!(
            "{n}: |ME - CS| / range {:.2e} at h = 1 ms, {:.2e} at 0.5 ms",
            rel[i], fine[i]
        );
        assert!(rel[i] < 1e-8, "{n}: {:.3e}", rel[i]);
    }
    // The tyres leave their linear range: an axle slides in the run, in both interfaces at the
    // same samples but at most one on either side of a change.
    let flags = |rows: &[Vec<f64>]| {
        rows.iter()
            .map(|r| r[watch.len()] != 0.0)
            .collect::<Vec<_>>()
    };
    let (a, b) = (flags(&me_rows), flags(&cs_rows));
    assert!(b.iter().any(|s| *s), "the run slides");
    for k in 0..a.len() {
        if a[k] != b[k] {
            let near = |v: &[bool]| {
                v[k.saturating_sub(1)..(k + 2).min(v.len())]
                    .iter()
                    .any(|s| *s != v[k])
            };
            assert!(near(&a) || near(&b), "sliding differs at sample {k}");
        }
    }
    assert!(peak_ltr < 1.0, "no wheel lift: {peak_ltr}");
}

/// Slide, don't roll (MODEL.md 11 check 4) in Model Exchange: magic_formula tyres on a slippery
/// road (road_friction 0.3) under a slow steer ramp 0.005 rad/s (road-wheel angle, 14 s): the
/// host's RK4 (h = 1 ms) reports `sliding` and its lateral acceleration saturates, as the
/// Co-Simulation FMU does: from 10 s to 14 s the steer grows by 40% while |a_y| changes by under
/// 1% (measured 2.158 -> 2.159 m/s^2); the plateau is within 10% below the tyres' friction limit
/// sum(mu_y(F_z) F_z) / m at the static loads (2.245 m/s^2: the closed form of tyre.rs's mu_y;
/// load transfer only lowers it, PDY2 < 0), the LTR stays below 0.6 (no lift; measured 0.498),
/// `sliding` turns true at the same 10 ms sample in both (13.19 s) and stays true, and states and
/// outputs equal Co-Simulation's to 1e-8 of their range (measured 2.4e-10, the CS solver's
/// tolerance 1e-8 and RK4's error at 1 ms both below it).
#[test]
fn magic_formula_slides_on_a_slippery_road_as_in_co_simulation() {
    use tanker_slosh::tyre::TRUCK_315_80_R22_5 as TYRE;
    const STEER: f64 = 0.005;
    let setup = [("fill", 0.6), ("tyres", 2.0), ("road_friction", 0.3)];
    let watch = [
        "sideslip",
        "yaw_rate",
        "roll_angle",
        "roll_rate",
        "lateral_acceleration",
        "load_transfer_ratio",
    ];
    let (rel, me_rows, cs_rows) =
        magic_formula_me_against_cs(&setup, |t| STEER * t, 1e-3, &watch, 14);
    for (i, n) in watch.iter().enumerate() {
        eprintln!("{n}: |ME - CS| / range {:.2e}", rel[i]);
        assert!(rel[i] < 1e-8, "{n}: {:.3e}", rel[i]);
    }
    let m = magic_formula_core(
        tanker_slosh::Mode::Vehicle,
        0.3,
        &[0.0; N_STATES],
        (0.0, 0.0, 0.6),
    );
    let (_, mass, _) = m.rest_properties();
    let w = mass * tanker_slosh::G;
    // Front 1 tyre per side at l_r / L of W, rear 2 per side at l_f / L (3 m and 2 m).
    let (fz_f, fz_r) = (0.4 * w / 2.0, 0.6 * w / 4.0);
    let d = |fz: f64| TYRE.friction(fz, 0.3) * fz;
    let limit = (2.0 * d(fz_f) + 4.0 * d(fz_r)) / mass;
    let ay = |rows: &[Vec<f64>], k: usize| rows[k][4].abs();
    let n = me_rows.len();
    let (a3, a4) = (ay(&me_rows, n - 401), ay(&me_rows, n - 1));
    eprintln!(
        "|a_y| at 10 s {a3:.4}, at 14 s {a4:.4} m/s^2; friction limit {limit:.4} m/s^2; peak |LTR| {:.3}",
        me_rows.iter().fold(0.0f64, |m, r| m.max(r[5].abs()))
    );
    assert!((a4 / a3 - 1.0).abs() < 0.01, "{a3} -> {a4}: no plateau");
    assert!(a4 <= limit && a4 > 0.9 * limit, "{a4} vs {limit}");
    assert!(me_rows.iter().all(|r| r[5].abs() < 0.6), "no lift");
    // Sliding from some sample on to the end, in both interfaces.
    let sliding = |rows: &[Vec<f64>]| {
        rows.iter()
            .map(|r| r[watch.len()] != 0.0)
            .collect::<Vec<_>>()
    };
    let (a, b) = (sliding(&me_rows), sliding(&cs_rows));
    assert!(!a[0] && a[n - 1] && b[n - 1], "sliding at the end");
    let first = |v: &[bool]| v.iter().position(|s| *s).unwrap();
    eprintln!(
        "sliding from {} s (ME), {} s (CS)",
        0.01 * (first(&a) + 1) as f64,
        0.01 * (first(&b) + 1) as f64
    );
    assert!(first(&a).abs_diff(first(&b)) <= 1);
    assert!(a[first(&a)..].iter().all(|s| *s));
}

/// The directional derivatives with magic_formula tyres (a fourth-order difference quotient inside
/// the FMU, step 1e-4 along the seed: the wheel-lift model is not generic over the dual type)
/// against the host's own second-order central differences at another step (1e-5) of
/// fmi2GetDerivatives and fmi2GetReal: every column of the six states, steer, a_y and fill, in
/// modes vehicle and roll_plane, on a dry and a slippery road, to 1e-5 of the column's size (the
/// bound of the section 5 test above; measured below it, printed); and a seed along all of them at
/// once gives the sum of the columns (to 1e-7: each quotient's own rounding, about 1e-16 of the
/// values over the step 1e-4, and the Newton iteration's 1e-12 of the weight over it, about 1e-8).
#[test]
fn magic_formula_directional_derivatives_equal_central_differences() {
    let mut seed = 0x2f6b_41d9_8a3c_0e57u64;
    let mut rnd = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed % 2_000_001) as f64 / 1_000_000.0 - 1.0
    };
    let u = unknowns();
    let inputs = ["steer", "a_y", "fill"];
    let mut worst = 0.0f64;
    for mode in [1.0, 2.0] {
        for friction in [1.0, 0.3] {
            let base = [0.2 * rnd(), 3.0 * rnd(), 0.65 + 0.15 * rnd()];
            let mut setup = vec![("mode", mode), ("tyres", 2.0), ("road_friction", friction)];
            setup.extend(inputs.iter().copied().zip(base.iter().copied()));
            let f = Me::ready(&setup);
            let x: [f64; N_STATES] = std::array::from_fn(|i| {
                if i < 6 {
                    0.1 * rnd() * (1 + i % 2) as f64
                } else {
                    0.0
                }
            });
            f.states(&x);
            let knowns: Vec<u32> = (0..6)
                .map(|i| structure::state_variable(i).vr)
                .chain(inputs.iter().map(|n| vr(n)))
                .collect();
            let directional = |kn: &[u32], seed: &[f64]| {
                let mut ad = vec![f64::NAN; u.len()];
                let st = unsafe {
                    fmi2GetDirectionalDerivative(
                        f.c,
                        u.as_ptr(),
                        u.len(),
                        kn.as_ptr(),
                        kn.len(),
                        seed.as_ptr(),
                        ad.as_mut_ptr(),
                    )
                };
                assert_eq!(st, Fmi2Status::Ok, "{}", f.last());
                ad
            };
            let mut sum = vec![0.0; u.len()];
            for (j, kn) in knowns.iter().enumerate() {
                let ad = directional(std::slice::from_ref(kn), &[1.0]);
                let h = 1e-5;
                let at = |d: f64| {
                    if j < 6 {
                        let mut xs = x;
                        xs[j] += d;
                        f.states(&xs);
                    } else {
                        f.set(inputs[j - 6], base[j - 6] + d);
                    }
                    values(&f)
                };
                let (p, m) = (at(h), at(-h));
                let v0 = at(0.0);
                for (i, r) in u.iter().enumerate() {
                    let cd = (p[i] - m[i]) / (2.0 * h);
                    let scale = 1.0 + cd.abs().max(ad[i].abs()) + v0[i].abs() * 1e-3;
                    let e = (ad[i] - cd).abs() / scale;
                    worst = worst.max(e);
                    assert!(
                        e < 1e-5,
                        "mode {mode} friction {friction}: d {} / d {}: FMU {} central {cd}",
                        VARIABLES[*r as usize].name,
                        VARIABLES[*kn as usize].name,
                        ad[i]
                    );
                    sum[i] += ad[i];
                }
            }
            let all = directional(&knowns, &vec![1.0; knowns.len()]);
            for (i, r) in u.iter().enumerate() {
                assert!(
                    (all[i] - sum[i]).abs() <= 1e-7 * (1.0 + sum[i].abs()),
                    "{}: {} vs {}",
                    VARIABLES[*r as usize].name,
                    all[i],
                    sum[i]
                );
            }
        }
    }
    eprintln!("largest |FMU - central| / (1 + |value|) with magic_formula tyres: {worst:.1e}");
}

/// The tractor-semitrailer with `tyres = magic_formula` (docs/model.md 11.4), bilateral contact:
/// a 0.1 rad road-wheel step at 20 m/s on a road of friction 0.2. Co-Simulation: the axle groups
/// slide (`sliding` true), no wheel lifts, and the tractor's lateral acceleration settles within
/// the tyres' friction (0.12-0.17 g over the last 0.5 s); the same step with linear tyres lifts a
/// wheel. Model Exchange: the host's RK4 at 0.1 ms on fmi2GetDerivatives follows the
/// Co-Simulation run (states within 1e-7 of their range over 2 s, the steer stepped at 0.2 s),
/// and `sliding` changes only at the step events fmi2CompletedIntegratorStep asks for: false at
/// rest, true after the first.
#[test]
fn articulated_magic_formula_tyres_slide_in_both_interfaces() {
    let base = [
        ("vehicle", 2.0),
        ("fill", 0.6),
        ("steering_ratio", 20.0),
        ("steer", 2.0),
    ];
    let mf: Vec<(&str, f64)> = base
        .iter()
        .copied()
        .chain([("tyres", 2.0), ("road_friction", 0.2)])
        .collect();
    let run_cs = |setup: &[(&str, f64)]| {
        let cs = co_simulation(setup);
        let (mut lifted, mut slid, mut late) = (false, false, 0.0f64);
        for k in 0..2000 {
            let t = k as f64 * 1e-3;
            assert!(
                matches!(cs.step(t, 1e-3), Fmi2Status::Ok | Fmi2Status::Warning),
                "{}",
                cs.last()
            );
            lifted |= cs.boolean("wheel_lift") == 1;
            slid |= cs.boolean("sliding") == 1;
            if lifted {
                // (Linear tyres: the sloshing pendulums would reach their bound later.)
                break;
            }
            if t >= 1.5 {
                late = late.max(cs.reals(&[vr("lateral_acceleration")])[0].abs());
            }
        }
        (cs, lifted, slid, late / tanker_slosh::G)
    };
    let (_, lin_lifted, lin_slid, _) = run_cs(&base);
    assert!(
        lin_lifted && !lin_slid,
        "linear tyres lift a wheel and never slide"
    );
    let (cs, lifted, slid, late) = run_cs(&mf);
    eprintln!("tractor-semitrailer, magic_formula at friction 0.2: lifted {lifted}, slid {slid}, late a_y {late:.4} g");
    assert!(!lifted && slid, "lifted {lifted}, slid {slid}");
    assert!(late > 0.12 && late < 0.17, "{late} g");
    // Model Exchange against a Co-Simulation run stepped alongside, both at rest until the step
    // of the steer at 0.2 s (so that `sliding` turns true after initialization).
    let at_rest: Vec<(&str, f64)> = mf.iter().copied().filter(|(n, _)| *n != "steer").collect();
    let me = Me::ready(&at_rest);
    let cs2 = co_simulation(&at_rest);
    assert_eq!(me.boolean("sliding"), 0, "at rest");
    let mut x = me.continuous_states();
    let h = 1e-4;
    let states = state_vrs();
    let (mut events, mut worst, mut range) = (0, 0.0f64, [0.0f64; N_STATES]);
    let mut diffs = Vec::new();
    for k in 0..20 {
        let t0 = 0.1 * k as f64;
        if k == 2 {
            me.set("steer", 2.0);
            cs2.set("steer", 2.0);
        }
        for j in 0..1000 {
            let t = t0 + j as f64 * h;
            x = rk4(&me, t, &x, h);
            assert_eq!(unsafe { fmi2SetTime(me.c, t + h) }, Fmi2Status::Ok);
            me.states(&x);
            if me.completed_step() {
                events += 1;
            }
        }
        for j in 0..100 {
            assert!(matches!(
                cs2.step(t0 + j as f64 * 1e-3, 1e-3),
                Fmi2Status::Ok | Fmi2Status::Warning
            ));
        }
        let (a, b) = (me.reals(&states), cs2.reals(&states));
        for i in 0..N_STATES {
            range[i] = range[i].max(b[i].abs());
        }
        diffs.push((a, b));
    }
    for (a, b) in &diffs {
        for i in 0..N_STATES {
            if range[i] > 0.0 {
                worst = worst.max((a[i] - b[i]).abs() / range[i]);
            }
        }
    }
    eprintln!("Model Exchange RK4 vs Co-Simulation: largest state difference {worst:.2e} of its range; {events} step event(s)");
    assert!(worst < 1e-7, "{worst}");
    assert!(events >= 1, "sliding changed at a step event");
    assert_eq!(me.boolean("sliding"), 1, "held true after the event");
    drop(cs);
}
