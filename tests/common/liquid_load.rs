//! A test host for LiquidLoad's exported FMI 2.0 functions (docs/model.md section 10), shared by
//! tests/liquid_load_fmu.rs and tests/liquid_validity.rs.

use std::ffi::CString;

use super::{callbacks, Log};
use tanker_slosh::fmi2::api::*;
use tanker_slosh::fmi2::types::*;
use tanker_slosh::fmu::liquid_load::variables::by_name;

pub fn vr(name: &str) -> u32 {
    by_name(name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .vr
}

pub struct Load {
    pub c: Fmi2Component,
    pub log: Box<Log>,
    pub _cb: Box<Fmi2CallbackFunctions>,
}

impl Load {
    pub fn new(ty: i32, params: &[(&str, f64)], ints: &[(&str, i32)]) -> Self {
        Self::with_bools(ty, params, ints, &[])
    }

    /// An element with the default parameters and logging on (`loggingOn` = 1: the `logEvents`
    /// messages reach the log).
    pub fn logging(ty: i32) -> Self {
        Self::instantiate(ty, &[], &[], &[], true)
    }

    pub fn with_bools(
        ty: i32,
        params: &[(&str, f64)],
        ints: &[(&str, i32)],
        bools: &[(&str, bool)],
    ) -> Self {
        Self::instantiate(ty, params, ints, bools, false)
    }

    fn instantiate(
        ty: i32,
        params: &[(&str, f64)],
        ints: &[(&str, i32)],
        bools: &[(&str, bool)],
        logging: bool,
    ) -> Self {
        let log = Box::new(Log::default());
        let cb = Box::new(callbacks(&log));
        let g = CString::new(tanker_slosh::fmi2::xml::liquid_load_guid()).unwrap();
        let c = unsafe {
            fmi2Instantiate(
                c"load".as_ptr(),
                ty,
                g.as_ptr(),
                std::ptr::null(),
                &*cb,
                0,
                Fmi2Boolean::from(logging),
            )
        };
        assert!(!c.is_null());
        let l = Load { c, log, _cb: cb };
        for (n, v) in bools {
            let b = Fmi2Boolean::from(*v);
            assert_eq!(
                unsafe { fmi2SetBoolean(c, &vr(n), 1, &b) },
                Fmi2Status::Ok,
                "{n}"
            );
        }
        for (n, v) in ints {
            assert_eq!(
                unsafe { fmi2SetInteger(c, &vr(n), 1, v) },
                Fmi2Status::Ok,
                "{n}"
            );
        }
        for (n, v) in params {
            assert_eq!(l.set(n, *v), Fmi2Status::Ok, "{n}");
        }
        unsafe {
            assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), Fmi2Status::Ok);
            assert_eq!(fmi2EnterInitializationMode(c), Fmi2Status::Ok);
            assert_eq!(fmi2ExitInitializationMode(c), Fmi2Status::Ok);
        }
        l
    }
    pub fn set(&self, name: &str, v: f64) -> Fmi2Status {
        unsafe { fmi2SetReal(self.c, &vr(name), 1, &v) }
    }
    pub fn get(&self, name: &str) -> f64 {
        let mut v = f64::NAN;
        assert_eq!(
            unsafe { fmi2GetReal(self.c, &vr(name), 1, &mut v) },
            Fmi2Status::Ok,
            "{name}"
        );
        v
    }
    /// Sets `name` and asserts that the FMU took it.
    pub fn set_ok(&self, name: &str, v: f64) {
        assert_eq!(self.set(name, v), Fmi2Status::Ok, "{name} = {v}");
    }
    /// The Boolean output `valid`.
    pub fn valid(&self) -> bool {
        let mut b: Fmi2Boolean = -1;
        assert_eq!(
            unsafe { fmi2GetBoolean(self.c, &vr("valid"), 1, &mut b) },
            Fmi2Status::Ok
        );
        b != 0
    }
    /// Every logged message's text.
    pub fn messages(&self) -> Vec<String> {
        self.log
            .msgs
            .lock()
            .unwrap()
            .iter()
            .map(|m| m.text.clone())
            .collect()
    }
    pub fn last_error(&self) -> String {
        self.log
            .msgs
            .lock()
            .unwrap()
            .last()
            .map(|m| m.text.clone())
            .unwrap_or_default()
    }
}

impl Drop for Load {
    fn drop(&mut self) {
        unsafe { fmi2FreeInstance(self.c) }
    }
}
