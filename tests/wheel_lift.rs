//! MODEL.md section 11's checks of the single unit through the wheel lift (docs/model.md section
//! 11.2): the rigid-contact hybrid against section 5's model before any lift, a rigid vehicle on
//! the tilt table and in a slow ramp steer against T / (2 h), slide or roll by friction, the energy
//! criterion of a released unit, and a lane change that lifts a wheel briefly and lands.

use tanker_slosh::maneuver::{Maneuver, ManeuverKind};
use tanker_slosh::rollover::dynamic::{
    dynamic_threshold, steady_state_threshold, SingleUnit, ThresholdSettings,
};
use tanker_slosh::rollover::through_lift::{critical_steer, run_through, Criterion, EndState};
use tanker_slosh::tyre::{Tyres, TRUCK_315_80_R22_5};
use tanker_slosh::vehicle::lift::{Contact, Drive, LiftConfig, LiftModel, Phase};
use tanker_slosh::{Inputs, LiquidModel, Mode, Model, ModelConfig, G};

fn unilateral(tyres: Tyres, road_friction: f64) -> LiftConfig {
    LiftConfig {
        contact: Contact::Unilateral,
        tyres,
        road_friction,
        ..LiftConfig::default()
    }
}

/// A rigid vehicle: the liquid rigid at its centroid, the suspension 1e8 N m/rad (a roll of about
/// 1e-4 rad at the tipping point) and damped, the tyres rigid as in section 5.
fn rigid(mode: Mode) -> ModelConfig {
    let mut cfg = ModelConfig {
        mode,
        liquid: LiquidModel::Rigid,
        ..ModelConfig::default()
    };
    cfg.truck.roll_stiffness = 1e8;
    cfg.truck.roll_damping = 1e6;
    cfg
}

/// T / (2 h) of the unit at rest (h its centre-of-gravity height over the road).
fn static_ratio(m: &LiftModel) -> f64 {
    let (h, _, _) = m.rest_properties();
    m.model().config().truck.track_width / (2.0 * h)
}

/// A 0.5 Hz single-sine lane change of road-wheel amplitude `amp` [rad] (steering ratio 1), then
/// straight on.
fn sine(amp: f64) -> impl Fn(f64) -> f64 + Copy {
    move |t: f64| {
        if t < 2.0 {
            amp * (std::f64::consts::PI * t).sin()
        } else {
            0.0
        }
    }
}

/// Section 5's model of `cfg` at rest at volume fill `fill`.
fn section_5(cfg: ModelConfig, fill: f64) -> Model {
    Model::with_inputs(
        cfg,
        Inputs {
            fill,
            ..Inputs::default()
        },
    )
    .unwrap()
}

/// Check 1: before any lift the unilateral model with linear tyres equals section 5's model:
/// roll angle and LTR in a lane change that lifts no wheel, within 1e-6 of their peaks, sampled
/// every 10 ms over 5 s (two independent codes: the fused right-hand side of `Model` and the plain
/// 5x5 assembly of the wheel-lift model).
#[test]
fn unilateral_equals_bilateral_before_any_lift() {
    let steer = sine(0.02);
    for liquid in [LiquidModel::Sloshing, LiquidModel::Rigid] {
        let cfg = ModelConfig {
            liquid,
            ..ModelConfig::default()
        };
        let mut a = section_5(cfg, 0.6);
        let mut b = LiftModel::new(cfg, unilateral(Tyres::Linear, 1.0), 0.6).unwrap();
        let (mut peak_phi, mut peak_ltr, mut d_phi, mut d_ltr, mut d_theta) =
            (0.0f64, 0.0f64, 0.0f64, 0.0f64, 0.0f64);
        for _ in 0..500 {
            a.step_steered(0.01, steer).unwrap();
            b.step_driven(0.01, |t| Drive {
                steer: steer(t),
                ..Drive::default()
            })
            .unwrap();
            let (oa, ob) = (a.outputs(), b.outputs());
            assert_eq!(b.phase(), Phase::Contact);
            peak_phi = peak_phi.max(oa.roll_angle.abs());
            peak_ltr = peak_ltr.max(oa.load_transfer_ratio.abs());
            d_phi = d_phi.max((oa.roll_angle - ob.roll_angle).abs());
            d_ltr = d_ltr.max((oa.load_transfer_ratio - ob.load_transfer_ratio).abs());
            d_theta = d_theta.max((oa.pendulum_angle - ob.pendulum_angle).abs());
            assert!(ob.valid, "{ob:?}");
        }
        assert!(peak_ltr > 0.1 && peak_ltr < 0.9, "{peak_ltr}");
        assert!(
            d_phi <= 1e-6 * peak_phi,
            "{liquid:?}: {d_phi} of {peak_phi}"
        );
        assert!(
            d_ltr <= 1e-6 * peak_ltr,
            "{liquid:?}: {d_ltr} of {peak_ltr}"
        );
        assert!(d_theta <= 1e-6, "{liquid:?}: {d_theta}");
        assert_eq!(b.lifts(), 0);
    }
}

