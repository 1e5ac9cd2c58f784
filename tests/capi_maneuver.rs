//! `tanker_maneuver`: the C ABI's manoeuvre signals equal the definitions of docs/model.md sections
//! 5 and 9, typed here as closed forms (a single sine of one period, a linear ramp, the paper's
//! forced 0.2 g sin(0.4 t)), and bad arguments give an error status, never a crash.

use std::ptr;

use tanker_slosh::capi::*;

fn value(kind: i32, a: f64, f: f64, ramp: f64, t: f64) -> (TankerStatus, f64, f64) {
    let (mut v, mut d) = (f64::NAN, f64::NAN);
    let s = tanker_maneuver(kind, a, f, ramp, t, &mut v, &mut d);
    (s, v, d)
}

/// Lane change (code 7): A sin(2 pi f t) for one period, then 0; it runs for 1/f + 3 s.
#[test]
fn lane_change_is_one_sine_period() {
    let (a, f) = (0.8, 0.5);
    let (s, v, d) = value(7, a, f, 60.0, 0.25 / f);
    assert_eq!(s, TankerStatus::TankerOk);
    assert!((v - a).abs() < 1e-15, "peak {v}");
    assert!((d - (1.0 / f + 3.0)).abs() < 1e-15, "duration {d}");
    let (_, v, _) = value(7, a, f, 60.0, 0.6);
    assert!((v - a * (std::f64::consts::TAU * f * 0.6).sin()).abs() < 1e-15);
    assert_eq!(value(7, a, f, 60.0, 1.5 / f).1, 0.0);
}

/// Ramp steer (code 5): A t / T_ramp, and the forced slosh test (code 4): 0.2 g sin(0.4 t),
/// whatever amplitude is passed; the unending signals report duration 0.
#[test]
fn ramp_and_forced_follow_their_closed_forms() {
    let (s, v, d) = value(5, 2.0, 0.5, 40.0, 10.0);
    assert_eq!(s, TankerStatus::TankerOk);
    assert!((v - 0.5).abs() < 1e-15 && d == 40.0, "{v} {d}");
    let (s, v, d) = value(4, 123.0, 0.5, 60.0, 2.0);
    assert_eq!(s, TankerStatus::TankerOk);
    assert!((v - 0.2 * 9.81 * (0.8f64).sin()).abs() < 1e-12, "{v}");
    assert_eq!(d, 0.0);
}

/// Unknown codes, non-finite values and NULL outputs are refused with a message naming the value.
#[test]
fn bad_arguments_are_refused() {
    assert_eq!(
        value(0, 1.0, 0.5, 60.0, 0.0).0,
        TankerStatus::TankerInvalidArgument
    );
    assert_eq!(
        value(10, 1.0, 0.5, 60.0, 0.0).0,
        TankerStatus::TankerInvalidArgument
    );
    let msg = unsafe { std::ffi::CStr::from_ptr(tanker_last_error()) }
        .to_string_lossy()
        .into_owned();
    assert!(
        msg.contains("maneuver = 10") && msg.contains("fishhook"),
        "{msg}"
    );
    assert_eq!(
        value(7, f64::NAN, 0.5, 60.0, 0.0).0,
        TankerStatus::TankerInvalidArgument
    );
    assert_eq!(
        value(7, 1.0, 0.0, 60.0, 0.0).0,
        TankerStatus::TankerInvalidArgument
    );
    assert_eq!(
        value(7, 1.0, 0.5, 60.0, f64::INFINITY).0,
        TankerStatus::TankerInvalidArgument
    );
    let s = tanker_maneuver(7, 1.0, 0.5, 60.0, 0.1, ptr::null_mut(), ptr::null_mut());
    assert_eq!(s, TankerStatus::TankerNullPointer);
    let mut v = 0.0;
    assert_eq!(
        tanker_maneuver(7, 1.0, 0.5, 60.0, 0.1, &mut v, ptr::null_mut()),
        TankerStatus::TankerOk
    );
}
