//! The C ABI's threshold function returns exactly what the quasi-static module computes.

use tanker_slosh::capi::*;
use tanker_slosh::quasi_static::{threshold_table, Method, SemitrailerParams, TABLE_FILLS};
use tanker_slosh::{CentroidMethod, TankPreset};

#[test]
fn c_threshold_equals_the_table() {
    let table = threshold_table(&SemitrailerParams::default(), CentroidMethod::Exact).unwrap();
    let mut v = std::mem::MaybeUninit::<TankerSemitrailerParams>::uninit();
    assert_eq!(
        tanker_semitrailer_default(v.as_mut_ptr()),
        TankerStatus::TankerOk
    );
    let v = unsafe { v.assume_init() };
    for (mi, method) in Method::ALL.into_iter().enumerate() {
        for (ti, tank) in TankPreset::ALL.into_iter().enumerate() {
            let expected = table.thresholds(method, tank);
            for (k, &fill) in TABLE_FILLS.iter().enumerate() {
                let mut out = std::mem::MaybeUninit::<TankerThreshold>::uninit();
                let s =
                    tanker_threshold(&v, ti as i32 + 1, fill, mi as i32 + 1, 0, out.as_mut_ptr());
                assert_eq!(s, TankerStatus::TankerOk);
                let out = unsafe { out.assume_init() };
                assert_eq!(out.a_y, expected[k], "{method:?} {tank:?} fill {fill}");
                assert_eq!(out.roll, table.get(method, tank, k).at.roll);
            }
        }
    }
}

/// tanker_semitrailer_tilt is the core's semitrailer_tilt_table bit for bit (quasi-static and
/// ordinary, T3 and T5, three fills, the exact and eq (8) centroid); the improved method, a fill
/// of 1.5 and NULL pointers are refused by name.
#[test]
fn c_semitrailer_tilt_equals_the_core() {
    use std::ffi::CStr;
    use tanker_slosh::quasi_static::Scenario;
    use tanker_slosh::rollover::tilt_table::semitrailer_tilt_table;
    let mut v = std::mem::MaybeUninit::<TankerSemitrailerParams>::uninit();
    assert_eq!(
        tanker_semitrailer_default(v.as_mut_ptr()),
        TankerStatus::TankerOk
    );
    let v = unsafe { v.assume_init() };
    for method in [Method::QuasiStatic, Method::Ordinary] {
        for tank in [TankPreset::T3, TankPreset::T5] {
            for fill in [0.2, 0.6, 1.0] {
                for paper in [0, 1] {
                    let mut out = std::mem::MaybeUninit::<TankerSemitrailerTilt>::uninit();
                    let s = tanker_semitrailer_tilt(
                        &v,
                        tank.code(),
                        fill,
                        method.code(),
                        paper,
                        out.as_mut_ptr(),
                    );
                    assert_eq!(s, TankerStatus::TankerOk);
                    let c = unsafe { out.assume_init() };
                    let mut sc = Scenario::new(SemitrailerParams::default(), tank, fill, method);
                    if paper == 1 {
                        sc.centroid = CentroidMethod::PaperEq8;
                    }
                    let t = semitrailer_tilt_table(&sc).unwrap();
                    assert_eq!(c.angle, t.angle);
                    assert_eq!(c.tan_tilt, t.tan_tilt());
                    let (a, th) = t.first_lift.unwrap();
                    assert_eq!((c.first_lift_axle, c.first_lift_angle), (a as i32, th));
                    assert_eq!(c.last_lift_axle, t.last_lift_axle().unwrap() as i32);
                    assert_eq!(c.lifted, t.threshold.at.lifted.map(i32::from));
                    assert_eq!(c.peaked, i32::from(t.threshold.peaked));
                    assert_eq!(c.roll, t.threshold.at.roll);
                    assert_eq!(c.steady_turn, t.steady_turn);
                    assert_eq!(c.cg_height, t.cg_height);
                    assert_eq!(c.rigid_t_over_2h, t.rigid_t_over_2h);
                    let reasons = t.validity();
                    assert_eq!(c.valid, i32::from(reasons.is_empty()));
                    let reason = unsafe { CStr::from_ptr(c.invalid_reason.as_ptr()) };
                    assert_eq!(
                        reason.to_str().unwrap(),
                        reasons.first().map_or("", String::as_str)
                    );
                }
            }
        }
    }
    let mut out = std::mem::MaybeUninit::<TankerSemitrailerTilt>::uninit();
    let message = || {
        unsafe { CStr::from_ptr(tanker_last_error()) }
            .to_str()
            .unwrap()
            .to_owned()
    };
    assert_eq!(
        tanker_semitrailer_tilt(&v, 3, 0.6, Method::Improved.code(), 0, out.as_mut_ptr()),
        TankerStatus::TankerInvalidArgument
    );
    assert!(message().contains("method"), "{}", message());
    assert_eq!(
        tanker_semitrailer_tilt(&v, 3, 1.5, 2, 0, out.as_mut_ptr()),
        TankerStatus::TankerInvalidArgument
    );
    assert!(message().contains("1.5"), "{}", message());
    assert_eq!(
        tanker_semitrailer_tilt(std::ptr::null(), 3, 0.6, 2, 0, out.as_mut_ptr()),
        TankerStatus::TankerNullPointer
    );
    assert_eq!(
        tanker_semitrailer_tilt(&v, 3, 0.6, 2, 0, std::ptr::null_mut()),
        TankerStatus::TankerNullPointer
    );
}