/// Check 2a: a rigid vehicle on the tilt table, tilted at 0.5 deg/s, lifts all wheels of one side
/// at tan(angle) = T / (2 h) within 1%, and then tips over.
#[test]
fn rigid_vehicle_tilt_table_tips_at_t_over_2h() {
    let mut m =
        LiftModel::new(rigid(Mode::RollPlane), unilateral(Tyres::Linear, 1.0), 0.6).unwrap();
    let ratio = static_ratio(&m);
    let rate = 0.5f64.to_radians();
    let mut lift_tilt = None;
    for _ in 0..20_000 {
        m.step_driven(0.01, |t| Drive {
            tilt: rate * t,
            ..Drive::default()
        })
        .unwrap();
        if lift_tilt.is_none() && m.lifts() > 0 {
            lift_tilt = Some(m.drive().tilt);
        }
        if m.outputs().rolled_over {
            break;
        }
    }
    let tilt = lift_tilt.expect("no lift");
    let err = tilt.tan() / ratio - 1.0;
    assert!(
        err.abs() < 0.01,
        "tan {} vs T/2h {ratio}: {err}",
        tilt.tan()
    );
    assert!(m.outputs().rolled_over, "{:?}", m.outputs());
    assert_eq!(m.landings(), 0);
    println!(
        "tilt table: tan {:.5} at {:.3} deg, T/(2h) {ratio:.5}, relative {err:.2e}",
        tilt.tan(),
        tilt.to_degrees()
    );
}

/// Check 2b: the same rigid vehicle in a slow ramp steer at 20 m/s (0.005 rad/s of road-wheel
/// angle) first lifts at a_y = g T / (2 h) within 1% and tips.
#[test]
fn rigid_vehicle_ramp_steer_tips_at_g_t_over_2h() {
    let mut m = LiftModel::new(rigid(Mode::Vehicle), unilateral(Tyres::Linear, 1.0), 0.6).unwrap();
    let ratio = static_ratio(&m);
    let mut lift_ay = None;
    for _ in 0..4_000 {
        m.step_driven(0.01, |t| Drive {
            steer: 0.005 * t,
            ..Drive::default()
        })
        .unwrap();
        if lift_ay.is_none() && m.lifts() > 0 {
            lift_ay = Some(m.outputs().lateral_acceleration);
        }
        if m.outputs().rolled_over {
            break;
        }
    }
    let ay = lift_ay.expect("no lift");
    let err = ay / (G * ratio) - 1.0;
    assert!(err.abs() < 0.01, "a_y {ay} vs g T/2h {}: {err}", G * ratio);
    assert!(m.outputs().rolled_over);
    println!(
        "ramp steer: a_y at lift {ay:.4} m/s^2, g T/(2h) {:.4}, relative {err:.2e}",
        G * ratio
    );
}

