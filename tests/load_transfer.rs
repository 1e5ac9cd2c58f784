//! Load transfer and the liquid's forces in a steady turn, against closed forms written here from
//! the statics of docs/model.md section 5 (issue 19).
//!
//! The independent facts:
//! - in a steady turn every body is at rest in the rolling frame, so the state is the solution of
//!   the static balances: lateral and yaw force balance of the bicycle model with the bodies'
//!   centripetal terms, roll moment balance k phi = sum m_i (a_i Z_i - g Y_i), and the pendulum
//!   ball at the point of its path where the path's tangent is normal to the apparent gravity
//!   (a_i, g) (the steady pendulum deflection). These are solved here by Newton's method from the
//!   body positions of section 5 (not from the model's equations of motion);
//! - the load transfer then follows from the moment balance about the ground under the vehicle's
//!   centre line: (F_zR - F_zL) T / 2 = sum m_i ((h_R + Z_i) a_i - g Y_i) + m_u h_u a_y, with
//!   sum F_z = (m_u + sum m_i) g;
//! - the liquid at rest relative to the tank exerts F = -sum m_i (a_i, g) on it, and the moment of
//!   those forces about the tank's lowest point;
//! - in tank mode the ball's equilibrium is closed form: tan theta = -a_y a_p / (g b_p);
//! - at rest the liquid's vertical force is its weight, -rho L A D_v g;
//! - for a small steer the sideslip and lateral acceleration are those of the linear bicycle model
//!   (roll does not enter the steady lateral and yaw balances to first order).

use nalgebra::{DMatrix, DVector};
use tanker_slosh::vehicle::ModelState;
use tanker_slosh::{Inputs, LiquidModel, Mode, Model, ModelConfig, PendulumSource, TankPreset, G};

/// Body data of docs/model.md section 5 from the model's configuration and pendulum parameters.
struct Bodies {
    m: [f64; 3],
    h_s: f64,
    h1: f64,
    bc: f64,
    a_p: f64,
    b_p: f64,
    m_u: f64,
}

impl Bodies {
    fn of(model: &Model) -> Self {
        let cfg = model.config();
        let p = model.pendulum();
        let tr = &cfg.truck;
        let rigid = cfg.liquid == LiquidModel::Rigid;
        let (m_p, a_p, b_p) = if rigid {
            (0.0, 0.0, 0.0)
        } else {
            (p.pendulum_mass, p.a_p, p.b_p)
        };
        Self {
            m: [tr.sprung_mass, p.fixed_mass, m_p],
            h_s: tr.sprung_cg_height,
            h1: tr.sprung_cg_height + p.h_f,
            bc: tr.sprung_cg_height + cfg.tank.b,
            a_p,
            b_p,
            m_u: tr.unsprung_mass,
        }
    }

    /// Yaw-frame positions (Y, Z) of s, f, p from the roll axis, and the ball's (dY, dZ)/dtheta.
    fn positions(&self, phi: f64, th: f64) -> ([(f64, f64); 3], (f64, f64)) {
        let (s, c) = phi.sin_cos();
        let rot = |y: f64, z: f64| (y * c - z * s, y * s + z * c);
        let ball = rot(self.a_p * th.sin(), self.bc - self.b_p * th.cos());
        let dball = rot(self.a_p * th.cos(), self.b_p * th.sin());
        ([rot(0.0, self.h_s), rot(0.0, self.h1), ball], dball)
    }
}

/// Newton's method with a central-difference Jacobian on `f(x) = 0`.
fn newton(mut x: Vec<f64>, f: impl Fn(&[f64]) -> Vec<f64>) -> Vec<f64> {
    let n = x.len();
    for _ in 0..50 {
        let r = f(&x);
        let mut j = DMatrix::zeros(n, n);
        for k in 0..n {
            let h = 1e-7 * x[k].abs().max(1e-3);
            let (mut xp, mut xm) = (x.clone(), x.clone());
            xp[k] += h;
            xm[k] -= h;
            let (fp, fm) = (f(&xp), f(&xm));
            for i in 0..n {
                j[(i, k)] = (fp[i] - fm[i]) / (2.0 * h);
            }
        }
        let dx = j
            .lu()
            .solve(&DVector::from_vec(r.clone()))
            .expect("regular Jacobian");
        for k in 0..n {
            x[k] -= dx[k];
        }
        if dx.amax() <= 1e-15 * x.iter().fold(1e-3f64, |a, v| a.max(v.abs())) {
            break;
        }
    }
    let r = f(&x);
    assert!(
        r.iter().all(|v| v.abs() < 1e-6),
        "Newton did not converge: {r:?}"
    );
    x
}

