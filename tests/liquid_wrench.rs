//! The load element's wrench (docs/model.md section 10.2-10.3, issue 34 item 3) against Newton's
//! second law applied to the liquid's points, with every acceleration taken by finite differences
//! of the points' inertial positions rather than from the element's kinematics: the tank frame T
//! turns as R(s) = exp([omega s + alpha s^2 / 2]x) (angular velocity omega and acceleration alpha at
//! s = 0), O has specific force f_O, the ball moves on its ellipse with the angle
//! theta(s) = theta + theta' s + theta'' s^2 / 2 (theta'' from the element), so a point at r(s) in
//! T has the specific force f_O + d2/ds2 [R(s) r(s)] at s = 0 and pushes the tank with -m f. The
//! liquid's pitch and yaw inertia m L^2 / 12 is that of two half-masses at r_G0 +- (d, 0, 0),
//! d^2 = I / m.
//!
//! Checked this way: the full and the increment wrench for one tank and for the semitrailer's four
//! compartments (uneven fills, an empty and a full one), about an offset point O, at states away
//! from rest, with and without damping; the ball's equation of motion (its force along the path is
//! the damping's); the rigid payload's wrench and the line inertia's moment on their own; the
//! surge masses of longitudinal slosh (section 13) in the wrench, their equation of motion and
//! their outputs (a free oscillation at the published frequency); the outputs by name; the
//! semitrailer's layout (section 8); and a wrench that overflows refused by name.

use tanker_slosh::liquid::{
    CompartmentBodies, LiquidLoad, LoadConfig, LoadInputs, LoadMode, LoadState, Motion, Wrench,
    MAX_COMPARTMENTS, STATE_NAMES, WRENCH_OUTPUTS,
};
use tanker_slosh::G;

type V = [f64; 3];

