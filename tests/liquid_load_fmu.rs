//! LiquidLoad through the exported FMI 2.0 functions (docs/model.md section 10): instantiated by
//! LiquidLoad.fmu's GUID, at rest (increment 0, full = the weight), the steady lateral angle
//! tan theta = -(a_p/b_p) f_y/f_z, Co-Simulation against Model Exchange, directional derivatives
//! against central differences, ModelStructure against a central-difference Jacobian's sparsity,
//! bad inputs refused with a message, and the model descriptions.

use std::ffi::CString;

mod common;
use common::liquid_load::{vr, Load};
use common::{callbacks, Log};

use tanker_slosh::fmi2::api::*;
use tanker_slosh::fmi2::types::*;
use tanker_slosh::fmu::liquid_load::{structure, Element, LoadFmuConfig, LoadFmuInputs, N_STATES};
use tanker_slosh::fmu::variables::Causality;

const FORCES: [&str; 6] = [
    "force_x", "force_y", "force_z", "moment_x", "moment_y", "moment_z",
];

#[test]
fn at_rest_increment_is_zero_and_full_is_the_weight() {
    let inc = Load::new(FMI2_CO_SIMULATION, &[], &[]);
    for f in FORCES {
        assert_eq!(inc.get(f), 0.0, "{f}");
    }
    let full = Load::new(FMI2_CO_SIMULATION, &[], &[("load_mode", 2)]);
    let m = full.get("liquid_mass_1");
    assert!(m > 1000.0);
    assert!(
        (full.get("force_z") + m * 9.81).abs() < 1e-9 * m,
        "{}",
        full.get("force_z")
    );
    // The weight at r_G0 about O = R: moment_x = y_G0 F_z = 0, moment_y = -x_G0 F_z = 0.
    assert!(full.get("moment_x").abs() < 1e-9 && full.get("force_y").abs() < 1e-12);
}

#[test]
fn constant_lateral_force_settles_at_the_closed_form() {
    let (fy, fz) = (-1.5, 9.81);
    let l = Load::new(
        FMI2_CO_SIMULATION,
        &[("slosh_damping_ratio", 0.3)],
        &[("load_mode", 2)],
    );
    assert_eq!(l.set("specific_force_y", fy), Fmi2Status::Ok);
    let h = 0.01;
    for i in 0..3000 {
        assert_eq!(
            unsafe { fmi2DoStep(l.c, i as f64 * h, h, 1) },
            Fmi2Status::Ok
        );
    }
    let e = Element::new(LoadFmuConfig::default(), LoadFmuInputs::default()).unwrap();
    let p = e.model().pendulum(0);
    let want = (-(p.a_p / p.b_p) * fy / fz).atan();
    let theta = l.get("pendulum_angle_1");
    assert!((theta - want).abs() < 1e-6, "theta {theta} want {want}");
    let m = l.get("liquid_mass_1");
    assert!(
        (l.get("force_y") + m * fy).abs() < 1e-6 * m,
        "force_y {} vs {}",
        l.get("force_y"),
        -m * fy
    );
}

#[test]
fn co_simulation_and_model_exchange_agree() {
    let cs = Load::new(FMI2_CO_SIMULATION, &[], &[]);
    let me = Load::new(FMI2_MODEL_EXCHANGE, &[], &[]);
    for l in [&cs, &me] {
        assert_eq!(l.set("specific_force_y", 2.0), Fmi2Status::Ok);
        assert_eq!(l.set("angular_velocity_x", 0.1), Fmi2Status::Ok);
    }
    unsafe { assert_eq!(fmi2EnterContinuousTimeMode(me.c), Fmi2Status::Ok) };
    let h = 1e-3;
    let mut x = [0.0; N_STATES];
    let mut d = [0.0; N_STATES];
    for i in 0..2000 {
        unsafe { assert_eq!(fmi2DoStep(cs.c, i as f64 * h, h, 1), Fmi2Status::Ok) };
        // Classical RK4 by the host.
        let f = |x: &[f64; N_STATES], d: &mut [f64; N_STATES]| unsafe {
            assert_eq!(
                fmi2SetContinuousStates(me.c, x.as_ptr(), N_STATES),
                Fmi2Status::Ok
            );
            assert_eq!(
                fmi2GetDerivatives(me.c, d.as_mut_ptr(), N_STATES),
                Fmi2Status::Ok
            );
        };
        let mut k = [[0.0; N_STATES]; 4];
        f(&x, &mut k[0]);
        for s in 1..4 {
            let c = if s == 3 { 1.0 } else { 0.5 };
            let xs: [f64; N_STATES] = std::array::from_fn(|j| x[j] + c * h * k[s - 1][j]);
            f(&xs, &mut d);
            k[s] = d;
        }
        for j in 0..N_STATES {
            x[j] += h / 6.0 * (k[0][j] + 2.0 * k[1][j] + 2.0 * k[2][j] + k[3][j]);
        }
    }
    unsafe {
        assert_eq!(
            fmi2SetContinuousStates(me.c, x.as_ptr(), N_STATES),
            Fmi2Status::Ok
        )
    };
    for n in ["pendulum_angle_1", "force_y", "moment_x"] {
        let (a, b) = (cs.get(n), me.get(n));
        assert!(
            (a - b).abs() <= 1e-6 * a.abs().max(1.0),
            "{n}: CS {a} ME {b}"
        );
    }
}

