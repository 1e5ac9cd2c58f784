//! The input is a sequence of FMI 2.0 calls (one opcode byte, then the call's arguments) on one
//! instance: any call in any state with any values. Nothing returns fmi2Fatal (a caught panic),
//! no value ever becomes non-finite, an fmi2Error puts the instance in the error state without
//! changing the model, and the state machine only lets legal calls through.

#![no_main]

use std::ffi::c_char;
use std::ptr;

use libfuzzer_sys::fuzz_target;
use tanker_slosh::fmi2::api::*;
use tanker_slosh::fmi2::serialize::LEN;
use tanker_slosh::fmi2::states::State;
use tanker_slosh::fmi2::types::*;
use tanker_slosh::fmi2::variables::VARIABLES;

mod host;
use host::{Bytes, Fmu};

const SLOTS: usize = 3;

fn vr(b: &mut Bytes) -> u32 {
    let k = b.u8() as usize;
    if k < VARIABLES.len() * 3 {
        VARIABLES[k % VARIABLES.len()].vr
    } else {
        b.u32()
    }
}

fuzz_target!(|data: &[u8]| {
    let mut b = Bytes(data);
    let f = Fmu::new(b.u8() & 1 != 0);
    let c = f.c;
    let mut slots: [Fmi2FmuState; SLOTS] = [ptr::null_mut(); SLOTS];
    let mut blob = vec![0u8; LEN];
    let mut ops = 0;
    while !b.empty() && ops < 200 {
        ops += 1;
        let before = f.fingerprint();
        let state = f.inst().state;
        let op = b.u8() % 30;
        let st = unsafe {
            match op {
                0 => {
                    let (td, tol, start, sd, stop) = (b.u8() as i32 & 1, b.f64(), b.f64(), b.u8() as i32 & 1, b.f64());
                    fmi2SetupExperiment(c, td, tol, start, sd, stop)
                }
                1 => fmi2EnterInitializationMode(c),
                2 => fmi2ExitInitializationMode(c),
                3 => fmi2Terminate(c),
                4 => fmi2Reset(c),
                5 | 6 | 7 => {
                    let n = (b.u8() % 4) as usize;
                    let vrs: Vec<u32> = (0..n).map(|_| vr(&mut b)).collect();
                    let xs: Vec<f64> = (0..n).map(|_| b.f64()).collect();
                    fmi2SetReal(c, vrs.as_ptr(), n, xs.as_ptr())
                }
                8 => {
                    let (r, x) = (vr(&mut b), b.i32() % 5);
                    fmi2SetInteger(c, &r, 1, &x)
                }
                9 => {
                    let (r, x) = (vr(&mut b), b.i32());
                    fmi2SetBoolean(c, &r, 1, &x)
                }
                10 => {
                    let n = (b.u8() % 4) as usize;
                    let vrs: Vec<u32> = (0..n).map(|_| vr(&mut b)).collect();
                    let mut xs = vec![0.0; n];
                    let s = fmi2GetReal(c, vrs.as_ptr(), n, xs.as_mut_ptr());
                    if s == Fmi2Status::Ok {
                        assert!(xs.iter().all(|x| x.is_finite()));
                    }
                    s
                }
                11 => {
                    let r = vr(&mut b);
                    let mut x = 0;
                    fmi2GetInteger(c, &r, 1, &mut x)
                }
                12 => {
                    let r = vr(&mut b);
                    let mut x = 0;
                    fmi2GetBoolean(c, &r, 1, &mut x)
                }
                13..=17 => {
                    // The step size: mostly moderate, sometimes anything.
                    let now = f.inst().model().time();
                    let t = if b.u8() < 200 { now } else { b.f64() };
                    let h = match b.u8() {
                        0..=199 => (b.u8() as f64 + 1.0) * 1e-3,
                        _ => b.f64(),
                    };
                    // Bound the work of one call (the core bounds it at 10^6 internal steps, which
                    // is seconds): a valid h beyond 2000 max_step (or 100 s) becomes a shorter one.
                    let ms = f.inst().model().config().solver.max_step;
                    let h = if h.is_finite() && h > (2000.0 * ms).min(100.0) && h <= 1e6 * ms { (1000.0 * ms).min(50.0) } else { h };
                    fmi2DoStep(c, t, h, 0)
                }
                18 => fmi2GetFMUstate(c, &mut slots[b.u8() as usize % SLOTS]),
                19 => fmi2SetFMUstate(c, slots[b.u8() as usize % SLOTS]),
                20 => fmi2FreeFMUstate(c, &mut slots[b.u8() as usize % SLOTS]),
                21 => {
                    let s = slots[b.u8() as usize % SLOTS];
                    let mut n = 0;
                    let st = fmi2SerializedFMUstateSize(c, s, &mut n);
                    if st == Fmi2Status::Ok {
                        assert_eq!(n, LEN);
                        fmi2SerializeFMUstate(c, s, blob.as_mut_ptr() as *mut c_char, LEN)
                    } else {
                        st
                    }
                }
                22 => {
                    // The last serialized blob, perhaps with one byte changed.
                    let mut v = blob.clone();
                    let at = b.u8() as usize | ((b.u8() as usize & 1) << 8);
                    let x = b.u8();
                    if at < LEN {
                        v[at] ^= x;
                    }
                    fmi2DeSerializeFMUstate(c, v.as_ptr() as *const c_char, LEN, &mut slots[b.u8() as usize % SLOTS])
                }
                23 => {
                    let mut x = false as i32;
                    fmi2GetBooleanStatus(c, b.i32() % 5, &mut x)
                }
                24 => {
                    let mut x = 0.0;
                    let s = fmi2GetRealStatus(c, b.i32() % 5, &mut x);
                    if s == Fmi2Status::Ok {
                        assert!(x.is_finite());
                    }
                    s
                }
                25 => {
                    let names = [c"logStatusError", c"logStatusWarning", c"logEvents", c"logNothing"];
                    let n = (b.u8() % 4) as usize;
                    let ptrs: Vec<*const c_char> = (0..n).map(|_| names[b.u8() as usize % 4].as_ptr()).collect();
                    fmi2SetDebugLogging(c, b.u8() as i32 & 1, n, ptrs.as_ptr())
                }
                26 => fmi2CancelStep(c),
                27 => fmi2SetTime(c, b.f64()),
                28 => {
                    let mut st = Fmi2Status::Ok;
                    fmi2GetStatus(c, b.i32() % 5, &mut st)
                }
                _ => {
                    // NULL arrays with a non-zero count.
                    let r = vr(&mut b);
                    fmi2SetReal(c, &r, 1, ptr::null())
                }
            }
        };
        assert!(st != Fmi2Status::Fatal && st != Fmi2Status::Pending, "op {op}: {st:?}");
        assert!(f.finite(), "op {op}: non-finite value");
        if st == Fmi2Status::Error {
            assert_eq!(f.inst().state, State::Error, "op {op}");
            // fmi2SetFMUstate/fmi2Reset only fail before they change anything, like every other call.
            assert_eq!(f.fingerprint(), before, "op {op}: an error changed the model");
        }
        if matches!(f.inst().state, State::StepComplete) && state == State::Error {
            // Leaving the error state needs fmi2SetFMUstate (fmi2Reset goes to instantiated).
            assert_eq!(op, 19);
        }
    }
    for s in slots.iter_mut() {
        unsafe { fmi2FreeFMUstate(c, s) };
    }
});
