//! The tractor-semitrailer with Magic Formula tyres (docs/model.md section 11.4): each axle
//! group's force is the Magic Formula of section 11.1 per tyre at each side's load, bilateral
//! contact. Checked against the closed-form linear steady state of section 8.4 with the Magic
//! Formula's cornering stiffness at the static loads (written here from section 3's loads and the
//! tyre data, not from the model), against the linear-tyre model in a small lane change, and by
//! friction: on a slippery road the truck slides (its lateral acceleration held near the tyres'
//! friction times g, no wheel lifted), on a dry one the same steer lifts a wheel.

use tanker_slosh::articulated::{ArticulatedConfig, ArticulatedParams, AxleTyres, Inputs, Model};
use tanker_slosh::quasi_static::{Method, Scenario};
use tanker_slosh::tyre::{Tyres, TRUCK_315_80_R22_5};
use tanker_slosh::{LiquidModel, Mode, TankPreset, G};

const FILLS: [f64; 4] = [0.6; 4];

fn config(tyres: Tyres, road_friction: f64, liquid: LiquidModel) -> ArticulatedConfig {
    ArticulatedConfig {
        mode: Mode::Vehicle,
        liquid,
        tyres: AxleTyres {
            tyres,
            road_friction,
            ..AxleTyres::default()
        },
        ..ArticulatedConfig::default()
    }
}

/// The static axle-group loads W_1..W_3 [N] of section 3 (the paper preset at FILLS).
fn loads() -> [f64; 3] {
    let v = ArticulatedParams::paper();
    Scenario {
        fills: FILLS,
        ..Scenario::new(v.roll, TankPreset::T3, FILLS[0], Method::Ordinary)
    }
    .loads()
    .unwrap()
    .w
}

/// 2 n K(W / (2 n)) per axle group from the tyre data (section 11.1), with the default tyre
/// counts per side.
fn implied_by_hand() -> [f64; 3] {
    let t = TRUCK_315_80_R22_5;
    let n = AxleTyres::default().tyres_per_side;
    let w = loads();
    std::array::from_fn(|i| {
        let per = w[i] / (2.0 * f64::from(n[i]));
        let k = t.pky1 * t.fz0 * (2.0 * (per / (t.pky2 * t.fz0)).atan()).sin();
        2.0 * f64::from(n[i]) * k
    })
}

fn settle(mut m: Model) -> Model {
    let mut last = *m.state();
    for _ in 0..400 {
        m.step(0.5).unwrap();
        let x = *m.state();
        if (x - last).amax() <= 1e-11 * x.amax().max(1e-300) {
            return m;
        }
        last = x;
    }
    panic!("did not settle: {:?}", m.state());
}

/// The model's implied cornering stiffness per axle group is the tyre data's at the static loads,
/// and it is the Magic Formula's slope there: the steady turn at a small steer equals section
/// 8.4's closed form with those stiffnesses (yaw rate and articulation angle within 1e-5).
#[test]
fn small_steer_steady_turn_is_the_closed_form_with_the_implied_stiffness() {
    let m = Model::with_inputs(
        config(Tyres::MagicFormula, 1.0, LiquidModel::Rigid),
        Inputs {
            steer: 1e-4,
            fills: FILLS,
            ..Inputs::default()
        },
    )
    .unwrap();
    let implied = m.bodies().implied_cornering_stiffness();
    let hand = implied_by_hand();
    for i in 0..3 {
        assert!(
            ((implied[i] - hand[i]) / hand[i]).abs() < 1e-12,
            "axle group {}: {} against {}",
            i + 1,
            implied[i],
            hand[i]
        );
    }
    let linear = ArticulatedParams::paper().yaw.cornering_stiffness;
    eprintln!("cornering stiffness per axle group: Magic Formula at the static loads {implied:?}, the preset's linear {linear:?} N/rad");
    let v = ArticulatedParams::paper();
    let g = v.geometry();
    let m_axle = loads().map(|w| w / G);
    let speed = ArticulatedConfig::default().speed;
    let (r, _, gamma) = tanker_slosh::articulated::model::linear_steady_state(
        &g,
        m_axle,
        hand,
        v.roll.kappa_fr,
        speed,
        1e-4,
    );
    let o = settle(m).outputs();
    let (er, eg) = ((o.yaw_rate - r) / r, (o.articulation_angle - gamma) / gamma);
    eprintln!("steady turn at 1e-4 rad: r {:.9e} (closed form {r:.9e}, {er:+.2e}), Gamma {:.9e} ({gamma:.9e}, {eg:+.2e})", o.yaw_rate, o.articulation_angle);
    assert!(er.abs() < 1e-5 && eg.abs() < 1e-5, "{er} {eg}");
}