/// The steady state (beta, r, phi, theta) of the model's configuration and inputs, from the static
/// balances of the module doc; beta = r = 0 outside vehicle mode, phi = 0 in tank mode.
fn steady_state(model: &Model) -> [f64; 4] {
    let cfg = model.config();
    let tr = cfg.truck;
    let bd = Bodies::of(model);
    let slosh = bd.m[2] > 0.0;
    let v = cfg.speed;
    let a_in = model.inputs().a_y;
    let delta = model.inputs().steer / cfg.steering_ratio;
    // Residuals of the roll and slosh balances with lateral accelerations a_i.
    let roll_slosh = |phi: f64, th: f64, a: &dyn Fn(f64) -> f64| {
        let (p, d) = bd.positions(phi, th);
        let roll = tr.roll_stiffness * phi
            - (0..3)
                .map(|i| bd.m[i] * (a(p[i].0) * p[i].1 - G * p[i].0))
                .sum::<f64>();
        let sl = if slosh { a(p[2].0) * d.0 + G * d.1 } else { th };
        (roll, sl)
    };
    match cfg.mode {
        Mode::Tank => [
            0.0,
            0.0,
            0.0,
            if slosh {
                (-a_in * bd.a_p / (G * bd.b_p)).atan()
            } else {
                0.0
            },
        ],
        Mode::RollPlane => {
            let x = newton(vec![0.0, 0.0], |x| {
                let (a, b) = roll_slosh(x[0], x[1], &|_| a_in);
                vec![a / tr.roll_stiffness, b]
            });
            [0.0, 0.0, x[0], x[1]]
        }
        Mode::Vehicle => {
            let (lf, lr) = (tr.front_axle_distance, tr.rear_axle_distance);
            let x = newton(vec![0.0, v * delta / (lf + lr), 0.0, 0.0], |x| {
                let (beta, r, phi, th) = (x[0], x[1], x[2], x[3]);
                let ff = tr.front_cornering_stiffness * (delta - beta - lf * r / v);
                let fr = tr.rear_cornering_stiffness * (-beta + lr * r / v);
                let a = |y: f64| v * r - r * r * y;
                let (p, _) = bd.positions(phi, th);
                let lateral =
                    bd.m_u * v * r + (0..3).map(|i| bd.m[i] * a(p[i].0)).sum::<f64>() - ff - fr;
                let yaw = (0..3).map(|i| bd.m[i] * p[i].0).sum::<f64>() * r * v * beta
                    - (lf * ff - lr * fr);
                let (roll, sl) = roll_slosh(phi, th, &a);
                vec![lateral / 1e4, yaw / 1e4, roll / tr.roll_stiffness, sl]
            });
            [x[0], x[1], x[2], x[3]]
        }
    }
}

