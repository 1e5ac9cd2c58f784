//! A test host for the exported FMI 2.0 functions, shared by tests/fmi2_props.rs,
//! tests/fmi2_validity.rs and tests/soak.rs. tests/fmi2_api.rs uses its logger, `Log` and `vr`,
//! with its own `Fmu` (whose helpers assert on each call in their own way).

#![allow(dead_code)]

pub mod contract;
pub mod fmi3;
pub mod liquid_load;

use std::ffi::{c_char, c_void, CStr, CString};
use std::sync::Mutex;

use tanker_slosh::fmi2::api::*;
use tanker_slosh::fmi2::instance::Instance;
use tanker_slosh::fmi2::serialize::LEN;
use tanker_slosh::fmi2::types::*;
use tanker_slosh::fmi2::variables::{by_name, Type};

#[derive(Debug, Clone)]
pub struct Msg {
    pub status: Fmi2Status,
    pub category: String,
    pub instance: String,
    pub text: String,
}

#[derive(Default)]
pub struct Log {
    pub msgs: Mutex<Vec<Msg>>,
}

/// Six-argument stand-in for the variadic logger: the FMU always passes format "%s" and its text
/// as the one variadic argument; on x86_64 System V (linux64, the only platform of this FMU) a
/// variadic call passes these in the same registers, so the cast in [`callbacks`] is sound there.
unsafe extern "C" fn logger(
    env: *mut c_void,
    instance: *const c_char,
    status: Fmi2Status,
    category: *const c_char,
    format: *const c_char,
    arg: *const c_char,
) {
    let log = &*(env as *const Log);
    assert_eq!(
        CStr::from_ptr(format).to_bytes(),
        b"%s",
        "the FMU must pass its text as an argument"
    );
    let s = |p: *const c_char| {
        if p.is_null() {
            "<NULL>".to_string()
        } else {
            CStr::from_ptr(p).to_string_lossy().into_owned()
        }
    };
    log.msgs.lock().unwrap().push(Msg {
        status,
        category: s(category),
        instance: s(instance),
        text: s(arg),
    });
}

type SixArgLogger = unsafe extern "C" fn(
    *mut c_void,
    *const c_char,
    Fmi2Status,
    *const c_char,
    *const c_char,
    *const c_char,
);

pub fn callbacks(log: &Log) -> Fmi2CallbackFunctions {
    let f: SixArgLogger = logger;
    Fmi2CallbackFunctions {
        // SAFETY: see `logger`.
        logger: Some(unsafe { std::mem::transmute::<SixArgLogger, Fmi2CallbackLogger>(f) }),
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: log as *const Log as *mut c_void,
    }
}

/// An FMI 2.0 instance named `name` of interface `ty` of the model with GUID `guid` (no resource
/// location, not visible, logging off) whose messages go to `log`, and the callbacks it holds (keep
/// them until the instance is freed).
pub fn instantiate2(
    name: &CStr,
    ty: std::ffi::c_int,
    guid: &str,
    log: &Log,
) -> (Fmi2Component, Box<Fmi2CallbackFunctions>) {
    let cb = Box::new(callbacks(log));
    let g = CString::new(guid).unwrap();
    let c = unsafe { fmi2Instantiate(name.as_ptr(), ty, g.as_ptr(), std::ptr::null(), &*cb, 0, 0) };
    assert!(!c.is_null(), "{:?}", log.msgs.lock().unwrap());
    (c, cb)
}