#[test]
fn directional_derivatives_match_central_differences() {
    let l = Load::new(
        FMI2_CO_SIMULATION,
        &[("origin_x", 0.7), ("origin_z", -0.4)],
        &[("compartments", 4), ("load_mode", 2)],
    );
    for (n, v) in [
        ("specific_force_y", 1.2),
        ("angular_velocity_x", 0.2),
        ("angular_velocity_z", 0.1),
        ("angular_acceleration_x", 0.3),
    ] {
        assert_eq!(l.set(n, v), Fmi2Status::Ok);
    }
    for i in 0..50 {
        unsafe { assert_eq!(fmi2DoStep(l.c, i as f64 * 0.01, 0.01, 1), Fmi2Status::Ok) };
    }
    let unknowns: Vec<u32> = FORCES.iter().map(|n| vr(n)).collect();
    for known in [
        "specific_force_x",
        "specific_force_y",
        "specific_force_z",
        "angular_velocity_x",
        "angular_acceleration_y",
        "fill",
    ] {
        let mut exact = [0.0; 6];
        let st = unsafe {
            fmi2GetDirectionalDerivative(
                l.c,
                unknowns.as_ptr(),
                6,
                &vr(known),
                1,
                &1.0,
                exact.as_mut_ptr(),
            )
        };
        assert_eq!(st, Fmi2Status::Ok);
        let u0 = l.get(known);
        let e = 1e-5;
        let at = |v: f64| -> Vec<f64> {
            assert_eq!(l.set(known, v), Fmi2Status::Ok);
            FORCES.iter().map(|n| l.get(n)).collect()
        };
        let (p, m) = (at(u0 + e), at(u0 - e));
        at(u0);
        common::assert_central_differences(&FORCES, known, &exact, (&p, &m, e));
    }
}

