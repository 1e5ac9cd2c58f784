//! fmi2DeSerializeFMUstate with (a) the raw input, (b) a valid blob with the input's bytes patched
//! in and the checksum left, or (c) fixed. Refused unless valid (the instance then keeps its state
//! bit for bit and the state saved before restores); a valid one restores and steps without a
//! non-finite value or fmi2Fatal.

#![no_main]

use std::ffi::c_char;
use std::ptr;

use libfuzzer_sys::fuzz_target;
use tanker_slosh::fmi2::api::*;
use tanker_slosh::fmi2::serialize::{crc32, LEN};
use tanker_slosh::fmi2::states::State;
use tanker_slosh::fmi2::types::*;

mod host;
use host::{Bytes, Fmu};

fuzz_target!(|data: &[u8]| {
    let mut b = Bytes(data);
    let how = b.u8();
    let f = Fmu::new(how & 4 != 0);
    unsafe {
        assert_eq!(fmi2EnterInitializationMode(f.c), Fmi2Status::Ok);
        assert_eq!(fmi2ExitInitializationMode(f.c), Fmi2Status::Ok);
        // A few steps so the valid blob has a non-trivial state.
        let steer = tanker_slosh::fmi2::variables::by_name("steer").unwrap().vr;
        assert_eq!(fmi2SetReal(f.c, &steer, 1, &0.05), Fmi2Status::Ok);
        let n = (how >> 4) as usize;
        for k in 0..n {
            assert_eq!(fmi2DoStep(f.c, k as f64 * 0.05, 0.05, 0), Fmi2Status::Ok);
        }
        let mut saved: Fmi2FmuState = ptr::null_mut();
        assert_eq!(fmi2GetFMUstate(f.c, &mut saved), Fmi2Status::Ok);
        let mut valid = vec![0u8; LEN];
        assert_eq!(fmi2SerializeFMUstate(f.c, saved, valid.as_mut_ptr() as *mut c_char, LEN), Fmi2Status::Ok);
        let before = f.fingerprint();

        let blob: Vec<u8> = match how & 3 {
            0 => b.rest().to_vec(),
            mode => {
                // Patches: (offset, byte) pairs.
                let mut v = valid.clone();
                while !b.empty() {
                    let at = b.u8() as usize | ((b.u8() as usize & 1) << 8);
                    let x = b.u8();
                    if at < LEN {
                        v[at] = x;
                    }
                }
                if mode >= 2 {
                    let crc = crc32(&v[..LEN - 4]);
                    v[LEN - 4..].copy_from_slice(&crc.to_le_bytes());
                }
                v
            }
        };
        let mut out: Fmi2FmuState = ptr::null_mut();
        let st = fmi2DeSerializeFMUstate(f.c, blob.as_ptr() as *const c_char, blob.len(), &mut out);
        match st {
            Fmi2Status::Ok => {
                assert_eq!(blob.len(), LEN);
                assert_eq!(fmi2SetFMUstate(f.c, out), Fmi2Status::Ok);
                assert!(f.finite());
                if f.inst().state == State::StepComplete {
                    let t = f.inst().model().time();
                    let s = fmi2DoStep(f.c, t, 0.01, 0);
                    assert!(s != Fmi2Status::Fatal);
                    assert!(f.finite());
                }
                assert_eq!(fmi2FreeFMUstate(f.c, &mut out), Fmi2Status::Ok);
            }
            Fmi2Status::Error => {
                assert!(out.is_null());
                assert_eq!(f.fingerprint(), before);
                assert_eq!(f.inst().state, State::Error);
            }
            s => panic!("fmi2DeSerializeFMUstate returned {s:?}"),
        }
        // The state saved before restores and steps on.
        assert_eq!(fmi2SetFMUstate(f.c, saved), Fmi2Status::Ok);
        assert_eq!(f.fingerprint(), before);
        let t = f.inst().model().time();
        assert_eq!(fmi2DoStep(f.c, t, 0.05, 0), Fmi2Status::Ok);
        assert_eq!(fmi2FreeFMUstate(f.c, &mut saved), Fmi2Status::Ok);
    }
});