pub fn vr(name: &str) -> u32 {
    by_name(name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .vr
}

pub struct Fmu {
    pub c: Fmi2Component,
    pub log: Box<Log>,
    _cb: Box<Fmi2CallbackFunctions>,
}

impl Fmu {
    pub fn new() -> Self {
        Self::at(Some(c"file:///tmp/TankerSlosh/resources"), false)
    }
    /// Instantiated with `location` as fmuResourceLocation (None: NULL) and `logging_on`.
    pub fn at(location: Option<&CStr>, logging_on: bool) -> Self {
        let log = Box::new(Log::default());
        let cb = Box::new(callbacks(&log));
        let guid = CString::new(tanker_slosh::fmi2::guid()).unwrap();
        let loc = location.map_or(std::ptr::null(), |l| l.as_ptr());
        let c = unsafe {
            fmi2Instantiate(
                c"test".as_ptr(),
                FMI2_CO_SIMULATION,
                guid.as_ptr(),
                loc,
                &*cb,
                0,
                logging_on as i32,
            )
        };
        assert!(
            !c.is_null(),
            "fmuResourceLocation {location:?}: {:?}",
            log.msgs.lock().unwrap()
        );
        Fmu { c, log, _cb: cb }
    }
    /// Instantiated, `setup` set, initialized: step mode at t = 0.
    pub fn ready(setup: &[(&str, f64)]) -> Self {
        let f = Self::new();
        assert_eq!(
            unsafe { fmi2SetupExperiment(f.c, 0, 0.0, 0.0, 0, 0.0) },
            Fmi2Status::Ok
        );
        for (n, v) in setup {
            let s = f.set(n, *v);
            assert!(
                matches!(s, Fmi2Status::Ok | Fmi2Status::Warning),
                "{n} = {v}: {:?}",
                f.messages()
            );
        }
        assert_eq!(unsafe { fmi2EnterInitializationMode(f.c) }, Fmi2Status::Ok);
        assert_eq!(unsafe { fmi2ExitInitializationMode(f.c) }, Fmi2Status::Ok);
        f
    }
    /// White-box view of the instance (the component pointer is a `*mut Instance`).
    pub fn inst(&self) -> &Instance {
        unsafe { &*(self.c as *const Instance) }
    }
    pub fn set(&self, name: &str, v: f64) -> Fmi2Status {
        let row = by_name(name).unwrap();
        let r = row.vr;
        match row.ty {
            Type::Real => unsafe { fmi2SetReal(self.c, &r, 1, &v) },
            Type::Integer | Type::Enumeration(_) => unsafe {
                fmi2SetInteger(self.c, &r, 1, &(v as i32))
            },
            Type::Boolean => unsafe { fmi2SetBoolean(self.c, &r, 1, &(v as i32)) },
        }
    }
    pub fn get(&self, name: &str) -> f64 {
        let mut x = 0.0;
        assert_eq!(
            unsafe { fmi2GetReal(self.c, &vr(name), 1, &mut x) },
            Fmi2Status::Ok,
            "{:?}",
            self.messages()
        );
        x
    }
    pub fn get_bool(&self, name: &str) -> bool {
        let mut x = 0;
        assert_eq!(
            unsafe { fmi2GetBoolean(self.c, &vr(name), 1, &mut x) },
            Fmi2Status::Ok
        );
        x != 0
    }
    pub fn step(&self, t: f64, h: f64) -> Fmi2Status {
        unsafe { fmi2DoStep(self.c, t, h, 0) }
    }
    pub fn messages(&self) -> Vec<Msg> {
        self.log.msgs.lock().unwrap().clone()
    }
    pub fn errors(&self) -> usize {
        self.log
            .msgs
            .lock()
            .unwrap()
            .iter()
            .filter(|m| m.status == Fmi2Status::Error)
            .count()
    }
    pub fn last_error(&self) -> String {
        let m = self.log.msgs.lock().unwrap();
        m.iter()
            .rev()
            .find(|m| m.status == Fmi2Status::Error)
            .map(|m| m.text.clone())
            .unwrap_or_default()
    }
    pub fn clear(&self) {
        self.log.msgs.lock().unwrap().clear();
    }
    pub fn get_state(&self, s: &mut Fmi2FmuState) -> Fmi2Status {
        unsafe { fmi2GetFMUstate(self.c, s) }
    }
    pub fn free_state(&self, s: &mut Fmi2FmuState) -> Fmi2Status {
        unsafe { fmi2FreeFMUstate(self.c, s) }
    }
    /// The bytes of FMU state `s` ([`serialized`]), of Co-Simulation's length [`LEN`].
    pub fn serialize(&self, s: Fmi2FmuState) -> Vec<u8> {
        let buf = serialized(self.c, s);
        assert_eq!(buf.len(), LEN);
        buf
    }
    /// fmi2DeSerializeFMUstate of `b` into `*s` (an existing state, or NULL for a new one).
    pub fn deserialize(&self, b: &[u8], s: &mut Fmi2FmuState) -> Fmi2Status {
        unsafe { fmi2DeSerializeFMUstate(self.c, b.as_ptr() as *const c_char, b.len(), s) }
    }
}

/// The bytes of the FMU state `s` of instance `c` (fmi2SerializedFMUstateSize, then
/// fmi2SerializeFMUstate, both asserted Ok).
pub fn serialized(c: Fmi2Component, s: Fmi2FmuState) -> Vec<u8> {
    let mut n = 0usize;
    assert_eq!(
        unsafe { fmi2SerializedFMUstateSize(c, s, &mut n) },
        Fmi2Status::Ok
    );
    let mut buf = vec![0u8; n];
    assert_eq!(
        unsafe { fmi2SerializeFMUstate(c, s, buf.as_mut_ptr() as *mut c_char, n) },
        Fmi2Status::Ok
    );
    buf
}

/// fmi2DeSerializeFMUstate of `bytes` into a new state of instance `c`: its status and the state
/// (NULL when refused).
pub fn deserialized(c: Fmi2Component, bytes: &[u8]) -> (Fmi2Status, Fmi2FmuState) {
    let mut t: Fmi2FmuState = std::ptr::null_mut();
    let st =
        unsafe { fmi2DeSerializeFMUstate(c, bytes.as_ptr() as *const c_char, bytes.len(), &mut t) };
    (st, t)
}

impl Drop for Fmu {
    fn drop(&mut self) {
        unsafe { fmi2FreeInstance(self.c) }
    }
}

/// One classical fourth-order Runge-Kutta step of x' = f(t, x) from (t, x) with step h: the host
/// integrators of the Model Exchange tests.
pub fn rk4_step<const N: usize>(
    t: f64,
    x: &[f64; N],
    h: f64,
    mut f: impl FnMut(f64, &[f64; N]) -> [f64; N],
) -> [f64; N] {
    let k1 = f(t, x);
    let k2 = f(
        t + h / 2.0,
        &std::array::from_fn(|i| x[i] + 0.5 * h * k1[i]),
    );
    let k3 = f(
        t + h / 2.0,
        &std::array::from_fn(|i| x[i] + 0.5 * h * k2[i]),
    );
    let k4 = f(t + h, &std::array::from_fn(|i| x[i] + h * k3[i]));
    std::array::from_fn(|i| x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
}

/// Asserts that the directional derivatives `exact` of the unknowns `names` along the known `known`
/// equal the central differences (plus - minus) / (2 e) of the unknowns' values at the known
/// +- e, to 2e-4 of the larger magnitude (at least 1).
pub fn assert_central_differences(
    names: &[&str],
    known: &str,
    exact: &[f64],
    (plus, minus, e): (&[f64], &[f64], f64),
) {
    for j in 0..names.len() {
        let num = (plus[j] - minus[j]) / (2.0 * e);
        let scale = num.abs().max(exact[j].abs()).max(1.0);
        assert!(
            (num - exact[j]).abs() < 2e-4 * scale,
            "d{}/d{known}: {} vs {num}",
            names[j],
            exact[j]
        );
    }
}