#[test]
fn model_structure_equals_the_jacobian_sparsity() {
    // The union over load_mode, compartments, compartment_fills, longitudinal_slosh and
    // baffles_per_compartment at generic points.
    let mut seen: std::collections::BTreeMap<u32, std::collections::BTreeSet<u32>> =
        Default::default();
    let inputs: Vec<u32> = (0..14).collect();
    let n_out = tanker_slosh::fmu::liquid_load::OUTPUT_NAMES.len();
    for (mode, n, fills, surge, baffles) in [
        (1, 1, 1, false, 0),
        (2, 1, 2, false, 0),
        (1, 4, 2, false, 0),
        (2, 4, 1, false, 0),
        (1, 1, 1, true, 0),
        (2, 4, 2, true, 2),
        (1, 4, 1, true, 1),
    ] {
        let mut cfg = LoadFmuConfig::default();
        cfg.load.longitudinal_slosh = surge;
        cfg.load.baffles_per_compartment = baffles;
        cfg.load.longitudinal_damping_ratio = 0.05;
        cfg.load.load_mode = tanker_slosh::liquid::LoadMode::from_code(mode).unwrap();
        cfg.load.compartments = n;
        cfg.load.origin = [0.3, -0.2, 0.5];
        cfg.compartment_fills =
            tanker_slosh::fmu::plant::CompartmentFills::from_code(fills).unwrap();
        let mut u = LoadFmuInputs {
            kinematics: [0.3, 1.1, 9.5, 0.11, -0.07, 0.13, 0.21, -0.17, 0.09],
            ..LoadFmuInputs::default()
        };
        u.fill = 0.55;
        u.fills = [0.45, 0.62, 0.5, 0.7];
        let e = Element::new(cfg, u).unwrap();
        let x0: [f64; N_STATES] = std::array::from_fn(|i| {
            [0.05, -0.02, 0.04, 0.03, -0.06, 0.01, 0.02, -0.04][i % 8] * (1.0 + 0.1 * i as f64)
        });
        let eval = |u: &LoadFmuInputs, x: &[f64; N_STATES]| -> Vec<f64> {
            let mut e = e.clone();
            e.set_inputs(u).unwrap();
            e.set_me_state(0.0, x).unwrap();
            let d = e.me_rhs(&e.me_state());
            d.iter()
                .copied()
                .chain((0..n_out).map(|i| e.output(i)))
                .collect()
        };
        let base_vrs: Vec<u32> = (0..N_STATES)
            .map(|i| structure::derivative_variable(i).vr)
            .chain((0..n_out).map(|i| {
                tanker_slosh::fmu::liquid_load::variables::VARIABLES
                    .iter()
                    .find(|v| v.name == tanker_slosh::fmu::liquid_load::OUTPUT_NAMES[i])
                    .unwrap()
                    .vr
            }))
            .collect();
        let h = 1e-6;
        let mut record = |known: u32, p: Vec<f64>, m: Vec<f64>| {
            for (j, (a, b)) in p.iter().zip(&m).enumerate() {
                if ((a - b) / (2.0 * h)).abs() > 1e-6 {
                    seen.entry(base_vrs[j]).or_default().insert(known);
                }
            }
        };
        for k in &inputs {
            let shift = |s: f64| {
                let mut v = u;
                match *k {
                    0..=8 => v.kinematics[*k as usize] += s,
                    9 => v.fill += s,
                    _ => v.fills[*k as usize - 10] += s,
                }
                v
            };
            record(*k, eval(&shift(h), &x0), eval(&shift(-h), &x0));
        }
        for i in 0..N_STATES {
            let mut xp = x0;
            let mut xm = x0;
            xp[i] += h;
            xm[i] -= h;
            record(
                structure::state_variable(i).vr,
                eval(&u, &xp),
                eval(&u, &xm),
            );
        }
    }
    for v in tanker_slosh::fmu::liquid_load::variables::VARIABLES {
        let declared = match v.slot {
            tanker_slosh::fmu::variables::Slot::Derivative(i) => {
                Some(structure::derivative_dependencies(i))
            }
            // (`valid`, a discrete Boolean, has no derivative to difference: its dependencies,
            // the angles and the surge states against their limits, are tests/liquid_validity.rs'.)
            _ if v.ty == tanker_slosh::fmu::variables::Type::Boolean => continue,
            _ if v.causality == Causality::Output => structure::output_dependencies(v),
            _ => continue,
        };
        let declared: std::collections::BTreeSet<u32> = declared.unwrap().into_iter().collect();
        let measured = seen.get(&v.vr).cloned().unwrap_or_default();
        assert_eq!(declared, measured, "{}", v.name);
    }
}

#[test]
fn bad_inputs_are_refused_with_the_message_and_the_state_kept() {
    let l = Load::new(FMI2_CO_SIMULATION, &[], &[]);
    assert_eq!(l.set("specific_force_y", 1.0), Fmi2Status::Ok);
    let before = l.get("force_y");
    assert_eq!(l.set("specific_force_y", f64::NAN), Fmi2Status::Error);
    assert!(
        l.last_error().contains("specific_force_y = NaN"),
        "{}",
        l.last_error()
    );
    let l = Load::new(FMI2_CO_SIMULATION, &[], &[]);
    assert_eq!(l.set("specific_force_y", 1.0), Fmi2Status::Ok);
    assert_eq!(l.set("fill", 1.5), Fmi2Status::Error);
    assert!(l.last_error().contains("fill = 1.5"), "{}", l.last_error());
    assert_eq!(l.get("force_y"), before);
    let log = Box::new(Log::default());
    let cb = Box::new(callbacks(&log));
    let g = CString::new(tanker_slosh::fmi2::xml::liquid_load_guid()).unwrap();
    let c = unsafe {
        fmi2Instantiate(
            c"o".as_ptr(),
            FMI2_CO_SIMULATION,
            g.as_ptr(),
            std::ptr::null(),
            &*cb,
            0,
            0,
        )
    };
    let st = unsafe { fmi2SetReal(c, &vr("origin_x"), 1, &60.0) };
    assert_eq!(st, Fmi2Status::Error);
    let text = log.msgs.lock().unwrap().last().unwrap().text.clone();
    assert!(
        text.contains("origin_x = 60") && text.contains("50 m"),
        "{text}"
    );
    let st = unsafe { fmi2SetReal(c, &999, 1, &1.0) };
    assert_eq!(st, Fmi2Status::Error);
    unsafe { fmi2FreeInstance(c) };
}

