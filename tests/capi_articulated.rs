//! The C ABI's articulated model (docs/model.md section 8): create, step, outputs, errors.

use std::ffi::CStr;
use std::ptr;

use tanker_slosh::articulated::{ArticulatedConfig, Inputs, Model};
use tanker_slosh::capi::*;

fn defaults() -> TankerArticulatedParams {
    let mut p = std::mem::MaybeUninit::<TankerArticulatedParams>::uninit();
    assert_eq!(
        tanker_articulated_params_default(p.as_mut_ptr()),
        TankerStatus::TankerOk
    );
    unsafe { p.assume_init() }
}

/// The defaults through the C ABI are the core's defaults, and a 2 s run through
/// tanker_articulated_step equals the same run through the core bit for bit (the face adds nothing).
#[test]
fn c_articulated_run_equals_the_core() {
    let p = defaults();
    let c = ArticulatedConfig::default();
    assert_eq!(
        (p.tank_half_width, p.tank_half_height, p.speed),
        (c.tank.a, c.tank.b, c.speed)
    );
    assert_eq!(p.yaw.cornering_stiffness, c.vehicle.yaw.cornering_stiffness);
    assert_eq!(p.roll.k_f3, c.vehicle.roll.k_f3);
    let inputs = TankerArticulatedInputs {
        steer: 0.0,
        a_y: 0.0,
        fills: [0.8, 0.0, 0.8, 0.5],
    };
    let mut h: *mut TankerArticulatedModel = ptr::null_mut();
    assert_eq!(
        tanker_articulated_new(&p, &inputs, &mut h),
        TankerStatus::TankerOk
    );
    let mut core = Model::with_inputs(
        c,
        Inputs {
            fills: inputs.fills,
            ..Inputs::default()
        },
    )
    .unwrap();
    let mut out = std::mem::MaybeUninit::<TankerArticulatedOutputs>::uninit();
    for k in 0..2000 {
        let steer = 0.03 * (0.4 * k as f64 * 1e-3).sin();
        let u = TankerArticulatedInputs { steer, ..inputs };
        assert_eq!(
            tanker_articulated_step(h, 1e-3, &u, out.as_mut_ptr()),
            TankerStatus::TankerOk
        );
        core.set_inputs(Inputs {
            steer,
            fills: inputs.fills,
            ..Inputs::default()
        })
        .unwrap();
        core.step(1e-3).unwrap();
    }
    let o = unsafe { out.assume_init() };
    let e = core.outputs();
    assert_eq!(o.time, core.time());
    assert_eq!(o.roll_angles, e.roll_angles);
    assert_eq!(o.articulation_angle, e.articulation_angle);
    assert_eq!(o.load_transfer_ratios, e.load_transfer_ratios);
    assert_eq!(o.pendulum_angles, e.pendulum_angles);
    assert!(o.articulation_angle != 0.0 && o.roll_angle != 0.0);
    let mut again = std::mem::MaybeUninit::<TankerArticulatedOutputs>::uninit();
    assert_eq!(
        tanker_articulated_outputs(h, again.as_mut_ptr()),
        TankerStatus::TankerOk
    );
    assert_eq!(unsafe { again.assume_init() }, o);
    tanker_articulated_free(h);
}