/// The friction coefficient of the whole vehicle: the sum of the tyres' peaks D over the weight,
/// with each axle's static load shared by `sides` sides (2: both, at rest; 1: all on the outer
/// tyres, at lift-off).
fn vehicle_friction(m: &LiftModel, road_friction: f64, sides: u32) -> f64 {
    let (_, mass, _) = m.rest_properties();
    let tr = &m.model().config().truck;
    let l = tr.front_axle_distance + tr.rear_axle_distance;
    let n = m.lift_config().tyres_per_side;
    let mut sum = 0.0;
    for (share, per_side) in [
        (tr.rear_axle_distance / l, n.front),
        (tr.front_axle_distance / l, n.rear),
    ] {
        let tyres = f64::from(sides * per_side);
        let fz = share * mass * G / tyres;
        sum += tyres * TRUCK_315_80_R22_5.friction(fz, road_friction) * fz;
    }
    sum / (mass * G)
}

/// Check 4: slide or roll. With the tyres' peak friction below T / (2 h) the rigid vehicle in a
/// ramp steer slides: a_y saturates at about that friction times g (within 10% below and 2% above
/// the static axle loads' value) and no wheel lifts; above it, it lifts and tips. The friction is
/// below or above T / (2 h) both at the static loads and with all load on the outer tyres (load
/// sensitivity lowers it there): lambda_mu 0.4 and 1.3. (On the data's dry road, lambda_mu = 1,
/// the default truck's 0.76 at rest and 0.71 at lift-off straddle nothing but lie within 2% of its
/// T / (2 h) = 0.70: a marginal case, left out.)
#[test]
fn slides_below_t_over_2h_and_tips_above() {
    for (road_friction, slides) in [(0.4, true), (1.3, false)] {
        let mut m = LiftModel::new(
            rigid(Mode::Vehicle),
            unilateral(Tyres::MagicFormula, road_friction),
            0.6,
        )
        .unwrap();
        let (mu, mu_lift, ratio) = (
            vehicle_friction(&m, road_friction, 2),
            vehicle_friction(&m, road_friction, 1),
            static_ratio(&m),
        );
        assert_eq!(slides, mu < ratio, "{mu} {ratio}");
        assert_eq!(slides, mu_lift < ratio, "{mu_lift} {ratio}");
        let (mut ay_max, mut slid) = (0.0f64, false);
        for _ in 0..3_000 {
            m.step_driven(0.01, |t| Drive {
                steer: 0.01 * t,
                ..Drive::default()
            })
            .unwrap();
            let o = m.outputs();
            ay_max = ay_max.max(o.lateral_acceleration.abs());
            slid |= o.sliding;
            if o.rolled_over {
                break;
            }
        }
        let o = m.outputs();
        println!("lambda_mu {road_friction}: mu {mu:.4} (at lift-off {mu_lift:.4}), T/2h {ratio:.4}, a_y max {:.4} g, lifts {}, rolled over {}", ay_max / G, m.lifts(), o.rolled_over);
        if slides {
            assert_eq!(m.lifts(), 0);
            assert!(slid);
            assert!(
                ay_max <= 1.02 * mu * G && ay_max >= 0.9 * mu * G,
                "{ay_max} {mu}"
            );
        } else {
            assert!(m.lifts() > 0 && o.rolled_over, "{o:?}");
        }
    }
}