#[test]
fn fmu_state_round_trips() {
    let l = Load::new(FMI2_CO_SIMULATION, &[], &[]);
    assert_eq!(l.set("specific_force_y", 1.0), Fmi2Status::Ok);
    for i in 0..10 {
        unsafe { fmi2DoStep(l.c, i as f64 * 0.01, 0.01, 1) };
    }
    let mut s: Fmi2FmuState = std::ptr::null_mut();
    unsafe { assert_eq!(fmi2GetFMUstate(l.c, &mut s), Fmi2Status::Ok) };
    let mut n = 0usize;
    unsafe { assert_eq!(fmi2SerializedFMUstateSize(l.c, s, &mut n), Fmi2Status::Ok) };
    let mut bytes = vec![0u8; n];
    unsafe {
        assert_eq!(
            fmi2SerializeFMUstate(l.c, s, bytes.as_mut_ptr() as *mut _, n),
            Fmi2Status::Ok
        )
    };
    let want = l.get("pendulum_angle_1");
    unsafe { fmi2DoStep(l.c, 0.1, 0.5, 1) };
    let mut s2: Fmi2FmuState = std::ptr::null_mut();
    unsafe {
        assert_eq!(
            fmi2DeSerializeFMUstate(l.c, bytes.as_ptr() as *const _, n, &mut s2),
            Fmi2Status::Ok
        );
        assert_eq!(fmi2SetFMUstate(l.c, s2), Fmi2Status::Ok);
    }
    assert_eq!(l.get("pendulum_angle_1").to_bits(), want.to_bits());
}

#[test]
fn model_descriptions_name_liquid_load() {
    let md = tanker_slosh::fmi2::xml::liquid_load_model_description();
    assert!(md.contains("modelIdentifier=\"LiquidLoad\""));
    assert!(md.contains(tanker_slosh::fmi2::xml::liquid_load_guid()));
    assert_ne!(
        tanker_slosh::fmi2::xml::liquid_load_guid(),
        tanker_slosh::fmi2::guid()
    );
    assert_eq!(
        md.matches("providesDirectionalDerivative=\"true\"").count(),
        2
    );
    assert!(md.contains("causality=\"calculatedParameter\""));
    assert!(md.contains("numberOfEventIndicators=\"0\""));
    // An Integer's bounds are xs:int (fmpy's schema check refused "1.0").
    assert!(md.contains("<Integer min=\"1\" max=\"4\" start=\"1\"/>"));
    let md3 = tanker_slosh::fmi3::xml::liquid_load_model_description();
    assert!(
        md3.contains("modelIdentifier=\"LiquidLoad\"") && !md3.contains("wheel_lift_indicator")
    );
    assert!(md3.contains("min=\"1\"\n      max=\"4\"") && !md3.contains("min=\"1.0\""));
    assert_eq!(
        md3.matches("providesDirectionalDerivatives=\"true\"")
            .count(),
        2
    );
}

// ---- longitudinal slosh (docs/model.md section 13) ----------------------------------------------

/// A braking step of 0.3 g.
const BRAKING: f64 = -0.3 * tanker_slosh::G;

/// An FMU instance with longitudinal slosh, `compartments` and `baffles`, load_mode full.
fn surging(ty: i32, compartments: i32, baffles: i32) -> Load {
    Load::with_bools(
        ty,
        &[("longitudinal_damping_ratio", 0.02)],
        &[
            ("compartments", compartments),
            ("baffles_per_compartment", baffles),
            ("load_mode", 2),
        ],
        &[("longitudinal_slosh", true)],
    )
}