/// Friction decides: a steer ramp on a road of friction 0.2 holds the tractor's lateral
/// acceleration near the tyres' friction (mu_y lambda_mu g at the axle loads, about 0.15 g) with
/// the axle groups sliding and no wheel lifted; the same ramp on a dry road (friction 1) lifts a
/// wheel before any axle group slides.
#[test]
fn slippery_road_slides_dry_road_lifts() {
    let ramp = |friction: f64| {
        let mut m = Model::with_inputs(
            config(Tyres::MagicFormula, friction, LiquidModel::Rigid),
            Inputs {
                fills: FILLS,
                ..Inputs::default()
            },
        )
        .unwrap();
        let (mut peak_ay, mut lifted, mut slid) = (0.0f64, false, false);
        // Road-wheel angle rising 0.02 rad/s for 5 s (0.1 rad).
        for k in 0..5000 {
            let t = k as f64 * 1e-3;
            let mut u = m.inputs();
            u.steer = 0.02 * t;
            m.set_inputs(u).unwrap();
            m.step(1e-3).unwrap();
            let o = m.outputs();
            peak_ay = peak_ay.max(o.lateral_acceleration.abs());
            slid |= m.sliding();
            if o.wheel_lift {
                lifted = true;
                break;
            }
        }
        (peak_ay / G, lifted, slid)
    };
    let w = loads();
    let t = TRUCK_315_80_R22_5;
    let n = AxleTyres::default().tyres_per_side;
    // The friction coefficient of each group's tyres at their static load, weighted by the load.
    let mu: f64 = (0..3)
        .map(|i| t.friction(w[i] / (2.0 * f64::from(n[i])), 0.2) * w[i])
        .sum::<f64>()
        / w.iter().sum::<f64>();
    let (ay_wet, lifted_wet, slid_wet) = ramp(0.2);
    eprintln!("friction 0.2: peak a_y {ay_wet:.4} g (tyres' mu {mu:.4}), lifted {lifted_wet}, sliding {slid_wet}");
    assert!(!lifted_wet, "no wheel lifts on the slippery road");
    assert!(slid_wet, "the axle groups reach their friction limit");
    assert!(
        ay_wet < 1.1 * mu && ay_wet > 0.8 * mu,
        "a_y {ay_wet} g held near the friction {mu}"
    );
    let (ay_dry, lifted_dry, slid_dry) = ramp(1.0);
    eprintln!("friction 1: peak a_y {ay_dry:.4} g, lifted {lifted_dry}, sliding {slid_dry}");
    assert!(lifted_dry, "the dry road lifts a wheel");
    assert!(!slid_dry, "before any axle group slides");
    assert!(ay_dry > 2.0 * ay_wet);
}

/// A small lane change with Magic Formula tyres is the linear-tyre model's with the implied
/// stiffnesses (roll, yaw rate and LTR peaks within 1e-3), sloshing cargo.
#[test]
fn small_lane_change_is_the_linear_model_with_the_implied_stiffness() {
    let implied = implied_by_hand();
    let mut lin = config(Tyres::Linear, 1.0, LiquidModel::Sloshing);
    lin.vehicle.yaw.cornering_stiffness = implied;
    let run = |cfg: ArticulatedConfig| {
        let mut m = Model::with_inputs(
            cfg,
            Inputs {
                fills: FILLS,
                ..Inputs::default()
            },
        )
        .unwrap();
        let mut peaks = [0.0f64; 3];
        for k in 0..4000 {
            let t = k as f64 * 1e-3;
            let mut u = m.inputs();
            u.steer = if t < 2.0 {
                0.002 * (std::f64::consts::PI * t).sin()
            } else {
                0.0
            };
            m.set_inputs(u).unwrap();
            m.step(1e-3).unwrap();
            let o = m.outputs();
            peaks[0] = peaks[0].max(o.roll_angle.abs());
            peaks[1] = peaks[1].max(o.yaw_rate.abs());
            peaks[2] = peaks[2].max(o.load_transfer_ratio.abs());
        }
        peaks
    };
    let (a, b) = (
        run(config(Tyres::MagicFormula, 1.0, LiquidModel::Sloshing)),
        run(lin),
    );
    for (j, what) in ["roll", "yaw rate", "LTR"].iter().enumerate() {
        let rel = (a[j] - b[j]) / b[j];
        eprintln!(
            "{what}: Magic Formula {:.6e}, linear with the implied stiffness {:.6e} ({rel:+.2e})",
            a[j], b[j]
        );
        assert!(rel.abs() < 1e-3, "{what}: {rel}");
    }
}

/// Bad tyre parameters are refused by name with their limits.
#[test]
fn bad_tyre_parameters_are_refused_by_name() {
    for (tyres, want) in [
        (
            AxleTyres {
                road_friction: 0.0,
                ..AxleTyres::default()
            },
            "road_friction",
        ),
        (
            AxleTyres {
                road_friction: 2.5,
                ..AxleTyres::default()
            },
            "road_friction",
        ),
        (
            AxleTyres {
                road_friction: f64::NAN,
                ..AxleTyres::default()
            },
            "road_friction",
        ),
        (
            AxleTyres {
                tyres_per_side: [1, 0, 4],
                ..AxleTyres::default()
            },
            "tyres_per_side_2",
        ),
        (
            AxleTyres {
                tyres_per_side: [1, 4, 13],
                ..AxleTyres::default()
            },
            "tyres_per_side_3",
        ),
    ] {
        let cfg = ArticulatedConfig {
            tyres,
            ..ArticulatedConfig::default()
        };
        let e = Model::with_inputs(cfg, Inputs::default()).unwrap_err();
        let msg = e.to_string();
        assert!(msg.contains(want) && msg.contains("must"), "{msg}");
    }
}
