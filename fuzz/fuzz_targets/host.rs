//! A minimal FMI 2.0 host for the fuzz targets: a logger that reads every message (so that the
//! sanitizer sees a bad string), instances, a byte reader.

#![allow(dead_code)]

use std::ffi::{c_char, c_void, CStr, CString};
use std::ptr;

use tanker_slosh::fmi2::api::*;
use tanker_slosh::fmi2::instance::Instance;
use tanker_slosh::fmi2::types::*;

/// Six-argument stand-in for the variadic logger (format "%s" + one char*; sound on x86_64
/// System V, see tests/fmi2_api.rs). Reads the whole text.
unsafe extern "C" fn logger(
    _env: *mut c_void,
    instance: *const c_char,
    _status: Fmi2Status,
    category: *const c_char,
    format: *const c_char,
    arg: *const c_char,
) {
    assert_eq!(CStr::from_ptr(format).to_bytes(), b"%s");
    let n = CStr::from_ptr(instance).to_bytes().len() + CStr::from_ptr(category).to_bytes().len();
    let text = CStr::from_ptr(arg).to_bytes();
    assert!(text.len() < 1024 && n > 0);
}

type Six = unsafe extern "C" fn(*mut c_void, *const c_char, Fmi2Status, *const c_char, *const c_char, *const c_char);

pub fn callbacks() -> Fmi2CallbackFunctions {
    let f: Six = logger;
    Fmi2CallbackFunctions {
        // SAFETY: see `logger`.
        logger: Some(unsafe { std::mem::transmute::<Six, Fmi2CallbackLogger>(f) }),
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: ptr::null_mut(),
    }
}

pub struct Fmu {
    pub c: Fmi2Component,
    _cb: Box<Fmi2CallbackFunctions>,
}

impl Fmu {
    pub fn new(logging_on: bool) -> Self {
        let cb = Box::new(callbacks());
        let guid = CString::new(tanker_slosh::fmi2::guid()).unwrap();
        let c = unsafe {
            fmi2Instantiate(c"fuzz".as_ptr(), FMI2_CO_SIMULATION, guid.as_ptr(), c"file:///tmp".as_ptr(), &*cb, 0, logging_on as i32)
        };
        assert!(!c.is_null());
        Fmu { c, _cb: cb }
    }
    /// The instance behind the handle (mutable: `Instance::outputs` refreshes stale outputs).
    #[allow(clippy::mut_from_ref)]
    pub fn inst(&self) -> &mut Instance {
        unsafe { &mut *(self.c as *mut Instance) }
    }
    /// Every value finite (state, time, outputs).
    pub fn finite(&self) -> bool {
        let i = self.inst();
        let s = i.model().snapshot();
        s.time.is_finite() && s.x.iter().all(|x| x.is_finite()) && i.outputs().values().iter().all(|x| x.is_finite())
    }
    /// The model as bits: an error must not change it.
    pub fn fingerprint(&self) -> Vec<u64> {
        let i = self.inst();
        let s = i.model().snapshot();
        let mut v = vec![s.time.to_bits(), s.h_next.to_bits(), s.inputs.steer.to_bits(), s.inputs.a_y.to_bits(), s.inputs.fill.to_bits()];
        v.extend(s.x.iter().map(|x| x.to_bits()));
        v.extend(i.outputs().values().iter().map(|x| x.to_bits()));
        v
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        unsafe { fmi2FreeInstance(self.c) }
    }
}

/// Reads the fuzz input front to back; zeros when it runs out.
pub struct Bytes<'a>(pub &'a [u8]);

impl Bytes<'_> {
    pub fn empty(&self) -> bool {
        self.0.is_empty()
    }
    pub fn u8(&mut self) -> u8 {
        match self.0.split_first() {
            Some((b, rest)) => {
                self.0 = rest;
                *b
            }
            None => 0,
        }
    }
    pub fn u32(&mut self) -> u32 {
        u32::from_le_bytes([self.u8(), self.u8(), self.u8(), self.u8()])
    }
    pub fn i32(&mut self) -> i32 {
        self.u32() as i32
    }
    /// Any f64 bit pattern, or (tag byte >= 128) one of a few interesting values; mostly moderate.
    pub fn f64(&mut self) -> f64 {
        let tag = self.u8();
        match tag {
            0..=31 => f64::from_bits(u64::from(self.u32()) | (u64::from(self.u32()) << 32)),
            32 => f64::NAN,
            33 => f64::INFINITY,
            34 => f64::NEG_INFINITY,
            35 => f64::MIN_POSITIVE / 4.0,
            36 => 1e300,
            37 => -1e300,
            38 => 0.0,
            39 => -0.0,
            _ => (self.u8() as f64 - 128.0) / 64.0 * ((tag - 40) as f64 / 54.0).exp2(),
        }
    }
    pub fn rest(&mut self) -> &[u8] {
        std::mem::take(&mut self.0)
    }
}