/// NULL pointers and bad values are refused with a status and a message naming the variable; a
/// refused step leaves the model as it was; freeing NULL is harmless.
#[test]
fn c_articulated_refuses_bad_input() {
    let p = defaults();
    let mut h: *mut TankerArticulatedModel = ptr::null_mut();
    assert_eq!(
        tanker_articulated_new(ptr::null(), ptr::null(), &mut h),
        TankerStatus::TankerNullPointer
    );
    assert!(h.is_null());
    assert_eq!(
        tanker_articulated_new(&p, ptr::null(), ptr::null_mut()),
        TankerStatus::TankerNullPointer
    );
    let mut bad = p;
    bad.mode = 7;
    assert_eq!(
        tanker_articulated_new(&bad, ptr::null(), &mut h),
        TankerStatus::TankerInvalidArgument
    );
    let msg = unsafe { CStr::from_ptr(tanker_last_error()) }
        .to_str()
        .unwrap()
        .to_owned();
    assert!(msg.contains("mode = 7"), "{msg}");
    let mut bad = p;
    bad.yaw.cornering_stiffness[1] = -1.0;
    assert_eq!(
        tanker_articulated_new(&bad, ptr::null(), &mut h),
        TankerStatus::TankerInvalidArgument
    );
    let msg = unsafe { CStr::from_ptr(tanker_last_error()) }
        .to_str()
        .unwrap()
        .to_owned();
    assert!(msg.contains("tractor.cornering_stiffness_2"), "{msg}");
    assert_eq!(
        tanker_articulated_new(&p, ptr::null(), &mut h),
        TankerStatus::TankerOk
    );
    let good = TankerArticulatedInputs {
        steer: 0.01,
        a_y: 0.0,
        fills: [0.6; 4],
    };
    assert_eq!(
        tanker_articulated_step(h, 0.01, &good, ptr::null_mut()),
        TankerStatus::TankerOk
    );
    let mut before = std::mem::MaybeUninit::<TankerArticulatedOutputs>::uninit();
    tanker_articulated_outputs(h, before.as_mut_ptr());
    let before = unsafe { before.assume_init() };
    let wrong = TankerArticulatedInputs {
        fills: [0.6, 0.6, 1.5, 0.6],
        ..good
    };
    assert_eq!(
        tanker_articulated_step(h, 0.01, &wrong, ptr::null_mut()),
        TankerStatus::TankerInvalidArgument
    );
    let msg = unsafe { CStr::from_ptr(tanker_articulated_last_error(h)) }
        .to_str()
        .unwrap()
        .to_owned();
    assert!(msg.contains("fill_3") && msg.contains("1.5"), "{msg}");
    assert_eq!(
        tanker_articulated_step(h, -1.0, &good, ptr::null_mut()),
        TankerStatus::TankerInvalidArgument
    );
    assert_eq!(
        tanker_articulated_step(h, 0.01, ptr::null(), ptr::null_mut()),
        TankerStatus::TankerNullPointer
    );
    assert_eq!(
        tanker_articulated_step(ptr::null_mut(), 0.01, &good, ptr::null_mut()),
        TankerStatus::TankerNullPointer
    );
    let mut after = std::mem::MaybeUninit::<TankerArticulatedOutputs>::uninit();
    tanker_articulated_outputs(h, after.as_mut_ptr());
    assert_eq!(unsafe { after.assume_init() }, before);
    assert_eq!(
        tanker_articulated_outputs(h, ptr::null_mut()),
        TankerStatus::TankerNullPointer
    );
    tanker_articulated_free(h);
    tanker_articulated_free(ptr::null_mut());
}

fn last_error() -> String {
    unsafe { CStr::from_ptr(tanker_last_error()) }
        .to_str()
        .unwrap()
        .to_owned()
}

/// The tractor-semitrailer's own parameters set by the FMU's names (`semitrailer.k_f3`,
/// `tractor.wheelbase`, `semitrailer.cornering_stiffness_3`) land in the C struct's fields, and a
/// run with them equals the core's run with the same parameters bit for bit; a value outside a
/// parameter's range or an unknown name is refused by name and leaves the struct unchanged.
#[test]
fn c_articulated_own_parameters_by_name() {
    let mut p = defaults();
    let set = |p: &mut TankerArticulatedParams, name: &std::ffi::CStr, v: f64| {
        tanker_articulated_params_set(p, name.as_ptr(), v)
    };
    assert_eq!(
        set(&mut p, c"semitrailer.k_f3", 250e3),
        TankerStatus::TankerOk
    );
    assert_eq!(
        set(&mut p, c"tractor.wheelbase", 4.2),
        TankerStatus::TankerOk
    );
    assert_eq!(
        set(&mut p, c"semitrailer.cornering_stiffness_3", 7e5),
        TankerStatus::TankerOk
    );
    assert_eq!(p.roll.k_f3, 250e3);
    assert_eq!(p.yaw.tractor_wheelbase, 4.2);
    assert_eq!(p.yaw.cornering_stiffness, [4.0889e5, 9.1361e5, 7e5]);
    let kept = p;
    assert_eq!(
        set(&mut p, c"semitrailer.t_3", 20.0),
        TankerStatus::TankerInvalidArgument
    );
    assert!(last_error().contains("semitrailer.t_3 = 20 is invalid: must be <= 4 m"));
    assert_eq!(
        set(&mut p, c"tractor.kappa_fr", -0.1),
        TankerStatus::TankerInvalidArgument
    );
    assert!(last_error().contains("tractor.kappa_fr = -0.1 is invalid: must lie in [0, 1]"));
    assert_eq!(
        set(&mut p, c"trailer.k_f3", 1.0),
        TankerStatus::TankerInvalidArgument
    );
    assert!(last_error().contains("trailer.k_f3 = 1 is invalid: is no parameter"));
    assert_eq!(p, kept);
    assert_eq!(
        tanker_articulated_params_set(&mut p, ptr::null(), 1.0),
        TankerStatus::TankerNullPointer
    );

    let mut c = ArticulatedConfig::default();
    c.vehicle.roll.k_f3 = 250e3;
    c.vehicle.yaw.tractor_wheelbase = 4.2;
    c.vehicle.yaw.cornering_stiffness[2] = 7e5;
    let mut h: *mut TankerArticulatedModel = ptr::null_mut();
    assert_eq!(
        tanker_articulated_new(&p, ptr::null(), &mut h),
        TankerStatus::TankerOk
    );
    let mut core = Model::new(c).unwrap();
    let mut default_core = Model::new(ArticulatedConfig::default()).unwrap();
    let mut u = std::mem::MaybeUninit::<TankerArticulatedInputs>::uninit();
    assert_eq!(
        tanker_articulated_inputs_default(u.as_mut_ptr()),
        TankerStatus::TankerOk
    );
    let mut u = unsafe { u.assume_init() };
    assert_eq!(u.fills, Inputs::default().fills);
    let mut out = std::mem::MaybeUninit::<TankerArticulatedOutputs>::uninit();
    for k in 0..1000 {
        u.steer = 0.03 * (3.0 * k as f64 * 1e-3).sin();
        assert_eq!(
            tanker_articulated_step(h, 1e-3, &u, out.as_mut_ptr()),
            TankerStatus::TankerOk
        );
        for m in [&mut core, &mut default_core] {
            m.set_inputs(Inputs {
                steer: u.steer,
                ..Inputs::default()
            })
            .unwrap();
            m.step(1e-3).unwrap();
        }
    }
    let o = unsafe { out.assume_init() };
    assert_eq!(o.roll_angles, core.outputs().roll_angles);
    assert_eq!(o.load_transfer_ratios, core.outputs().load_transfer_ratios);
    assert_ne!(o.roll_angles, default_core.outputs().roll_angles);
    tanker_articulated_free(h);
}

