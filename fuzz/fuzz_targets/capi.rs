//! The C ABI with any bytes: a parameter struct from raw bytes (invalid enum values included) or
//! the defaults with bytes patched in, then a sequence of step / outputs / reset / last-error calls
//! with any inputs and step sizes, plus the pendulum and tank-preset functions with any arguments.
//! Nothing panics across the boundary (TankerInternalError), a successful step gives finite outputs,
//! a failed one leaves the model as it was.

#![no_main]

use std::ffi::CStr;
use std::mem::{size_of, MaybeUninit};
use std::ptr;

use libfuzzer_sys::fuzz_target;
use tanker_slosh::capi::*;

mod host;
use host::Bytes;

fn outputs(m: *mut TankerModel) -> TankerOutputs {
    let mut o = MaybeUninit::<TankerOutputs>::uninit();
    assert_eq!(tanker_model_outputs(m, o.as_mut_ptr()), TankerStatus::TankerOk);
    unsafe { o.assume_init() }
}

fn bits(o: &TankerOutputs) -> [u64; 14] {
    [o.time, o.roll_angle, o.pendulum_angle, o.slosh_force, o.slosh_force_vertical, o.slosh_moment, o.lateral_acceleration,
        o.yaw_rate, o.sideslip, o.roll_rate, o.pendulum_rate, o.load_transfer_ratio, o.slosh_frequency, o.wheel_lift as f64]
    .map(f64::to_bits)
}

fn finite(o: &TankerOutputs) -> bool {
    bits(o).iter().all(|b| f64::from_bits(*b).is_finite())
}

fn message_ok() {
    let m = unsafe { CStr::from_ptr(tanker_last_error()) };
    assert!(!m.to_bytes().is_empty());
}

fuzz_target!(|data: &[u8]| {
    let mut b = Bytes(data);
    let how = b.u8();
    // The parameter struct, written as bytes only (never a Rust value with a bad enum).
    let mut p = MaybeUninit::<TankerParams>::zeroed();
    let n = size_of::<TankerParams>();
    let raw = p.as_mut_ptr() as *mut u8;
    if how & 1 == 0 {
        assert_eq!(tanker_params_tank(1 + (how >> 1) as i32 % 5, p.as_mut_ptr()), TankerStatus::TankerOk);
        for _ in 0..(how >> 4) {
            let at = b.u8() as usize % n;
            unsafe { *raw.add(at) = b.u8() };
        }
    } else {
        for i in 0..n {
            unsafe { *raw.add(i) = b.u8() };
        }
    }
    let max_step = unsafe { ptr::addr_of!((*p.as_ptr()).solver_max_step).read() };
    let inputs = TankerInputs { steer: b.f64(), a_y: b.f64(), fill: b.f64() };
    let mut m: *mut TankerModel = ptr::null_mut();
    let st = tanker_model_new(p.as_ptr(), if how & 2 != 0 { &inputs } else { ptr::null() }, &mut m);
    assert_ne!(st, TankerStatus::TankerInternalError);
    if st != TankerStatus::TankerOk {
        assert!(m.is_null());
        message_ok();
    } else {
        assert!(!m.is_null());
        let mut ops = 0;
        while !b.empty() && ops < 100 {
            ops += 1;
            let before = outputs(m);
            match b.u8() % 8 {
                0..=4 => {
                    let u = TankerInputs { steer: b.f64(), a_y: b.f64(), fill: b.f64() };
                    let dt = match b.u8() {
                        0..=199 => (b.u8() as f64 + 1.0) * 1e-3,
                        _ => b.f64(),
                    };
                    // Bound the work of one call (see fmi2_calls).
                    let dt = if dt.is_finite() && dt > (2000.0 * max_step).min(100.0) && dt <= 1e6 * max_step { (1000.0 * max_step).min(50.0) } else { dt };
                    let mut o = MaybeUninit::<TankerOutputs>::uninit();
                    let out = if b.u8() & 1 == 0 { o.as_mut_ptr() } else { ptr::null_mut() };
                    let s = tanker_model_step(m, dt, &u, out);
                    assert_ne!(s, TankerStatus::TankerInternalError);
                    if s == TankerStatus::TankerOk {
                        let now = outputs(m);
                        assert!(finite(&now), "{now:?}");
                        if !out.is_null() {
                            assert_eq!(bits(unsafe { &o.assume_init() }), bits(&now));
                        }
                    } else {
                        assert_eq!(bits(&outputs(m)), bits(&before), "a failed step changed the model");
                        let msg = unsafe { CStr::from_ptr(tanker_model_last_error(m)) };
                        assert!(!msg.to_bytes().is_empty());
                    }
                }
                5 => {
                    assert_eq!(tanker_model_reset(m), TankerStatus::TankerOk);
                    assert_eq!(outputs(m).time, 0.0);
                }
                6 => {
                    let (a, bb, l, rho, fill, src) = (b.f64(), b.f64(), b.f64(), b.f64(), b.f64(), b.i32() % 4);
                    let mut pd = MaybeUninit::<TankerPendulum>::uninit();
                    let s = tanker_pendulum(a, bb, l, rho, fill, src, pd.as_mut_ptr());
                    assert_ne!(s, TankerStatus::TankerInternalError);
                    if s == TankerStatus::TankerOk {
                        let pd = unsafe { pd.assume_init() };
                        assert!(pd.mass.is_finite() && pd.a_p.is_finite() && pd.b_p.is_finite() && pd.frequency_hz.is_finite(), "{pd:?}");
                    } else {
                        message_ok();
                    }
                }
                _ => {
                    let mut q = MaybeUninit::<TankerParams>::uninit();
                    let s = tanker_params_tank(b.i32(), q.as_mut_ptr());
                    assert!(s == TankerStatus::TankerOk || s == TankerStatus::TankerInvalidArgument);
                    // NULL pointers everywhere: an error status, never a crash.
                    assert_eq!(tanker_model_outputs(m, ptr::null_mut()), TankerStatus::TankerNullPointer);
                    assert_eq!(tanker_model_step(m, 0.01, ptr::null(), ptr::null_mut()), TankerStatus::TankerNullPointer);
                    assert_eq!(tanker_model_step(ptr::null_mut(), 0.01, &inputs, ptr::null_mut()), TankerStatus::TankerNullPointer);
                    assert_eq!(tanker_params_default(ptr::null_mut()), TankerStatus::TankerNullPointer);
                }
            }
        }
    }
    tanker_model_free(m);
});