/// Closed-form outputs at a steady state: (LTR, F_Y, F_Z, slosh moment, lateral acceleration).
fn steady_outputs(model: &Model, x: [f64; 4]) -> (f64, f64, f64, f64, f64) {
    let cfg = model.config();
    let tr = cfg.truck;
    let bd = Bodies::of(model);
    let [_, r, phi, th] = x;
    let (p, _) = bd.positions(phi, th);
    let (ay, a): (f64, Box<dyn Fn(f64) -> f64>) = match cfg.mode {
        Mode::Vehicle => (cfg.speed * r, Box::new(move |y| cfg.speed * r - r * r * y)),
        _ => {
            let a_in = model.inputs().a_y;
            (a_in, Box::new(move |_| a_in))
        }
    };
    let moment = (0..3)
        .map(|i| bd.m[i] * ((tr.roll_axis_height + p[i].1) * a(p[i].0) - G * p[i].0))
        .sum::<f64>()
        + bd.m_u * tr.unsprung_cg_height * ay;
    let weight = (bd.m_u + bd.m.iter().sum::<f64>()) * G;
    let ltr = 2.0 / tr.track_width * moment / weight;
    let (fy, fz): (f64, f64) = (1..3)
        .map(|i| (-bd.m[i] * a(p[i].0), -bd.m[i] * G))
        .fold((0.0, 0.0), |s, f| (s.0 + f.0, s.1 + f.1));
    let (sb, cb) = phi.sin_cos();
    let bot = (-bd.h_s * sb, bd.h_s * cb);
    let mom = (1..3)
        .map(|i| (p[i].0 - bot.0) * (-bd.m[i] * G) - (p[i].1 - bot.1) * (-bd.m[i] * a(p[i].0)))
        .sum();
    (ltr, fy, fz, mom, ay)
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

/// Runs a model from rest for `t` seconds with the given configuration and inputs.
fn settled(cfg: ModelConfig, inputs: Inputs, t: f64) -> Model {
    let mut m = Model::with_inputs(cfg, inputs).unwrap();
    for _ in 0..(t as usize) {
        m.step(1.0).unwrap();
    }
    m
}

fn check_steady(label: &str, m: &Model, tol: f64) -> f64 {
    let x = steady_state(m);
    let o = m.outputs();
    let got = [o.sideslip, o.yaw_rate, o.roll_angle, o.pendulum_angle];
    let names = ["sideslip", "yaw_rate", "roll_angle", "pendulum_angle"];
    for k in 0..4 {
        if x[k] != 0.0 || got[k] != 0.0 {
            assert!(
                rel(got[k], x[k]) <= tol,
                "{label}: {} {} vs closed form {}",
                names[k],
                got[k],
                x[k]
            );
        }
    }
    let (ltr, fy, fz, mom, ay) = steady_outputs(m, x);
    for (name, g, w) in [
        ("load_transfer_ratio", o.load_transfer_ratio, ltr),
        ("slosh_force", o.slosh_force, fy),
        ("slosh_force_vertical", o.slosh_force_vertical, fz),
        ("slosh_moment", o.slosh_moment, mom),
        ("lateral_acceleration", o.lateral_acceleration, ay),
    ] {
        assert!(rel(g, w) <= tol, "{label}: {name} {g} vs closed form {w}");
    }
    assert!(
        o.roll_rate.abs() < 1e-9 && o.pendulum_rate.abs() < 1e-9,
        "{label}: not settled: {o:?}"
    );
    ltr
}

/// Vehicle mode, steady circle (20 m/s, road-wheel angle 0.1/20 rad, T3, slosh damping 0.5 so the
/// pendulum settles): state, LTR, slosh force and moment and a_y equal the static balances, with
/// the liquid sloshing (paper and modal sources) and rigid (the ordinary truck).
#[test]
fn vehicle_steady_turn_equals_static_balance() {
    for (liquid, source) in [
        (LiquidModel::Sloshing, PendulumSource::Paper),
        (LiquidModel::Sloshing, PendulumSource::Modal),
        (LiquidModel::Rigid, PendulumSource::Paper),
    ] {
        for tank in [TankPreset::T1, TankPreset::T5] {
            let cfg = ModelConfig {
                liquid,
                pendulum_source: source,
                tank: tank.section(),
                steering_ratio: 20.0,
                slosh_damping_ratio: 0.5,
                ..ModelConfig::default()
            };
            let m = settled(
                cfg,
                Inputs {
                    steer: 0.1,
                    fill: 0.6,
                    ..Inputs::default()
                },
                150.0,
            );
            let label = format!("{liquid:?} {source:?} {tank:?}");
            let ltr = check_steady(&label, &m, 1e-7);
            assert!(ltr > 0.03 && ltr < 0.2, "{label}: LTR {ltr}");
        }
    }
}

/// Roll-plane mode with a_y = 0.2 g held (T3, fill 0.3 and 0.8, slosh damping 0.5), sloshing and
/// rigid: roll and pendulum angle, LTR and the liquid's forces equal the static balances.
#[test]
fn roll_plane_steady_turn_equals_static_balance() {
    for liquid in [LiquidModel::Sloshing, LiquidModel::Rigid] {
        for fill in [0.3, 0.8] {
            let cfg = ModelConfig {
                mode: Mode::RollPlane,
                liquid,
                slosh_damping_ratio: 0.5,
                ..ModelConfig::default()
            };
            let m = settled(
                cfg,
                Inputs {
                    a_y: 0.2 * G,
                    fill,
                    ..Inputs::default()
                },
                150.0,
            );
            check_steady(&format!("roll_plane {liquid:?} fill {fill}"), &m, 1e-7);
        }
    }
}

/// Tank mode with a_y = 0.2 g held: the ball settles at tan theta = -a_y a_p / (g b_p), the
/// liquid's force is -m (a_y, g) and its moment about the tank's lowest point is that of those
/// forces at the ball and the fixed mass.
#[test]
fn tank_mode_steady_deflection_is_closed_form() {
    for tank in [TankPreset::T1, TankPreset::T3, TankPreset::T5] {
        let cfg = ModelConfig {
            mode: Mode::Tank,
            tank: tank.section(),
            slosh_damping_ratio: 0.7,
            ..ModelConfig::default()
        };
        let m = settled(
            cfg,
            Inputs {
                a_y: 0.2 * G,
                fill: 0.5,
                ..Inputs::default()
            },
            30.0,
        );
        check_steady(&format!("tank {tank:?}"), &m, 1e-9);
        let o = m.outputs();
        let liquid = m.pendulum().mass;
        assert!(
            rel(o.slosh_force, -liquid * 0.2 * G) <= 1e-12,
            "{tank:?}: F_Y {} vs -m a_y",
            o.slosh_force
        );
    }
}

/// At rest, in every mode, for every tank and several fills (empty and full included), the
/// liquid's vertical force is its weight -rho L pi a b D_v g, its lateral force, its moment and the
/// LTR are zero.
#[test]
fn slosh_force_vertical_at_rest_is_the_weight() {
    for mode in Mode::ALL {
        for tank in TankPreset::ALL {
            for fill in [0.0, 0.15, 0.5, 0.85, 1.0] {
                let cfg = ModelConfig {
                    mode,
                    tank: tank.section(),
                    liquid_density: 850.0,
                    tank_length: 7.0,
                    ..ModelConfig::default()
                };
                let m = Model::with_inputs(
                    cfg,
                    Inputs {
                        fill,
                        ..Inputs::default()
                    },
                )
                .unwrap();
                let o = m.outputs();
                let sec = tank.section();
                let weight = -850.0 * 7.0 * std::f64::consts::PI * sec.a * sec.b * fill * G;
                assert!(
                    (o.slosh_force_vertical - weight).abs() <= 1e-14 * weight.abs(),
                    "{mode:?} {tank:?} fill {fill}: {} vs {weight}",
                    o.slosh_force_vertical
                );
                assert_eq!(
                    (o.slosh_force, o.slosh_moment, o.load_transfer_ratio),
                    (0.0, 0.0, 0.0),
                    "{mode:?} {tank:?} {fill}"
                );
            }
        }
    }
}

/// Small steer (road-wheel angle 0.0005 rad, 20 m/s): sideslip and lateral acceleration of the
/// vehicle mode equal the linear bicycle model's steady state, r = V delta / (L + K V^2),
/// K = m/L (l_r/C_f - l_f/C_r), beta = l_r r / V - m V r l_f / (L C_r), a_y = V r, to 1e-5 (the
/// nonlinear terms grow like the steer squared: 1.1e-5 relative in beta at 0.002 rad, so about
/// 7e-7 here). Roll damping alone (zeta about 0.06) needs about 150 s to settle to 1e-9.
#[test]
fn sideslip_and_lateral_acceleration_equal_linear_bicycle_model() {
    for liquid in [LiquidModel::Sloshing, LiquidModel::Rigid] {
        let cfg = ModelConfig {
            liquid,
            slosh_damping_ratio: 0.5,
            ..ModelConfig::default()
        };
        let m = settled(
            cfg,
            Inputs {
                steer: 0.0005,
                fill: 0.6,
                ..Inputs::default()
            },
            150.0,
        );
        let tr = cfg.truck;
        let mass = tr.sprung_mass + tr.unsprung_mass + m.pendulum().mass;
        let (lf, lr, v) = (tr.front_axle_distance, tr.rear_axle_distance, cfg.speed);
        let l = lf + lr;
        let k = mass / l * (lr / tr.front_cornering_stiffness - lf / tr.rear_cornering_stiffness);
        let r = v * 0.0005 / (l + k * v * v);
        let beta = lr * r / v - mass * v * r * lf / (l * tr.rear_cornering_stiffness);
        let o = m.outputs();
        assert!(
            rel(o.sideslip, beta) <= 1e-5,
            "{liquid:?}: sideslip {} vs {beta}",
            o.sideslip
        );
        assert!(
            rel(o.lateral_acceleration, v * r) <= 1e-5,
            "{liquid:?}: a_y {} vs {}",
            o.lateral_acceleration,
            v * r
        );
        assert!(
            beta < 0.0,
            "an understeering truck at 20 m/s has negative sideslip: {beta}"
        );
    }
}

/// The outputs are a function of the state: set the closed-form steady state of the turn directly
/// (no integration) and the outputs equal the closed forms, and the accelerations vanish.
#[test]
fn outputs_at_the_closed_form_steady_state() {
    for mode in [Mode::Vehicle, Mode::RollPlane] {
        let cfg = ModelConfig {
            mode,
            tank: TankPreset::T5.section(),
            steering_ratio: 20.0,
            ..ModelConfig::default()
        };
        let mut m = Model::with_inputs(
            cfg,
            Inputs {
                steer: 0.15,
                a_y: 3.0,
                fill: 0.45,
            },
        )
        .unwrap();
        let [beta, r, phi, th] = steady_state(&m);
        m.set_state(&ModelState {
            time: 0.0,
            x: [beta, r, phi, 0.0, th, 0.0],
            h_next: 0.0,
            inputs: m.inputs(),
        })
        .unwrap();
        let acc = m.accelerations(m.state());
        assert!(
            acc.amax() < 1e-9,
            "{mode:?}: the closed-form steady state is an equilibrium: {acc}"
        );
        check_steady(&format!("{mode:?} set"), &m, 1e-9);
    }
}