/// `valid`, `lifted` and the last warning: a configuration warning of the tractor-semitrailer's own
/// masses at creation (3000 kg/m3 in its 12 m tank); in mode roll_plane at 0.6 g (above its
/// rollover threshold) the outputs' `lifted` is abs(LTR_i) >= 1 per axle group, `wheel_lift` any
/// of them, `valid` the core's, and the loss of validity is the last warning with its time.
#[test]
fn c_articulated_valid_lifted_and_last_warning() {
    let mut p = defaults();
    p.roll.liquid_density = 3000.0;
    let mut h: *mut TankerArticulatedModel = ptr::null_mut();
    assert_eq!(
        tanker_articulated_new(&p, ptr::null(), &mut h),
        TankerStatus::TankerOk
    );
    let w = unsafe { CStr::from_ptr(tanker_articulated_last_warning(h)) }
        .to_str()
        .unwrap()
        .to_owned();
    assert!(
        w.contains("full liquid mass / empty vehicle mass = 5.2"),
        "{w}"
    );
    tanker_articulated_free(h);
    assert_eq!(
        unsafe { CStr::from_ptr(tanker_articulated_last_warning(ptr::null())) }.to_bytes(),
        b""
    );

    let mut p = defaults();
    p.mode = 2;
    assert_eq!(
        tanker_articulated_new(&p, ptr::null(), &mut h),
        TankerStatus::TankerOk
    );
    let mut core = Model::new(ArticulatedConfig {
        mode: tanker_slosh::Mode::RollPlane,
        ..ArticulatedConfig::default()
    })
    .unwrap();
    let u = TankerArticulatedInputs {
        steer: 0.0,
        a_y: 0.6 * tanker_slosh::G,
        fills: [0.6; 4],
    };
    let mut out = std::mem::MaybeUninit::<TankerArticulatedOutputs>::uninit();
    let (mut lifted_at, mut invalid_at) = (None, None);
    for k in 1..=3000 {
        assert_eq!(
            tanker_articulated_step(h, 1e-3, &u, out.as_mut_ptr()),
            TankerStatus::TankerOk,
            "{:?}",
            unsafe { CStr::from_ptr(tanker_articulated_last_error(h)) }
        );
        core.set_inputs(Inputs {
            a_y: u.a_y,
            ..Inputs::default()
        })
        .unwrap();
        core.step(1e-3).unwrap();
        let o = unsafe { out.assume_init() };
        let e = core.outputs();
        for i in 0..3 {
            assert_eq!(o.lifted[i], (o.load_transfer_ratios[i].abs() >= 1.0) as i32);
        }
        assert_eq!(o.wheel_lift, o.lifted.contains(&1) as i32);
        assert_eq!(o.valid, e.valid as i32);
        if o.valid == 0 && invalid_at.is_none() {
            invalid_at = Some(k);
        }
        if o.wheel_lift == 1 {
            lifted_at = Some(k);
            assert_eq!(o.valid, 0, "a lifted wheel is not valid");
            break;
        }
    }
    let (lifted_at, invalid_at) = (lifted_at.expect("0.6 g lifts"), invalid_at.unwrap());
    assert!(invalid_at <= lifted_at);
    let w = unsafe { CStr::from_ptr(tanker_articulated_last_warning(h)) }
        .to_str()
        .unwrap()
        .to_owned();
    assert!(
        w.contains("s: the model leaves its range of validity: "),
        "{w}"
    );
    tanker_articulated_free(h);
}