/// The core's element configured as [`surging`].
fn surging_core(compartments: usize, baffles: usize) -> tanker_slosh::liquid::LiquidLoad {
    use tanker_slosh::liquid::{LiquidLoad, LoadConfig, LoadInputs, LoadMode};
    let cfg = LoadConfig {
        compartments,
        longitudinal_slosh: true,
        baffles_per_compartment: baffles,
        longitudinal_damping_ratio: 0.02,
        load_mode: LoadMode::Full,
        ..LoadConfig::default()
    };
    LiquidLoad::new(cfg, LoadInputs::default()).unwrap()
}

/// A braking step through the FMU gives the core's force_x bit for bit, and the liquid surges:
/// the peak force exceeds the rigid load's -m f_x.
#[test]
fn braking_step_through_the_fmu_is_the_cores() {
    for (n, b) in [(1, 0), (4, 1)] {
        let l = surging(FMI2_CO_SIMULATION, n, b);
        let mut core = surging_core(n as usize, b as usize);
        assert_eq!(l.set("specific_force_x", BRAKING), Fmi2Status::Ok);
        let mut inp = core.inputs();
        inp.motion.specific_force[0] = BRAKING;
        core.set_inputs(inp).unwrap();
        let h = 1e-3;
        let mut peak: f64 = 0.0;
        for i in 0..4000 {
            unsafe { assert_eq!(fmi2DoStep(l.c, i as f64 * h, h, 1), Fmi2Status::Ok) };
            core.step(h).unwrap();
            let o = core.outputs();
            assert_eq!(
                l.get("force_x").to_bits(),
                o.wrench.force[0].to_bits(),
                "{n} compartments, step {i}: {} against {}",
                l.get("force_x"),
                o.wrench.force[0]
            );
            assert_eq!(
                l.get("surge_displacement_1").to_bits(),
                o.surge_displacements[0].to_bits()
            );
            peak = peak.max(o.wrench.force[0]);
        }
        let m: f64 = (1..=n).map(|k| l.get(&format!("liquid_mass_{k}"))).sum();
        let rigid = -m * BRAKING;
        assert!(peak > 1.05 * rigid, "peak {peak} against rigid {rigid}");
        assert!(l.get("surge_frequency_1") > 0.0);
        assert_eq!(
            l.get("surge_frequency_1"),
            core.outputs().surge_frequencies[0]
        );
    }
}

/// Model Exchange (a host's RK4 at 1 ms over the 24 states) agrees with Co-Simulation under a
/// braking step in a turn (yaw rate: the bays' surges differ, the spread moves).
#[test]
fn co_simulation_and_model_exchange_agree_with_surge() {
    let cs = surging(FMI2_CO_SIMULATION, 4, 2);
    let me = surging(FMI2_MODEL_EXCHANGE, 4, 2);
    for l in [&cs, &me] {
        assert_eq!(l.set("specific_force_x", BRAKING), Fmi2Status::Ok);
        assert_eq!(l.set("specific_force_y", 1.0), Fmi2Status::Ok);
        assert_eq!(l.set("angular_velocity_z", 0.3), Fmi2Status::Ok);
    }
    unsafe { assert_eq!(fmi2EnterContinuousTimeMode(me.c), Fmi2Status::Ok) };
    let h = 1e-3;
    let mut x = [0.0; N_STATES];
    let f = |x: &[f64; N_STATES], d: &mut [f64; N_STATES]| unsafe {
        assert_eq!(
            fmi2SetContinuousStates(me.c, x.as_ptr(), N_STATES),
            Fmi2Status::Ok
        );
        assert_eq!(
            fmi2GetDerivatives(me.c, d.as_mut_ptr(), N_STATES),
            Fmi2Status::Ok
        );
    };
    for i in 0..3000 {
        unsafe { assert_eq!(fmi2DoStep(cs.c, i as f64 * h, h, 1), Fmi2Status::Ok) };
        let mut k = [[0.0; N_STATES]; 4];
        f(&x, &mut k[0]);
        for s in 1..4 {
            let c = if s == 3 { 1.0 } else { 0.5 };
            let xs: [f64; N_STATES] = std::array::from_fn(|j| x[j] + c * h * k[s - 1][j]);
            f(&xs, &mut k[s]);
        }
        for j in 0..N_STATES {
            x[j] += h / 6.0 * (k[0][j] + 2.0 * k[1][j] + 2.0 * k[2][j] + k[3][j]);
        }
    }
    unsafe {
        assert_eq!(
            fmi2SetContinuousStates(me.c, x.as_ptr(), N_STATES),
            Fmi2Status::Ok
        )
    };
    assert!(cs.get("surge_spread_1").abs() > 1e-6, "the spread moves");
    for n in [
        "force_x",
        "moment_y",
        "moment_z",
        "surge_displacement_1",
        "surge_displacement_4",
        "surge_rate_2",
        "surge_spread_1",
        "surge_spread_rate_4",
        "pendulum_angle_1",
    ] {
        let (a, b) = (cs.get(n), me.get(n));
        assert!(
            (a - b).abs() <= 1e-6 * a.abs().max(1.0),
            "{n}: CS {a} ME {b}"
        );
    }
}