/// Check 5: the energy criterion. The rigid unit at rest on level ground, just lifted (psi = 0)
/// and released with roll rate w about its outer contact, tips when w exceeds
/// sqrt(2 m g (r - h) / I_o), r = sqrt(h^2 + (T/2)^2), and lands again below it (2% either side).
#[test]
fn released_unit_tips_exactly_past_the_energy_criterion() {
    let mut m =
        LiftModel::new(rigid(Mode::RollPlane), unilateral(Tyres::Linear, 1.0), 0.6).unwrap();
    let (h, mass, io) = m.rest_properties();
    let half = 0.5 * m.model().config().truck.track_width;
    let r = (h * h + half * half).sqrt();
    let w_c = (2.0 * mass * G * (r - h) / io).sqrt();
    for (factor, tips) in [(0.98, false), (1.02, true)] {
        for side in [1i8, -1] {
            let w = factor * w_c * f64::from(side);
            let mut x = [0.0; 8];
            x[7] = w;
            m.set_state(0.0, x, Phase::Pivot(side), Drive::default())
                .unwrap();
            for _ in 0..1_000 {
                m.step(0.01).unwrap();
                if m.outputs().rolled_over || m.phase() == Phase::Contact {
                    break;
                }
            }
            assert_eq!(
                m.outputs().rolled_over,
                tips,
                "{factor} {side}: {:?}",
                m.outputs()
            );
            assert_eq!(m.phase() == Phase::Contact, !tips);
        }
    }
}

/// Check 6: a lane change that lifts the wheels briefly lands again and goes on: the truck of
/// section 5 at 20 m/s in a 0.5 Hz single sine of 1.15 times the amplitude that first reaches
/// |LTR| = 1 in section 5's model (scaled from a run at 0.02 rad), with the liquid rigid and
/// sloshing. It lifts, lands with a stated impact loss, and goes on in contact (no lift in its last
/// 4 s); the lift never turns `valid` false (the limits that do not concern the lift may: the
/// suspension's bump stops at 0.15 rad, the pendulum's 0.5 rad and the linear tyre's 0.07 rad of
/// slip, which a lane change this hard on the paper's soft truck passes; `invalid` names them).
#[test]
fn lane_change_lifts_briefly_and_lands() {
    for liquid in [LiquidModel::Rigid, LiquidModel::Sloshing] {
        let cfg = ModelConfig {
            liquid,
            ..ModelConfig::default()
        };
        let mut probe = section_5(cfg, 0.6);
        let mut peak = 0.0f64;
        for _ in 0..400 {
            probe.step_steered(0.01, sine(0.02)).unwrap();
            peak = peak.max(probe.outputs().load_transfer_ratio.abs());
        }
        let amp = 1.15 * 0.02 / peak;
        let mut m = LiftModel::new(cfg, unilateral(Tyres::Linear, 1.0), 0.6).unwrap();
        let steer = sine(amp);
        let mut lift_max = 0.0f64;
        for _ in 0..800 {
            m.step_driven(0.01, |t| Drive {
                steer: steer(t),
                ..Drive::default()
            })
            .unwrap();
            let o = m.outputs();
            lift_max = lift_max.max(o.lift_height[0]);
            assert!(!o.rolled_over, "{o:?}");
            assert!(
                o.valid
                    || o.invalid.is_some_and(|w| {
                        w.contains("pendulum") || w.contains("slip angle") || w.contains("|phi|")
                    }),
                "{o:?}"
            );
            if o.time > 4.0 {
                assert_eq!(m.phase(), Phase::Contact, "{o:?}");
            }
            assert!(o.load_transfer_ratio.abs() <= 1.0 + 1e-9, "{o:?}");
            if m.phase() != Phase::Contact {
                assert!((o.load_transfer_ratio.abs() - 1.0).abs() < 1e-9, "{o:?}");
            }
        }
        println!(
            "{liquid:?} lane change at {amp:.5} rad: {} lifts, {} landings, lift height max {:.4} m, impact loss {:.2} J",
            m.lifts(),
            m.landings(),
            lift_max,
            m.impact_energy_loss()
        );
        assert!(m.lifts() >= 1 && m.landings() == m.lifts());
        assert!(lift_max > 0.0 && lift_max < 0.5);
        assert!(m.impact_energy_loss() > 0.0);
    }
}

