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