/// tanker_articulated_params_tank gives the defaults with a paper tank's section; a code that is
/// no tank is refused by name.
#[test]
fn c_articulated_params_tank() {
    let mut p = std::mem::MaybeUninit::<TankerArticulatedParams>::uninit();
    assert_eq!(
        tanker_articulated_params_tank(5, p.as_mut_ptr()),
        TankerStatus::TankerOk
    );
    let p = unsafe { p.assume_init() };
    let t5 = tanker_slosh::TankPreset::T5.section();
    assert_eq!((p.tank_half_width, p.tank_half_height), (t5.a, t5.b));
    assert_eq!(p.roll, defaults().roll);
    let mut q = std::mem::MaybeUninit::<TankerArticulatedParams>::uninit();
    assert_eq!(
        tanker_articulated_params_tank(9, q.as_mut_ptr()),
        TankerStatus::TankerInvalidArgument
    );
    assert!(last_error().contains("tank = 9"), "{}", last_error());
    assert_eq!(
        tanker_articulated_params_tank(1, ptr::null_mut()),
        TankerStatus::TankerNullPointer
    );
}

/// The tractor-semitrailer's Magic Formula tyres through the C ABI (docs/model.md 11.4): the
/// defaults are linear tyres on a dry road with 1, 4, 4 tyres per side; with `tyres = 2` and a
/// road of friction 0.2 a 0.1 rad road-wheel step equals the core's run with the same tyres bit for
/// bit and slides (`sliding` 1, no wheel lifted); bad tyre values are refused by name.
#[test]
fn c_articulated_magic_formula_tyres_slide_as_the_core() {
    use tanker_slosh::articulated::AxleTyres;
    use tanker_slosh::tyre::Tyres;
    let p = defaults();
    let d = AxleTyres::default();
    assert_eq!(
        (p.tyres, p.road_friction, p.tyres_per_side),
        (1, d.road_friction, d.tyres_per_side)
    );
    let p = TankerArticulatedParams {
        tyres: 2,
        road_friction: 0.2,
        ..p
    };
    let inputs = TankerArticulatedInputs {
        steer: 0.1,
        a_y: 0.0,
        fills: [0.6; 4],
    };
    let mut h: *mut TankerArticulatedModel = ptr::null_mut();
    assert_eq!(
        tanker_articulated_new(&p, &inputs, &mut h),
        TankerStatus::TankerOk,
        "{}",
        last_error()
    );
    let mut core = Model::with_inputs(
        ArticulatedConfig {
            tyres: AxleTyres {
                tyres: Tyres::MagicFormula,
                road_friction: 0.2,
                ..d
            },
            ..ArticulatedConfig::default()
        },
        Inputs {
            steer: 0.1,
            fills: inputs.fills,
            ..Inputs::default()
        },
    )
    .unwrap();
    let mut out = std::mem::MaybeUninit::<TankerArticulatedOutputs>::uninit();
    let (mut slid, mut lifted) = (false, false);
    for _ in 0..1500 {
        assert_eq!(
            tanker_articulated_step(h, 1e-3, &inputs, out.as_mut_ptr()),
            TankerStatus::TankerOk
        );
        core.step(1e-3).unwrap();
        let o = unsafe { out.assume_init() };
        assert_eq!(o.roll_angles, core.outputs().roll_angles);
        assert_eq!(o.lateral_acceleration, core.outputs().lateral_acceleration);
        assert_eq!(o.sliding, core.sliding() as i32);
        slid |= o.sliding == 1;
        lifted |= o.wheel_lift == 1;
    }
    assert!(slid && !lifted, "slid {slid}, lifted {lifted}");
    tanker_articulated_free(h);
    for (bad, want) in [
        (TankerArticulatedParams { tyres: 3, ..p }, "tyres = 3"),
        (
            TankerArticulatedParams {
                road_friction: 2.5,
                ..p
            },
            "road_friction",
        ),
        (
            TankerArticulatedParams {
                tyres_per_side: [1, 4, 0],
                ..p
            },
            "tyres_per_side_3",
        ),
    ] {
        assert_eq!(
            tanker_articulated_new(&bad, ptr::null(), &mut h),
            TankerStatus::TankerInvalidArgument
        );
        let msg = last_error();
        assert!(msg.contains(want), "{msg}");
    }
}