/// Check 6, the energy: without damping (suspension and slosh) a unit released on level ground
/// with 0.7 times the tipping roll rate about its outer contact swings, lands, lifts again as the
/// suspension and the liquid swing, and lands again; its mechanical energy stays constant within
/// 1e-6 of itself while it pivots and while it stands, and each landing takes exactly the
/// impact's stated loss (the energy plus the summed losses is constant). The equations come from
/// D'Alembert's principle, not from this energy, so this checks them.
#[test]
fn energy_changes_only_at_the_landings_by_the_impact_loss() {
    for liquid in [LiquidModel::Rigid, LiquidModel::Sloshing] {
        let mut cfg = ModelConfig {
            mode: Mode::RollPlane,
            liquid,
            ..ModelConfig::default()
        };
        cfg.truck.roll_damping = 0.0;
        cfg.solver.tolerance = 1e-10;
        let mut m = LiftModel::new(cfg, unilateral(Tyres::Linear, 1.0), 0.6).unwrap();
        let (h, mass, io) = m.rest_properties();
        let half = 0.5 * cfg.truck.track_width;
        let w_c = (2.0 * mass * G * ((h * h + half * half).sqrt() - h) / io).sqrt();
        let mut x = [0.0; 8];
        x[7] = 0.7 * w_c;
        m.set_state(0.0, x, Phase::Pivot(1), Drive::default())
            .unwrap();
        let e0 = m.mechanical_energy().unwrap();
        let mut worst = 0.0f64;
        for _ in 0..600 {
            m.step(0.005).unwrap();
            let e = m.mechanical_energy().unwrap() + m.impact_energy_loss();
            worst = worst.max((e - e0).abs());
        }
        println!(
            "{liquid:?}: {} landings, impact loss {:.3} J of {:.3} J kinetic, worst energy drift {worst:.3e} J",
            m.landings(),
            m.impact_energy_loss(),
            0.5 * io * (0.7 * w_c).powi(2)
        );
        assert!(m.landings() >= 1);
        assert!(m.impact_energy_loss() > 0.0);
        let kinetic = 0.5 * io * (0.7 * w_c).powi(2);
        assert!(worst <= 1e-6 * kinetic, "{worst} of {kinetic}");
    }
}

/// Bad wheel-lift parameters are refused by name with their limits; the tank mode is refused.
#[test]
fn bad_parameters_are_refused() {
    let cfg = ModelConfig::default();
    for bad in [0.0, -1.0, 2.5, f64::NAN] {
        let e = LiftModel::new(cfg, unilateral(Tyres::MagicFormula, bad), 0.6).unwrap_err();
        assert!(
            e.to_string().contains("road_friction") && e.to_string().contains("(0, 2]"),
            "{e}"
        );
    }
    let mut l = unilateral(Tyres::MagicFormula, 1.0);
    l.tyres_per_side.rear = 0;
    let e = LiftModel::new(cfg, l, 0.6).unwrap_err();
    assert!(e.to_string().contains("tyres_per_side.rear"), "{e}");
    let tank = ModelConfig {
        mode: Mode::Tank,
        ..cfg
    };
    assert!(LiftModel::new(tank, l, 0.6).is_err());
    let mut neg = cfg;
    neg.truck.roll_stiffness = -1.0;
    let e = LiftModel::new(neg, unilateral(Tyres::Linear, 1.0), 0.6).unwrap_err();
    assert!(e.to_string().contains("roll_stiffness"), "{e}");
}

