//! The C face of issue 15 items 1-3: `rigid_liquid` is the ordinary truck, limits are refused or
//! warned (tanker_model_last_warning), and `TankerOutputs.valid` turns 0 when the model leaves its
//! range of validity. Facts relied on: docs/limits.md, and that a lifted wheel is outside the model.

use std::ffi::CStr;

use tanker_slosh::capi::*;

fn params() -> TankerParams {
    let mut p = std::mem::MaybeUninit::<TankerParams>::uninit();
    assert_eq!(
        tanker_params_default(p.as_mut_ptr()),
        TankerStatus::TankerOk
    );
    unsafe { p.assume_init() }
}

fn warning(m: *const TankerModel) -> String {
    unsafe { CStr::from_ptr(tanker_model_last_warning(m)) }
        .to_string_lossy()
        .into_owned()
}

#[test]
fn limits_and_validity_through_the_c_abi() {
    // Refused: the 20 m wide tank.
    let mut p = params();
    p.tank_half_width = 10.0;
    p.tank_half_height = 8.0;
    let mut m: *mut TankerModel = std::ptr::null_mut();
    assert_eq!(
        tanker_model_new(&p, std::ptr::null(), &mut m),
        TankerStatus::TankerInvalidArgument
    );
    let e = unsafe { CStr::from_ptr(tanker_last_error()) }
        .to_string_lossy()
        .into_owned();
    assert!(
        e.contains("tank_half_width = 10") && e.contains("track_width"),
        "{e}"
    );
    assert!(m.is_null());

    // Warned once: a speed above 36 m/s; the default model has no warning.
    let mut p = params();
    assert_eq!(
        tanker_model_new(&p, std::ptr::null(), &mut m),
        TankerStatus::TankerOk
    );
    assert_eq!(warning(m), "");
    tanker_model_free(m);
    p.speed = 40.0;
    assert_eq!(
        tanker_model_new(&p, std::ptr::null(), &mut m),
        TankerStatus::TankerOk
    );
    assert!(warning(m).contains("speed = 40"), "{}", warning(m));

    // valid goes to 0 when a wheel lifts (0.1 rad road-wheel angle at 40 m/s), with the reason.
    let mut u = TankerInputs {
        steer: 0.1,
        a_y: 0.0,
        fill: 0.6,
    };
    let mut o = std::mem::MaybeUninit::<TankerOutputs>::uninit();
    assert_eq!(
        tanker_model_outputs(m, o.as_mut_ptr()),
        TankerStatus::TankerOk
    );
    assert_eq!(unsafe { o.assume_init() }.valid, 1);
    let mut lifted = false;
    for _ in 0..300 {
        assert_eq!(
            tanker_model_step(m, 0.01, &u, o.as_mut_ptr()),
            TankerStatus::TankerOk
        );
        let out = unsafe { o.assume_init() };
        if out.wheel_lift != 0 {
            lifted = true;
            assert_eq!(out.valid, 0);
        }
    }
    assert!(lifted);
    assert!(warning(m).contains("range of validity"), "{}", warning(m));
    tanker_model_free(m);

    // rigid_liquid = 1: no slosh degree of freedom.
    let mut p = params();
    p.rigid_liquid = 1;
    u.steer = 0.01;
    assert_eq!(tanker_model_new(&p, &u, &mut m), TankerStatus::TankerOk);
    for _ in 0..100 {
        assert_eq!(
            tanker_model_step(m, 0.01, &u, o.as_mut_ptr()),
            TankerStatus::TankerOk
        );
        let out = unsafe { o.assume_init() };
        assert_eq!((out.pendulum_angle, out.slosh_frequency), (0.0, 0.0));
    }
    tanker_model_free(m);
    assert_eq!(warning(std::ptr::null()), "");
}