fn add(a: V, b: V) -> V {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}
fn sub(a: V, b: V) -> V {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn scale(s: f64, a: V) -> V {
    [s * a[0], s * a[1], s * a[2]]
}
fn dot(a: V, b: V) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn cross(a: V, b: V) -> V {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// exp([v]x) applied to r (Rodrigues' formula).
fn rotate(v: V, r: V) -> V {
    let th = dot(v, v).sqrt();
    if th == 0.0 {
        return r;
    }
    let k = scale(1.0 / th, v);
    let (s, c) = th.sin_cos();
    add(
        add(scale(c, r), scale(s, cross(k, r))),
        scale(dot(k, r) * (1.0 - c), k),
    )
}

/// The specific force of a point at r(s) in T at s = 0: f_O + d2/ds2 [R(s) r(s)], the second
/// derivative by central differences at h, h/2 and h/4 with two Richardson steps (error O(h^6),
/// round-off included: the forces below agree to 1.4e-10 of the liquid's weight, checked to 1e-8).
fn specific_force(m: &Motion, r: impl Fn(f64) -> V) -> V {
    let (w, a) = (m.angular_velocity, m.angular_acceleration);
    let p = |s: f64| rotate(add(scale(s, w), scale(0.5 * s * s, a)), r(s));
    let d2 = |h: f64| {
        let (pp, p0, pm) = (p(h), p(0.0), p(-h));
        [0, 1, 2].map(|i| (pp[i] - 2.0 * p0[i] + pm[i]) / (h * h))
    };
    let h = 4e-2;
    let (d_1, d_2, d_4) = (d2(h), d2(h / 2.0), d2(h / 4.0));
    add(
        m.specific_force,
        [0, 1, 2].map(|i| {
            let (r1, r2) = ((4.0 * d_2[i] - d_1[i]) / 3.0, (4.0 * d_4[i] - d_2[i]) / 3.0);
            (16.0 * r2 - r1) / 15.0
        }),
    )
}

/// A point mass's force on the tank and its moment about O.
fn point(mass: f64, m: &Motion, r: impl Fn(f64) -> V) -> (V, V) {
    let r0 = r(0.0);
    let f = scale(-mass, specific_force(m, r));
    (f, cross(r0, f))
}

/// The ball's position in T on its ellipse at angle `th`.
fn ball_at(b: &CompartmentBodies, th: f64) -> V {
    add(b.centre, [0.0, b.a_p * th.sin(), -b.b_p * th.cos()])
}

/// Compartment k's wrench from Newton's law of its points: (full force, full moment, increment
/// force, increment moment), and the ball's force along its path's tangent with the damping's
/// c_th theta' it must equal.
struct Expected {
    full: (V, V),
    increment: (V, V),
    tangent_force: f64,
    damping: f64,
}

fn expected(b: &CompartmentBodies, m: &Motion, th: f64, thd: f64, thdd: f64) -> Expected {
    let (mut force, mut moment) = point(b.m_f, m, |_| b.fixed);
    let mut tangent_force = 0.0;
    if b.m_p > 0.0 {
        let (fb, mb) = point(b.m_p, m, |s| ball_at(b, th + thd * s + 0.5 * thdd * s * s));
        force = add(force, fb);
        moment = add(moment, mb);
        let t = [0.0, b.a_p * th.cos(), b.b_p * th.sin()];
        tangent_force = dot(fb, t);
    }
    let mass = b.m_f + b.m_p;
    let (f_rigid, m_rigid) = point(mass, m, |_| b.centroid);
    let increment = (sub(force, f_rigid), sub(moment, m_rigid));
    // The line mass: two half-masses at the centroid +- d e_x; full mode adds their moment about
    // the centroid (their force is the rigid point's, already in the points' sum).
    let d = (b.line_inertia / mass).sqrt();
    let mut line = [0.0; 3];
    if mass > 0.0 {
        for sign in [1.0, -1.0] {
            let lever = [sign * d, 0.0, 0.0];
            let (f, _) = point(0.5 * mass, m, |_| add(b.centroid, lever));
            line = add(line, cross(lever, f));
        }
    }
    Expected {
        full: (force, add(moment, line)),
        increment,
        tangent_force,
        damping: b.c_th * thd,
    }
}

fn motions() -> [Motion; 4] {
    [
        // Rotation about every axis at once, with angular acceleration.
        Motion {
            specific_force: [0.7, -2.1, 9.3],
            angular_velocity: [0.3, -0.2, 0.45],
            angular_acceleration: [-0.8, 0.6, 1.1],
        },
        // Roll only (the roll-plane host).
        Motion {
            specific_force: [0.0, 3.0, G],
            angular_velocity: [0.5, 0.0, 0.0],
            angular_acceleration: [-1.5, 0.0, 0.0],
        },
        // Yaw only (a vehicle turning and braking).
        Motion {
            specific_force: [-2.5, 1.2, G],
            angular_velocity: [0.0, 0.0, -0.35],
            angular_acceleration: [0.0, 0.0, 0.9],
        },
        // Pitch only.
        Motion {
            specific_force: [1.0, 0.0, 10.5],
            angular_velocity: [0.0, 0.4, 0.0],
            angular_acceleration: [0.0, -0.7, 0.0],
        },
    ]
}

/// The configurations: one tank and the semitrailer, each about an offset O, damped or not.
fn configs() -> Vec<(LoadConfig, [f64; MAX_COMPARTMENTS])> {
    let mut v = Vec::new();
    for (base, fills) in [
        (LoadConfig::default(), [0.6, 0.0, 0.0, 0.0]),
        (LoadConfig::default(), [0.25, 0.0, 0.0, 0.0]),
        (LoadConfig::semitrailer(), [0.3, 1.0, 0.0, 0.75]),
    ] {
        for (origin, zeta) in [([0.0; 3], 0.0), ([1.5, -0.4, -1.2], 0.3)] {
            v.push((
                LoadConfig {
                    origin,
                    slosh_damping_ratio: zeta,
                    ..base
                },
                fills,
            ));
        }
    }
    v
}

/// A state away from rest, different per compartment.
fn state() -> LoadState {
    LoadState::from_column_slice(&[0.3, -0.4, -0.2, 0.6, 0.45, 0.25, -0.35, -0.5])
}

fn close(got: V, want: V, scale: f64, what: &str) {
    for i in 0..3 {
        assert!(
            (got[i] - want[i]).abs() <= 1e-8 * scale,
            "{what}[{i}]: {} against {} (scale {scale})",
            got[i],
            want[i]
        );
    }
}

/// The element's full and increment wrenches are Newton's law of its points (summed over the
/// compartments), and each ball's force along its path is the damping's (its equation of motion).
#[test]
fn wrench_is_newtons_law_of_the_liquid_points() {
    for (config, fills) in configs() {
        for m in motions() {
            let inputs = LoadInputs { motion: m, fills };
            let mut full = LiquidLoad::new(
                LoadConfig {
                    load_mode: LoadMode::Full,
                    ..config
                },
                inputs,
            )
            .unwrap();
            let mut inc = LiquidLoad::new(
                LoadConfig {
                    load_mode: LoadMode::Increment,
                    ..config
                },
                inputs,
            )
            .unwrap();
            // The unused and the ball-less compartments keep a zero state.
            let mut x = state();
            for k in 0..MAX_COMPARTMENTS {
                if k >= config.compartments || full.bodies(k).m_p == 0.0 {
                    x[2 * k] = 0.0;
                    x[2 * k + 1] = 0.0;
                }
            }
            full.set_state(&x).unwrap();
            inc.set_state(&x).unwrap();
            let xdot = full.rhs(&x);
            let (mut want_full, mut want_inc) = (([0.0; 3], [0.0; 3]), ([0.0; 3], [0.0; 3]));
            let mut weight = 0.0;
            let mut balls = 0;
            for k in 0..config.compartments {
                let b = full.bodies(k);
                let (th, thd) = (x[2 * k], x[2 * k + 1]);
                assert_eq!(xdot[2 * k], if b.m_p > 0.0 { thd } else { 0.0 });
                let e = expected(b, &m, th, thd, xdot[2 * k + 1]);
                let wk = (b.m_f + b.m_p) * G;
                assert!(
                    (e.tangent_force - e.damping).abs() <= 1e-8 * wk,
                    "compartment {k}: force along the path {} against the damping's {}",
                    e.tangent_force,
                    e.damping
                );
                weight += wk;
                balls += usize::from(b.m_p > 0.0);
                want_full = (add(want_full.0, e.full.0), add(want_full.1, e.full.1));
                want_inc = (
                    add(want_inc.0, e.increment.0),
                    add(want_inc.1, e.increment.1),
                );
            }
            assert!(balls >= 1 && weight > 0.0);
            let lever = 10.0 * weight;
            for (e, want, what) in [(&full, want_full, "full"), (&inc, want_inc, "increment")] {
                let w = e.outputs().wrench;
                close(w.force, want.0, weight, &format!("{what} force {m:?}"));
                close(w.moment, want.1, lever, &format!("{what} moment {m:?}"));
                // The same through the outputs' names and `outputs_at`.
                let o = e.outputs_at(&x);
                for (i, name) in WRENCH_OUTPUTS.iter().enumerate() {
                    assert_eq!(o.get(name), Some(w.components()[i]), "{name}");
                }
            }
        }
    }
}

/// The geometry the equations use: at rest the fixed mass and the ball have the liquid's static
/// centroid as their mass centre, which the tank's own geometry gives (as in tests/liquid_load.rs
/// check 1); the payload the host carries is that mass, centroid and inertia.
#[test]
fn points_have_the_static_centroid_and_the_payload_is_the_liquid() {
    for (config, fills) in configs() {
        let e = LiquidLoad::new(
            config,
            LoadInputs {
                fills,
                ..LoadInputs::default()
            },
        )
        .unwrap();
        let (len, xk) = config.layout();
        for k in 0..config.compartments {
            let b = e.bodies(k);
            let m = b.m_f + b.m_p;
            let section = config.section();
            let want_mass = section.liquid_mass(len[k], config.liquid_density, fills[k]);
            assert!((m - want_mass).abs() <= 1e-9 * want_mass.max(1.0), "mass");
            if m == 0.0 {
                continue;
            }
            let lev = section.level(fills[k]).unwrap();
            let o = config.origin;
            let want = [xk[k] - o[0], -o[1], lev.h_cg0 - o[2]];
            let centre = scale(
                1.0 / m,
                add(scale(b.m_f, b.fixed), scale(b.m_p, ball_at(b, 0.0))),
            );
            close(centre, want, 1.0, "mass centre at rest");
            close(b.centroid, want, 1.0, "centroid");
            let p = e.payload(k);
            assert_eq!(p.mass, m);
            assert_eq!(p.centroid, b.centroid);
            assert_eq!(p.inertia, b.line_inertia);
            let want_i = want_mass * len[k] * len[k] / 12.0;
            assert!((p.inertia - want_i).abs() <= 1e-9 * want_i, "inertia");
        }
    }
}

/// The rigid payload's wrench, the line inertia's moment and th'' on their own (the functions a
/// host may call directly), against Newton's law of the points; and full = increment + rigid +
/// line inertia, the sum docs/model.md section 10.3 states, through `Wrench::plus` and
/// `Wrench::minus`.
#[test]
fn rigid_payload_line_inertia_and_theta_ddot_on_their_own() {
    let (config, fills) = (LoadConfig::semitrailer(), [0.3, 1.0, 0.0, 0.75]);
    let e = LiquidLoad::new(
        LoadConfig {
            origin: [1.5, -0.4, -1.2],
            slosh_damping_ratio: 0.3,
            ..config
        },
        LoadInputs {
            fills,
            ..LoadInputs::default()
        },
    )
    .unwrap();
    let x = state();
    for m in motions() {
        for k in [0, 1, 3] {
            let b = e.bodies(k);
            let mass = b.m_f + b.m_p;
            let weight = mass * G;
            let rigid = b.rigid_wrench(&m);
            let (f, mo) = point(mass, &m, |_| b.centroid);
            close(rigid.force, f, weight, "rigid force");
            close(rigid.moment, mo, 10.0 * weight, "rigid moment");
            let d = (b.line_inertia / mass).sqrt();
            let mut line = [0.0; 3];
            for sign in [1.0, -1.0] {
                let lever = [sign * d, 0.0, 0.0];
                let (f, _) = point(0.5 * mass, &m, |_| add(b.centroid, lever));
                line = add(line, cross(lever, f));
            }
            close(
                b.line_inertia_moment(&m.field()),
                line,
                10.0 * weight,
                "line inertia",
            );

            let (th, thd) = if b.m_p > 0.0 {
                (x[2 * k], x[2 * k + 1])
            } else {
                (0.0, 0.0)
            };
            let thdd = b.theta_ddot(th, thd, &m);
            let (thdd_inc, inc) = b.wrench(th, thd, &m, true);
            let (thdd_full, full) = b.wrench(th, thd, &m, false);
            assert_eq!(thdd.to_bits(), thdd_inc.to_bits());
            assert_eq!(thdd.to_bits(), thdd_full.to_bits());
            let want = expected(b, &m, th, thd, thdd);
            if b.m_p > 0.0 {
                assert!((want.tangent_force - want.damping).abs() <= 1e-8 * weight);
                assert!(thdd.abs() > 0.1, "the ball is driven");
            } else {
                assert_eq!(thdd, 0.0, "no slosh degree of freedom");
            }
            close(full.force, want.full.0, weight, "full force");
            close(full.moment, want.full.1, 10.0 * weight, "full moment");
            close(inc.force, want.increment.0, weight, "increment force");
            close(
                inc.moment,
                want.increment.1,
                10.0 * weight,
                "increment moment",
            );

            let line_w = Wrench {
                force: [0.0; 3],
                moment: b.line_inertia_moment(&m.field()),
            };
            let sum = inc.plus(rigid).plus(line_w);
            close(sum.force, full.force, weight, "sum force");
            close(sum.moment, full.moment, 10.0 * weight, "sum moment");
            let back = full.minus(rigid).minus(line_w);
            close(back.force, inc.force, weight, "difference force");
            close(back.moment, inc.moment, 10.0 * weight, "difference moment");
            let c = full.components();
            assert_eq!(
                c,
                [
                    full.force[0],
                    full.force[1],
                    full.force[2],
                    full.moment[0],
                    full.moment[1],
                    full.moment[2]
                ]
            );
            assert_eq!(Wrench::<f64>::zero().components(), [0.0; 6]);
        }
    }
}

/// The per-compartment outputs by name are the state, the pendulum's linear frequency
/// (omega / 2 pi of the pendulum's parameters) and 0 beyond the compartments in use; names that
/// are not outputs give None.
#[test]
fn outputs_by_name_are_the_state_and_the_frequencies() {
    let config = LoadConfig::semitrailer();
    let fills = [0.3, 1.0, 0.0, 0.75];
    let mut e = LiquidLoad::new(
        config,
        LoadInputs {
            fills,
            ..LoadInputs::default()
        },
    )
    .unwrap();
    let mut x = state();
    for k in [1, 2] {
        x[2 * k] = 0.0;
        x[2 * k + 1] = 0.0;
    }
    e.set_state(&x).unwrap();
    let o = e.outputs();
    for k in 0..MAX_COMPARTMENTS {
        let n = k + 1;
        assert_eq!(o.get(STATE_NAMES[2 * k]), Some(x[2 * k]));
        assert_eq!(o.get(STATE_NAMES[2 * k + 1]), Some(x[2 * k + 1]));
        assert_eq!(o.get(&format!("pendulum_angle_{n}")), Some(x[2 * k]));
        assert_eq!(o.get(&format!("pendulum_rate_{n}")), Some(x[2 * k + 1]));
        let f = o.get(&format!("slosh_frequency_{n}")).unwrap();
        let p = e.pendulum(k);
        assert_eq!(f, p.frequency_hz());
        if e.bodies(k).m_p > 0.0 {
            assert!(f > 0.1 && f < 2.0, "{f}");
        } else {
            assert_eq!(f, 0.0);
        }
        assert_eq!(o.get(&format!("surge_frequency_{n}")), Some(0.0));
        assert_eq!(o.get(&format!("surge_displacement_{n}")), Some(0.0));
    }
    assert!(o.get("pendulum_angle_1").unwrap() != 0.0);
    for bad in [
        "pendulum_angle_0",
        "pendulum_angle_5",
        "pendulum_angle",
        "pendulum_angle_x",
        "pendulum_angle_-1",
        "slosh_force_1",
        "force_w",
        "",
        "moment",
    ] {
        assert_eq!(o.get(bad), None, "{bad}");
    }
    // One tank: the other compartments' outputs are 0.
    let one = LiquidLoad::new(
        LoadConfig::default(),
        LoadInputs {
            fills: [0.6; 4],
            ..LoadInputs::default()
        },
    )
    .unwrap();
    let o = one.outputs();
    assert!(o.get("slosh_frequency_1").unwrap() > 0.1);
    for n in 2..=4 {
        assert_eq!(o.get(&format!("slosh_frequency_{n}")), Some(0.0));
    }
}

/// A state whose wrench overflows is refused, naming the first non-finite output (a wrench
/// component before the states), and the element keeps its state; a large finite one is accepted.
#[test]
fn overflowing_wrench_is_refused_by_name() {
    let mut e = LiquidLoad::new(
        LoadConfig::default(),
        LoadInputs {
            fills: [0.6; 4],
            ..LoadInputs::default()
        },
    )
    .unwrap();
    let good = state();
    let mut x1 = LoadState::zeros();
    x1[0] = good[0];
    x1[1] = good[1];
    e.set_state(&x1).unwrap();
    let before = *e.outputs();
    // theta'^2 m_p overflows: the centripetal force along the ellipse's normal is infinite.
    let mut bad = x1;
    bad[1] = 1e160;
    let err = e.set_state(&bad).unwrap_err().to_string();
    // The first non-finite output in the interface's order: force_x (0 times th'' = inf is NaN).
    assert!(err.contains("output force_x = "), "{err}");
    assert!(err.contains("inf") || err.contains("NaN"), "{err}");
    assert_eq!(*e.state(), x1);
    assert_eq!(*e.outputs(), before);
    let mut big = x1;
    big[1] = 1e100;
    e.set_state(&big).unwrap();
    assert!(e.outputs().wrench.force[2].abs() > 1e200);
}

/// The surge outputs (docs/model.md section 13) at rest in f = (0, 0, g) without damping: each
/// bay's mass oscillates freely, u_j(t) = u_j(0) cos(2 pi f t), so `surge_displacement_k`, the
/// bays' mean, follows the mean of the initial displacements times cos(2 pi f t) with f the
/// published `surge_frequency_k`; the compartments without surge (empty, full, unused) publish 0.
#[test]
#[allow(clippy::needless_range_loop)]
fn surge_outputs_are_the_bays_mean_oscillating_at_the_published_frequency() {
    use tanker_slosh::liquid::MAX_BAYS;
    for (base, fills) in [
        (LoadConfig::default(), [0.6, 0.0, 0.0, 0.0]),
        (LoadConfig::semitrailer(), [0.45, 1.0, 0.0, 0.7]),
    ] {
        let config = LoadConfig {
            longitudinal_slosh: true,
            baffles_per_compartment: 2,
            ..base
        };
        let mut e = LiquidLoad::new(
            config,
            LoadInputs {
                fills,
                ..LoadInputs::default()
            },
        )
        .unwrap();
        let mut s = e.snapshot();
        let mut mean0 = [0.0; MAX_COMPARTMENTS];
        for k in 0..config.compartments {
            let bays = e.surge(k).bays;
            if !e.surge(k).active() {
                continue;
            }
            assert_eq!(bays, 3);
            for j in 0..bays {
                let u0 = 0.01 * (k + 1) as f64 + 0.02 * j as f64;
                s.surge[2 * k * MAX_BAYS + 2 * j] = u0;
                mean0[k] += u0 / bays as f64;
            }
        }
        e.set_snapshot(&s).unwrap();
        let f: Vec<f64> = (1..=MAX_COMPARTMENTS)
            .map(|n| e.outputs().get(&format!("surge_frequency_{n}")).unwrap())
            .collect();
        let mut moving = 0;
        for k in 0..MAX_COMPARTMENTS {
            if k < config.compartments && e.surge(k).active() {
                moving += 1;
                assert!(f[k] > 0.05 && f[k] < 5.0, "{}", f[k]);
            } else {
                assert_eq!(f[k], 0.0, "compartment {k}");
            }
        }
        assert!(moving >= 1);
        let dt = 0.01;
        for step in 0..=150 {
            let t = step as f64 * dt;
            let o = e.outputs();
            for k in 0..MAX_COMPARTMENTS {
                let want = mean0[k] * (2.0 * std::f64::consts::PI * f[k] * t).cos();
                let got = o.get(&format!("surge_displacement_{}", k + 1)).unwrap();
                assert_eq!(got, o.surge_displacements[k]);
                assert!(
                    (got - want).abs() <= 1e-9 * 0.05,
                    "t {t} compartment {k}: {got} against {want}"
                );
            }
            e.step(dt).unwrap();
        }
    }
}

/// The semitrailer's tank (docs/model.md section 8, the paper's Table 2): four compartments over
/// 12 m with volumes 2:1:1:2, so lengths 4, 2, 2 and 4 m centred at 4, 1, -1 and -4 m in front of
/// R, hand-computed; one tank is the single unit's 5.3 m centred on R.
#[test]
fn semitrailer_layout_is_section_8s_tank() {
    let c = LoadConfig::semitrailer();
    assert_eq!((c.compartments, c.tank_length), (4, 12.0));
    let (len, x) = c.layout();
    for k in 0..MAX_COMPARTMENTS {
        assert!((len[k] - [4.0, 2.0, 2.0, 4.0][k]).abs() < 1e-12, "{len:?}");
        assert!((x[k] - [4.0, 1.0, -1.0, -4.0][k]).abs() < 1e-12, "{x:?}");
    }
    let one = LoadConfig::default();
    assert_eq!(
        one.layout(),
        ([5.3, 0.0, 0.0, 0.0], [0.0; MAX_COMPARTMENTS])
    );
}

/// With longitudinal slosh (docs/model.md section 13) the wrench adds, per bay, the surge mass m_x
/// at r_0 + u e_x (r_0 the bay's centre moved laterally with the ball, held over the evaluation)
/// less the same mass rigid at r_0, each pushing with -m_x f by Newton's law as above
/// (u(s) = u + u' s + u'' s^2 / 2); and the surge mass driven at the bay's centre line (section
/// 13.2's model) pushes along x with its spring's and damper's force,
/// m_x (omega_x^2 u + 2 zeta omega_x u') (its equation of motion).
#[test]
fn surge_adds_newtons_law_of_the_bays_masses() {
    use tanker_slosh::liquid::MAX_BAYS;
    for (base, fills) in [
        (LoadConfig::default(), [0.6, 0.0, 0.0, 0.0]),
        (LoadConfig::semitrailer(), [0.45, 1.0, 0.0, 0.7]),
    ] {
        for mode in [LoadMode::Full, LoadMode::Increment] {
            for m in motions() {
                let config = LoadConfig {
                    load_mode: mode,
                    origin: [1.5, -0.4, -1.2],
                    slosh_damping_ratio: 0.3,
                    longitudinal_slosh: true,
                    baffles_per_compartment: 1,
                    longitudinal_damping_ratio: 0.2,
                    ..base
                };
                let mut e = LiquidLoad::new(config, LoadInputs { motion: m, fills }).unwrap();
                let mut s = e.snapshot();
                let x = state();
                s.x.copy_from_slice(x.as_slice());
                for (i, v) in s.surge.iter_mut().enumerate() {
                    *v = 0.01 * (1.0 + (i % 5) as f64) * if i % 2 == 0 { 1.0 } else { -3.0 };
                }
                e.set_snapshot(&s).unwrap();
                let (x, u) = (*e.state(), *e.surge_state());
                let xdot = e.rhs(&x);
                let (mut force, mut moment) = ([0.0; 3], [0.0; 3]);
                let mut weight = 0.0;
                let mut bays = 0;
                for k in 0..config.compartments {
                    let b = e.bodies(k);
                    let ex = expected(b, &m, x[2 * k], x[2 * k + 1], xdot[2 * k + 1]);
                    let w = if mode == LoadMode::Full {
                        ex.full
                    } else {
                        ex.increment
                    };
                    force = add(force, w.0);
                    moment = add(moment, w.1);
                    weight += (b.m_f + b.m_p) * G;
                    let sb = e.surge(k);
                    if !sb.active() {
                        continue;
                    }
                    let ball_y = b.a_p * x[2 * k].sin();
                    for j in 0..sb.bays {
                        bays += 1;
                        let (uj, udj) =
                            (u[2 * k * MAX_BAYS + 2 * j], u[2 * k * MAX_BAYS + 2 * j + 1]);
                        assert!(uj != 0.0 && udj != 0.0);
                        let uddj = sb.surge_ddot(j, uj, udj, &m.field());
                        let r0 = add(sb.centres[j], [0.0, ball_y, 0.0]);
                        let (fs, ms) = point(sb.m_x, &m, |t| {
                            add(r0, [uj + udj * t + 0.5 * uddj * t * t, 0.0, 0.0])
                        });
                        let (f0, m0) = point(sb.m_x, &m, |_| r0);
                        // The surge is driven at the bay's centre line (section 13.2).
                        let (fc, _) = point(sb.m_x, &m, |t| {
                            add(sb.centres[j], [uj + udj * t + 0.5 * uddj * t * t, 0.0, 0.0])
                        });
                        let spring =
                            sb.m_x * (sb.omega * sb.omega * uj + 2.0 * sb.zeta * sb.omega * udj);
                        assert!(
                            (fc[0] - spring).abs() <= 1e-8 * weight,
                            "bay {j}: force along x {} against the spring's {spring}",
                            fc[0]
                        );
                        force = add(force, sub(fs, f0));
                        moment = add(moment, sub(ms, m0));
                    }
                }
                assert!(bays >= 2);
                let w = e.outputs().wrench;
                close(w.force, force, weight, &format!("{mode:?} force {m:?}"));
                close(
                    w.moment,
                    moment,
                    10.0 * weight,
                    &format!("{mode:?} moment {m:?}"),
                );
            }
        }
    }
}