/// The criteria of `tanker rollover --criterion` on the paper's truck (T3, fill 0.5, 20 m/s, a
/// 0.5 Hz lane change, steering ratio 20): the first-lift threshold of the wheel-lift model equals
/// section 9's (the bisection of `dynamic_threshold` on section 5's model, another code) within
/// the two brackets' widths; the two-inch and tip thresholds lie above it in that order, and the
/// tip threshold's critical run ends tipped.
#[test]
fn criteria_thresholds_are_ordered_and_first_lift_matches_section_9() {
    let cfg = ModelConfig {
        steering_ratio: 20.0,
        ..ModelConfig::default()
    };
    let maneuver = Maneuver::new(ManeuverKind::LaneChange, 1.0);
    let mut single = SingleUnit::new(section_5(cfg, 0.5)).unwrap();
    let settings = ThresholdSettings {
        rel_tol: 1e-4,
        ..ThresholdSettings::default()
    };
    let section_9 = dynamic_threshold(&mut single, &maneuver, &settings).unwrap();
    let base = LiftModel::new(cfg, unilateral(Tyres::Linear, 1.0), 0.5).unwrap();
    let guess = maneuver.with_amplitude(section_9.critical_steer);
    let first = critical_steer(&base, &guess, Criterion::FirstLift, 0.01, 1e-4, 20.0).unwrap();
    let a1 = first.critical_steer.unwrap();
    let rel = a1 / section_9.critical_steer - 1.0;
    assert!(
        rel.abs() <= 2e-4,
        "{a1} vs {}: {rel}",
        section_9.critical_steer
    );
    assert_eq!(first.run.end_state, EndState::Recovered);
    let two = critical_steer(&base, &guess, Criterion::TwoInch, 0.01, 1e-3, 20.0).unwrap();
    let tip = critical_steer(&base, &guess, Criterion::Tip, 0.01, 1e-3, 20.0).unwrap();
    let (a2, a3) = (two.critical_steer.unwrap(), tip.critical_steer.unwrap());
    println!(
        "lane change: first lift {a1:.5} rad (section 9: {:.5}), two-inch {a2:.5} ({}), tip {a3:.5} ({}, {:.3} g)",
        section_9.critical_steer,
        two.run.end_state.name(),
        tip.run.end_state.name(),
        tip.run.peak_a_y_g
    );
    assert!(a1 < a2 && a2 < a3, "{a1} {a2} {a3}");
    assert!(two.run.max_lift_height >= 0.0508);
    assert_eq!(tip.run.end_state, EndState::Tipped);
    // Two-inch and tip need a contact that lets a wheel leave the road.
    let bilateral = LiftModel::new(cfg, LiftConfig::default(), 0.5).unwrap();
    assert!(critical_steer(&bilateral, &guess, Criterion::Tip, 0.01, 1e-3, 20.0).is_err());
}

/// The Magic Formula in the vehicle: in a gentle lane change (0.005 rad, a_y about 0.05 g) the
/// truck on Magic Formula tyres moves as the truck on linear tyres whose cornering stiffnesses are
/// the Magic Formula's at the static axle loads (`implied_cornering_stiffness`, the slope at zero
/// slip in closed form): roll and yaw rate within 2e-3 of their peaks (measured 5.8e-4 and 2.8e-4), the rest being the load
/// transfer's effect on the tyres. And the force of each axle is the sum over its tyres at each
/// side's load.
#[test]
fn magic_formula_tyres_at_small_slip_are_their_implied_linear_tyres() {
    let cfg = ModelConfig {
        liquid: LiquidModel::Rigid,
        ..ModelConfig::default()
    };
    let mf = LiftModel::new(cfg, unilateral(Tyres::MagicFormula, 1.0), 0.6).unwrap();
    let k = mf.implied_cornering_stiffness();
    let mut lin_cfg = cfg;
    (
        lin_cfg.truck.front_cornering_stiffness,
        lin_cfg.truck.rear_cornering_stiffness,
    ) = (k[0], k[1]);
    let lin = LiftModel::new(lin_cfg, unilateral(Tyres::Linear, 1.0), 0.6).unwrap();
    let steer = sine(0.005);
    let (mut a, mut b) = (mf, lin);
    let (mut peak_phi, mut peak_r, mut d_phi, mut d_r) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for _ in 0..400 {
        for m in [&mut a, &mut b] {
            m.step_driven(0.01, |t| Drive {
                steer: steer(t),
                ..Drive::default()
            })
            .unwrap();
        }
        let (oa, ob) = (a.outputs(), b.outputs());
        peak_phi = peak_phi.max(ob.roll_angle.abs());
        peak_r = peak_r.max(ob.yaw_rate.abs());
        d_phi = d_phi.max((oa.roll_angle - ob.roll_angle).abs());
        d_r = d_r.max((oa.yaw_rate - ob.yaw_rate).abs());
        // The axle forces at the model's loads, summed over the tyres apart.
        let e = a.evaluation();
        let (w, dw) = (e.normal_load, e.load_difference);
        let tr = &cfg.truck;
        let l = tr.front_axle_distance + tr.rear_axle_distance;
        for (axle, share, n) in [
            (0, tr.rear_axle_distance / l, 1.0),
            (1, tr.front_axle_distance / l, 2.0),
        ] {
            let per = |side: f64| {
                TRUCK_315_80_R22_5.lateral_force(
                    e.slip[axle],
                    share * 0.5 * (w + side * dw) / n,
                    1.0,
                )
            };
            let want = n * (per(1.0) + per(-1.0));
            assert!((e.axle_force[axle] - want).abs() <= 1e-6 * want.abs().max(1.0));
        }
    }
    println!("roll {d_phi:.3e} of {peak_phi:.3e}, yaw rate {d_r:.3e} of {peak_r:.3e}");
    assert!(d_phi <= 2e-3 * peak_phi && d_r <= 2e-3 * peak_r);
    assert!(peak_phi > 1e-3);
}