/// The surge states' directional derivatives (Model Exchange) against central differences of
/// the derivatives and the wrench.
#[test]
fn surge_directional_derivatives_match_central_differences() {
    let me = surging(FMI2_MODEL_EXCHANGE, 4, 2);
    assert_eq!(me.set("angular_velocity_z", 0.3), Fmi2Status::Ok);
    assert_eq!(me.set("angular_velocity_y", 0.1), Fmi2Status::Ok);
    assert_eq!(me.set("angular_acceleration_z", 0.2), Fmi2Status::Ok);
    unsafe { assert_eq!(fmi2EnterContinuousTimeMode(me.c), Fmi2Status::Ok) };
    let x0: [f64; N_STATES] = std::array::from_fn(|i| 0.01 * ((i * 7 % 11) as f64 - 5.0));
    let ders: Vec<u32> = (0..N_STATES)
        .map(|i| structure::derivative_variable(i).vr)
        .collect();
    let names: Vec<String> = (0..N_STATES)
        .map(|i| structure::derivative_variable(i).name.to_string())
        .chain(FORCES.iter().map(|n| n.to_string()))
        .collect();
    let names: Vec<&str> = names.iter().map(|s| s.as_str()).collect();
    let unknowns: Vec<u32> = ders
        .iter()
        .copied()
        .chain(FORCES.iter().map(|n| vr(n)))
        .collect();
    let values = |x: &[f64; N_STATES]| -> Vec<f64> {
        let mut d = [0.0; N_STATES];
        unsafe {
            assert_eq!(
                fmi2SetContinuousStates(me.c, x.as_ptr(), N_STATES),
                Fmi2Status::Ok
            );
            assert_eq!(
                fmi2GetDerivatives(me.c, d.as_mut_ptr(), N_STATES),
                Fmi2Status::Ok
            );
        }
        d.iter()
            .copied()
            .chain(FORCES.iter().map(|n| me.get(n)))
            .collect()
    };
    for i in 8..N_STATES {
        values(&x0);
        let known = structure::state_variable(i).vr;
        let mut exact = vec![0.0; unknowns.len()];
        let st = unsafe {
            fmi2GetDirectionalDerivative(
                me.c,
                unknowns.as_ptr(),
                unknowns.len(),
                &known,
                1,
                &1.0,
                exact.as_mut_ptr(),
            )
        };
        assert_eq!(st, Fmi2Status::Ok);
        let e = 1e-5;
        let (mut xp, mut xm) = (x0, x0);
        xp[i] += e;
        xm[i] -= e;
        let (p, m) = (values(&xp), values(&xm));
        common::assert_central_differences(
            &names,
            structure::state_variable(i).name,
            &exact,
            (&p, &m, e),
        );
    }
}