/// The single unit's counterpart of check 3: the suspended truck of section 5 (its soft suspension,
/// rigid and sloshing liquid, slosh damping 0.2 so that the liquid follows) in a slow ramp steer
/// (0.002 rad/s of road-wheel angle at 20 m/s) first lifts at the steady-turn threshold of section
/// 9 (`steady_state_threshold`: Newton on section 5's steady turn with LTR = 1, another code) within
/// 1%, and then rolls over.
#[test]
fn suspended_truck_in_a_slow_ramp_lifts_at_its_steady_turn_threshold() {
    for liquid in [LiquidModel::Rigid, LiquidModel::Sloshing] {
        let cfg = ModelConfig {
            liquid,
            slosh_damping_ratio: 0.2,
            ..ModelConfig::default()
        };
        let model = section_5(cfg, 0.6);
        let stat = steady_state_threshold(&model).unwrap();
        let mut m = LiftModel::new(cfg, unilateral(Tyres::Linear, 1.0), 0.6).unwrap();
        let mut lift_ay = None;
        for _ in 0..10_000 {
            m.step_driven(0.01, |t| Drive {
                steer: 0.002 * t,
                ..Drive::default()
            })
            .unwrap();
            if lift_ay.is_none() && m.lifts() > 0 {
                lift_ay = Some(m.outputs().lateral_acceleration);
            }
            if m.outputs().rolled_over {
                break;
            }
        }
        let ay = lift_ay.expect("no lift");
        let err = ay / stat.a_y - 1.0;
        println!(
            "{liquid:?}: lift at a_y {ay:.4} m/s^2, steady-turn threshold {:.4} ({err:.2e}); rolled over at t = {:.2} s",
            stat.a_y,
            m.time()
        );
        assert!(err.abs() < 0.01, "{ay} {}", stat.a_y);
        assert!(m.outputs().rolled_over);
    }
}

/// MODEL.md section 11's study "tip or land" on the single unit: the paper's truck (T3, 20 m/s,
/// steering ratio 20) in a 0.5 Hz lane change at the first-lift amplitude of section 9 and 10, 20
/// and 30% above it, sloshing against rigid cargo, fills 0.3, 0.5 and 0.8, unilateral contact and
/// linear tyres. Printed as docs/model.md 11.3's table; asserted: every run at or above the
/// first-lift amplitude lifts, the largest lift height grows with the amplitude until the truck
/// tips, and a tipped run at one amplitude stays tipped above it.
#[test]
fn tip_or_land_study() {
    println!("cargo    fill  first-lift steer  x1.0  x1.1  x1.2  x1.3  (end state, largest lift height [m])");
    for liquid in [LiquidModel::Sloshing, LiquidModel::Rigid] {
        for fill in [0.3, 0.5, 0.8] {
            let cfg = ModelConfig {
                steering_ratio: 20.0,
                liquid,
                ..ModelConfig::default()
            };
            let lane = Maneuver::new(ManeuverKind::LaneChange, 1.0);
            let mut single = SingleUnit::new(section_5(cfg, fill)).unwrap();
            let a0 = dynamic_threshold(&mut single, &lane, &ThresholdSettings::default())
                .unwrap()
                .critical_steer;
            let base = LiftModel::new(cfg, unilateral(Tyres::Linear, 1.0), fill).unwrap();
            let mut row = format!("{liquid:?} {fill:.1}  {a0:.4}");
            let (mut last_h, mut tipped) = (0.0, false);
            for factor in [1.0, 1.1, 1.2, 1.3] {
                // Just above the threshold (the bracket's top may sit 1e-4 above the lift).
                let a = a0 * factor * (1.0 + 1e-3);
                let r = run_through(&base, &lane.with_amplitude(a), Criterion::Tip, 0.01).unwrap();
                assert!(r.lifts >= 1, "{liquid:?} {fill} x{factor}: {r:?}");
                if tipped {
                    assert_eq!(r.end_state, EndState::Tipped, "{liquid:?} {fill} x{factor}");
                }
                if r.end_state != EndState::Tipped {
                    assert!(r.max_lift_height >= last_h, "{liquid:?} {fill} x{factor}");
                }
                tipped |= r.end_state == EndState::Tipped;
                last_h = r.max_lift_height;
                row.push_str(&format!(
                    "  {} {:.3}",
                    r.end_state.name(),
                    r.max_lift_height
                ));
            }
            println!("{row}");
        }
    }
}

/// The finite-output rule holds for the wheel-lift model too (docs/model.md appendix, "Finite
/// outputs"): a state, a drive or a snapshot at which an output is not finite (a sideslip state of
/// 1e219 overflows the Magic Formula's slip terms: the FMU's deserialization property test found
/// it) is refused naming the output, and the model is kept as it was; it steps on bit for bit as a
/// twin that saw no refusal.
#[test]
fn non_finite_outputs_are_refused_and_the_model_kept() {
    let cfg = ModelConfig {
        mode: Mode::Vehicle,
        ..ModelConfig::default()
    };
    let tyres = Tyres::MagicFormula;
    let lift = LiftConfig {
        tyres,
        ..LiftConfig::default()
    };
    let mut m = LiftModel::new(cfg, lift, 0.6).unwrap();
    let d = Drive {
        steer: -0.1,
        ..Drive::default()
    };
    m.set_drive(d).unwrap();
    m.step(0.1).unwrap();
    let twin = m.clone();
    let mut x = *m.state();
    x[0] = 2.9e219;
    let before = m.snapshot();
    let err = m
        .set_state(m.time(), x.into(), Phase::Contact, d)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("output") && err.contains("NaN"),
        "{tyres:?}: {err}"
    );
    assert_eq!(m.snapshot(), before, "{tyres:?}: kept");
    let mut s = m.snapshot();
    s.x[0] = 2.9e219;
    assert!(m.restore(&s).is_err(), "{tyres:?}: the snapshot refused");
    assert_eq!(m.snapshot(), before);
    let huge = Drive { steer: 1e308, ..d };
    if m.set_drive(huge).is_err() {
        assert_eq!(m.snapshot(), before, "{tyres:?}: kept after the drive");
    }
    let mut t = twin;
    m.step(0.1).unwrap();
    t.step(0.1).unwrap();
    assert_eq!(
        m.snapshot(),
        t.snapshot(),
        "{tyres:?}: steps on as the twin"
    );
}