/// A serialized state with the surge restores bit for bit and continues as the original; a
/// state of format 1 (before longitudinal slosh) is refused by name.
#[test]
fn fmu_state_with_surge_restores_bit_for_bit() {
    let l = surging(FMI2_CO_SIMULATION, 4, 3);
    assert_eq!(l.set("specific_force_x", BRAKING), Fmi2Status::Ok);
    assert_eq!(l.set("angular_velocity_z", 0.2), Fmi2Status::Ok);
    let h = 1e-3;
    for i in 0..300 {
        unsafe { assert_eq!(fmi2DoStep(l.c, i as f64 * h, h, 1), Fmi2Status::Ok) };
    }
    let watched = [
        "force_x",
        "moment_y",
        "moment_z",
        "surge_displacement_1",
        "surge_displacement_4",
        "surge_rate_3",
        "surge_spread_2",
        "surge_spread_rate_1",
    ];
    let read = |l: &Load| -> Vec<u64> { watched.iter().map(|n| l.get(n).to_bits()).collect() };
    let mut s: Fmi2FmuState = std::ptr::null_mut();
    unsafe { assert_eq!(fmi2GetFMUstate(l.c, &mut s), Fmi2Status::Ok) };
    let mut n = 0usize;
    unsafe { assert_eq!(fmi2SerializedFMUstateSize(l.c, s, &mut n), Fmi2Status::Ok) };
    let mut bytes = vec![0u8; n];
    unsafe {
        assert_eq!(
            fmi2SerializeFMUstate(l.c, s, bytes.as_mut_ptr() as *mut _, n),
            Fmi2Status::Ok
        )
    };
    let saved = read(&l);
    assert!(l.get("surge_displacement_1").abs() > 1e-3);
    let go_on = |l: &Load| {
        for i in 300..400 {
            unsafe { assert_eq!(fmi2DoStep(l.c, i as f64 * h, h, 1), Fmi2Status::Ok) };
        }
        read(l)
    };
    let later = go_on(&l);
    // Into a fresh instance of the same configuration.
    let k = surging(FMI2_CO_SIMULATION, 4, 3);
    let mut s2: Fmi2FmuState = std::ptr::null_mut();
    unsafe {
        assert_eq!(
            fmi2DeSerializeFMUstate(k.c, bytes.as_ptr() as *const _, n, &mut s2),
            Fmi2Status::Ok
        );
        assert_eq!(fmi2SetFMUstate(k.c, s2), Fmi2Status::Ok);
    }
    assert_eq!(read(&k), saved);
    assert_eq!(go_on(&k), later);
    // Format 1 is refused by name.
    let mut old = bytes.clone();
    old[8..12].copy_from_slice(&1u32.to_le_bytes());
    let mut s3: Fmi2FmuState = std::ptr::null_mut();
    let st = unsafe { fmi2DeSerializeFMUstate(k.c, old.as_ptr() as *const _, n, &mut s3) };
    assert_eq!(st, Fmi2Status::Error);
    assert!(
        k.last_error().contains("format version = 1 is invalid"),
        "{}",
        k.last_error()
    );
    unsafe {
        fmi2FreeFMUstate(l.c, &mut s);
        fmi2FreeFMUstate(k.c, &mut s2);
    }
}

/// The parameters are refused by name outside their limits; the switch is off by default.
#[test]
fn longitudinal_parameters_are_refused_by_name() {
    let fresh = || {
        let log = Box::new(Log::default());
        let cb = Box::new(callbacks(&log));
        let g = CString::new(tanker_slosh::fmi2::xml::liquid_load_guid()).unwrap();
        let c = unsafe {
            fmi2Instantiate(
                c"b".as_ptr(),
                FMI2_CO_SIMULATION,
                g.as_ptr(),
                std::ptr::null(),
                &*cb,
                0,
                0,
            )
        };
        assert!(!c.is_null());
        Load { c, log, _cb: cb }
    };
    let l = fresh();
    let st = unsafe { fmi2SetInteger(l.c, &vr("baffles_per_compartment"), 1, &8) };
    assert_eq!(st, Fmi2Status::Error);
    let text = l.last_error();
    assert!(
        text.contains("baffles_per_compartment = 8") && text.contains("0 to 7"),
        "{text}"
    );
    let l = fresh();
    assert_eq!(l.set("longitudinal_damping_ratio", -0.1), Fmi2Status::Error);
    assert!(
        l.last_error().contains("longitudinal_damping_ratio = -0.1"),
        "{}",
        l.last_error()
    );
    let l = Load::new(FMI2_CO_SIMULATION, &[], &[]);
    let mut b: Fmi2Boolean = 7;
    assert_eq!(
        unsafe { fmi2GetBoolean(l.c, &vr("longitudinal_slosh"), 1, &mut b) },
        Fmi2Status::Ok,
        "{}",
        l.last_error()
    );
    assert_eq!(b, FMI2_FALSE, "off by default: {}", l.last_error());
}
