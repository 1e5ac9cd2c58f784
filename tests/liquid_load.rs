//! The load element of docs/model.md section 10 (MODEL.md section 10) against what is independent
//! of it: closed forms at rest and in a steady specific force, the single unit's `tank` mode (a
//! separate implementation of the same pendulum), a rigid roll-plane host written here (not the
//! project's vehicle code) coupled explicitly to the element and converging to the built-in truck,
//! the stability of the two load modes, and central differences of the directional derivatives.

use tanker_slosh::liquid::{
    LiquidLoad, LoadConfig, LoadInputs, LoadMode, LoadState, Motion, KINEMATIC_INPUTS,
    MAX_COMPARTMENTS, WRENCH_OUTPUTS,
};
use tanker_slosh::vehicle::idx;
use tanker_slosh::{Inputs, Mode, Model, ModelConfig, G};

fn at_rest(fill: f64) -> LoadInputs {
    LoadInputs {
        fills: [fill; MAX_COMPARTMENTS],
        ..LoadInputs::default()
    }
}

fn motion(f: [f64; 3], w: [f64; 3], a: [f64; 3]) -> Motion {
    Motion {
        specific_force: f,
        angular_velocity: w,
        angular_acceleration: a,
    }
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Check 1: at rest the full wrench is the weight at the static centroid about O, and the
/// increment is exactly 0, for one and four compartments and an offset point O.
#[test]
fn at_rest_full_is_the_weight_at_the_centroid_and_increment_is_zero() {
    for base in [LoadConfig::default(), LoadConfig::semitrailer()] {
        for origin in [[0.0; 3], [1.5, -0.4, -1.2]] {
            let fills = [0.3, 0.55, 0.8, 0.65];
            let inputs = LoadInputs {
                fills,
                ..LoadInputs::default()
            };
            let full = LiquidLoad::new(
                LoadConfig {
                    load_mode: LoadMode::Full,
                    origin,
                    ..base
                },
                inputs,
            )
            .unwrap();
            let (mut force, mut moment) = ([0.0f64; 3], [0.0f64; 3]);
            for k in 0..base.compartments {
                let p = full.payload(k);
                let section = base.section();
                let (len, xk) = base.layout();
                // The centroid from the tank's own geometry, not from the element.
                let lev = section.level(fills[k]).unwrap();
                let r = [xk[k] - origin[0], -origin[1], lev.h_cg0 - origin[2]];
                assert!((p.centroid[2] - r[2]).abs() < 1e-12, "centroid z");
                let m = section.liquid_mass(len[k], 1000.0, fills[k]);
                assert!((p.mass - m).abs() < 1e-9 * m, "mass {} {}", p.mass, m);
                assert!((p.inertia - m * len[k] * len[k] / 12.0).abs() < 1e-9 * p.inertia);
                let f = [0.0, 0.0, -m * G];
                let mk = cross(r, f);
                for i in 0..3 {
                    force[i] += f[i];
                    moment[i] += mk[i];
                }
            }
            let w = full.outputs().wrench;
            for i in 0..3 {
                assert!((w.force[i] - force[i]).abs() <= 1e-9 * force[2].abs());
                assert!((w.moment[i] - moment[i]).abs() <= 1e-9 * force[2].abs());
            }
            let inc = LiquidLoad::new(
                LoadConfig {
                    load_mode: LoadMode::Increment,
                    origin,
                    ..base
                },
                inputs,
            )
            .unwrap();
            assert_eq!(inc.outputs().wrench.components(), [0.0; 6]);
        }
    }
}

/// Check 2: a constant specific force (0, f_y, f_z) without rotation: with damping the pendulum
/// settles at tan theta = -(a_p / b_p) f_y / f_z and the full force is -m f.
#[test]
fn steady_specific_force_settles_at_the_closed_form_angle() {
    for (fy, fz, fill) in [(2.0, G, 0.6), (-3.5, 9.0, 0.45), (1.0, 11.0, 0.8)] {
        let config = LoadConfig {
            load_mode: LoadMode::Full,
            slosh_damping_ratio: 0.5,
            ..LoadConfig::default()
        };
        let mut e = LiquidLoad::new(
            config,
            LoadInputs {
                motion: motion([0.0, fy, fz], [0.0; 3], [0.0; 3]),
                fills: [fill; 4],
            },
        )
        .unwrap();
        for _ in 0..3000 {
            e.step(0.01).unwrap();
        }
        let b = *e.bodies(0);
        let want = (-(b.a_p / b.b_p) * fy / fz).atan();
        let th = e.state()[0];
        assert!((th - want).abs() < 1e-9, "theta {th} against {want}");
        let m = e.payload(0).mass;
        let w = e.outputs().wrench;
        assert!((w.force[1] + m * fy).abs() < 1e-6 * m * fz, "F_y");
        assert!((w.force[2] + m * fz).abs() < 1e-6 * m * fz, "F_z");
        assert!(w.force[0].abs() < 1e-9 * m * fz, "F_x");
    }
}

/// Check 3: without rotation and with f = (0, a_y, g) the element is the single unit's `tank`
/// mode (the paper's forced slosh, eq 40: a_y = 0.2 g sin(0.4 t) on T3 at fill 0.6): states and
/// forces agree to 1e-12 (relative to the liquid's weight for the forces).
#[test]
fn matches_the_tank_mode_of_the_vehicle_model() {
    for fill in [0.6, 0.3, 0.85] {
        let mut vehicle = Model::new(ModelConfig {
            mode: Mode::Tank,
            ..ModelConfig::default()
        })
        .unwrap();
        let mut e = LiquidLoad::new(
            LoadConfig {
                load_mode: LoadMode::Full,
                ..LoadConfig::default()
            },
            at_rest(fill),
        )
        .unwrap();
        let weight = e.payload(0).mass * G;
        let dt = 0.01;
        let mut worst = [0.0f64; 5];
        for k in 0..3000 {
            let t = k as f64 * dt;
            let a_y = 0.2 * G * (0.4 * t).sin() + if t > 20.0 { 2.0 } else { 0.0 };
            vehicle
                .set_inputs(Inputs {
                    steer: 0.0,
                    a_y,
                    fill,
                })
                .unwrap();
            let mut i = e.inputs();
            i.motion.specific_force = [0.0, a_y, G];
            e.set_inputs(i).unwrap();
            vehicle.step(dt).unwrap();
            e.step(dt).unwrap();
            let (vo, eo) = (vehicle.outputs(), e.outputs());
            let x = vehicle.state();
            let d = [
                (x[idx::THETA] - e.state()[0]).abs(),
                (x[idx::THETA_DOT] - e.state()[1]).abs(),
                (vo.slosh_force - eo.wrench.force[1]).abs() / weight,
                (vo.slosh_force_vertical - eo.wrench.force[2]).abs() / weight,
                (vo.slosh_moment - eo.wrench.moment[0]).abs() / weight,
            ];
            for (w, v) in worst.iter_mut().zip(d) {
                *w = w.max(v);
            }
        }
        assert!(worst.iter().all(|w| *w < 1e-12), "fill {fill}: {worst:?}");
        assert!(e.state()[0].abs() > 0.05, "the pendulum moved");
    }
}

/// The rigid roll-plane host of check 4, written here from section 5's roll equation (not the
/// project's vehicle code): the sprung mass and the rigid liquid payload roll about the roll axis,
/// which translates laterally with a_y; the liquid's increment moment about the roll axis (the
/// element's point O) is the generalised force.
struct RollHost {
    /// J = I_x + m_s h_s^2 + m z_G^2 about the roll axis, the gravity lever sum m_i z_i, stiffness
    /// and damping.
    j: f64,
    mz: f64,
    k: f64,
    c: f64,
}

impl RollHost {
    fn acc(&self, phi: f64, phid: f64, a_y: f64, moment: f64) -> f64 {
        (self.mz * (a_y * phi.cos() + G * phi.sin()) - self.k * phi - self.c * phid + moment)
            / self.j
    }
}

fn pulse(t: f64) -> f64 {
    // A 0.05 g single-sine lane-change pulse at 0.5 Hz (open interval 0 < t < 2 s).
    if t > 0.0 && t < 2.0 {
        0.05 * G * (std::f64::consts::PI * t).sin()
    } else {
        0.0
    }
}

/// The host of the single unit's roll plane with the element at the roll axis (O = (0, 0, -h_s)
/// in T: the tank bottom R is h_s above the roll axis), and the element.
fn roll_host(fill: f64, mode: LoadMode, host_mass_scale: f64) -> (RollHost, LiquidLoad) {
    let cfg = ModelConfig::default();
    let tr = cfg.truck;
    let h_s = tr.sprung_cg_height;
    let e = LiquidLoad::new(
        LoadConfig {
            load_mode: mode,
            origin: [0.0, 0.0, -h_s],
            ..LoadConfig::default()
        },
        at_rest(fill),
    )
    .unwrap();
    let p = e.payload(0);
    let z_g = p.centroid[2];
    let (m_s, i_x) = (
        tr.sprung_mass * host_mass_scale,
        tr.roll_inertia * host_mass_scale,
    );
    let carried = if mode == LoadMode::Increment {
        p.mass
    } else {
        0.0
    };
    let host = RollHost {
        j: i_x + m_s * h_s * h_s + carried * z_g * z_g,
        mz: m_s * h_s + carried * z_g,
        k: tr.roll_stiffness,
        c: tr.roll_damping,
    };
    (host, e)
}

/// Runs the explicit co-simulation of check 4 for `duration` at step `h`: at t_k the element
/// gets the host's specific force at O (the roll axis: (a_y, g) of the yaw frame, resolved in the
/// rolling tank frame), its roll rate and the roll acceleration of the last step; the host
/// integrates [t_k, t_k + h] by RK4 with the element's moment held. Returns the peaks of abs(phi)
/// and abs(theta) and the largest abs(phi) over the last second (for stability).
fn cosim(
    host: &RollHost,
    e: &mut LiquidLoad,
    h: f64,
    duration: f64,
    a_y: impl Fn(f64) -> f64,
) -> (f64, f64, f64) {
    let (mut phi, mut phid, mut phidd) = (0.0f64, 0.0f64, 0.0f64);
    let n = (duration / h).round() as usize;
    let (mut peak_phi, mut peak_th, mut tail) = (0.0f64, 0.0f64, 0.0f64);
    for k in 0..n {
        let t = k as f64 * h;
        let ay = a_y(t);
        let mut i = e.inputs();
        i.motion = motion(
            [
                0.0,
                ay * phi.cos() + G * phi.sin(),
                -ay * phi.sin() + G * phi.cos(),
            ],
            [phid, 0.0, 0.0],
            [phidd, 0.0, 0.0],
        );
        e.set_inputs(i).unwrap();
        let m = e.outputs().wrench.moment[0];
        match e.step(h) {
            Ok(_) => {}
            // A diverging coupling swings the pendulum past pi/2, where the element stops.
            Err(tanker_slosh::Error::PendulumBound { .. }) => {
                return (f64::INFINITY, f64::INFINITY, f64::INFINITY)
            }
            Err(err) => panic!("{err}"),
        }
        let f = |t: f64, p: f64, v: f64| host.acc(p, v, a_y(t), m);
        let (k1p, k1v) = (phid, f(t, phi, phid));
        let (k2p, k2v) = (
            phid + 0.5 * h * k1v,
            f(t + 0.5 * h, phi + 0.5 * h * k1p, phid + 0.5 * h * k1v),
        );
        let (k3p, k3v) = (
            phid + 0.5 * h * k2v,
            f(t + 0.5 * h, phi + 0.5 * h * k2p, phid + 0.5 * h * k2v),
        );
        let (k4p, k4v) = (phid + h * k3v, f(t + h, phi + h * k3p, phid + h * k3v));
        phi += h / 6.0 * (k1p + 2.0 * k2p + 2.0 * k3p + k4p);
        phid += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        phidd = f(t + h, phi, phid);
        if !phi.is_finite() || phi.abs() > 10.0 {
            return (f64::INFINITY, f64::INFINITY, f64::INFINITY);
        }
        peak_phi = peak_phi.max(phi.abs());
        peak_th = peak_th.max(e.state()[0].abs());
        if t > duration - 1.0 {
            tail = tail.max(phi.abs());
        }
    }
    (peak_phi, peak_th, tail)
}

/// The built-in single unit in roll_plane mode under the same pulse (a_y held at each short
/// step's midpoint): the reference of check 4.
fn builtin_roll_plane(fill: f64, duration: f64) -> (f64, f64) {
    let mut m = Model::new(ModelConfig {
        mode: Mode::RollPlane,
        ..ModelConfig::default()
    })
    .unwrap();
    let h = 5e-5;
    let (mut pp, mut pt) = (0.0f64, 0.0f64);
    for k in 0..(duration / h).round() as usize {
        let t = (k as f64 + 0.5) * h;
        m.set_inputs(Inputs {
            steer: 0.0,
            a_y: pulse(t),
            fill,
        })
        .unwrap();
        m.step(h).unwrap();
        pp = pp.max(m.state()[idx::PHI].abs());
        pt = pt.max(m.state()[idx::THETA].abs());
    }
    (pp, pt)
}

/// Check 4 (roll_plane): the re-assembled single unit converges to the built-in model at first
/// order, and the Richardson extrapolation 2 x(1 ms) - x(2 ms) lies within 1e-4 of the built-in
/// peaks of roll and pendulum angle.
#[test]
fn reassembled_roll_plane_truck_converges_to_the_built_in_model() {
    let (fill, duration) = (0.6, 4.0);
    let (ref_phi, ref_th) = builtin_roll_plane(fill, duration);
    let run = |h: f64| {
        let (host, mut e) = roll_host(fill, LoadMode::Increment, 1.0);
        let (p, t, _) = cosim(&host, &mut e, h, duration, pulse);
        (p, t)
    };
    let (p2, t2) = run(2e-3);
    let (p1, t1) = run(1e-3);
    let rel = |x: f64, r: f64| (x - r).abs() / r;
    let (e2, e1) = (rel(p2, ref_phi), rel(p1, ref_phi));
    eprintln!(
        "roll peak: ref {ref_phi:.6e}, 2 ms err {e2:.3e}, 1 ms err {e1:.3e}; theta: ref {ref_th:.6e}, 2 ms {:.3e}, 1 ms {:.3e}",
        rel(t2, ref_th),
        rel(t1, ref_th)
    );
    // First order: the error halves with the step.
    assert!(e2 > 1e-5 && (e2 / e1 - 2.0).abs() < 0.2, "order: {e2} {e1}");
    let rich_phi = 2.0 * p1 - p2;
    let rich_th = 2.0 * t1 - t2;
    eprintln!(
        "Richardson: roll {:.3e}, theta {:.3e} (relative to the built-in peaks)",
        rel(rich_phi, ref_phi),
        rel(rich_th, ref_th)
    );
    assert!(rel(rich_phi, ref_phi) < 1e-4, "phi {rich_phi} {ref_phi}");
    assert!(rel(rich_th, ref_th) < 1e-4, "theta {rich_th} {ref_th}");
}

/// Check 5: at a liquid-to-host mass ratio of 3 the explicit coupling stays stable in
/// "increment" mode for steps of 1-10 ms, and diverges in "full" mode.
#[test]
fn increment_is_stable_at_mass_ratio_three_and_full_diverges() {
    let fill = 0.9;
    let (_, e) = roll_host(fill, LoadMode::Increment, 1.0);
    let liquid = e.payload(0).mass;
    let scale = liquid / 3.0 / ModelConfig::default().truck.sprung_mass;
    for h in [1e-3, 2e-3, 5e-3, 1e-2] {
        let (host, mut e) = roll_host(fill, LoadMode::Increment, scale);
        let (peak, _, tail) = cosim(&host, &mut e, h, 12.0, pulse);
        eprintln!(
            "mass ratio 3, h = {h}: increment peak roll {peak:.5e} rad, last second {tail:.3e}"
        );
        assert!(
            peak.is_finite() && peak < 0.2,
            "increment at {h}: peak {peak}"
        );
        assert!(tail < peak, "increment at {h}: it decays ({tail} < {peak})");
        let (host, mut e) = roll_host(fill, LoadMode::Full, scale);
        let (peak, _, _) = cosim(&host, &mut e, h, 12.0, pulse);
        eprintln!("mass ratio 3, h = {h}: full peak roll {peak:.5e} rad");
        assert!(!peak.is_finite(), "full at {h} should diverge, peak {peak}");
    }
}

/// Check 6: the directional derivatives of dx/dt and of the wrench along each input and state
/// against central differences, in both load modes, with rotation and an offset O, for the
/// semitrailer's four compartments.
#[test]
fn directional_derivatives_match_central_differences() {
    for mode in LoadMode::ALL {
        let cfg = LoadConfig {
            load_mode: mode,
            origin: [0.7, -0.2, -1.1],
            slosh_damping_ratio: 0.1,
            ..LoadConfig::semitrailer()
        };
        let inputs = LoadInputs {
            motion: motion([0.4, 2.1, 9.6], [0.05, -0.1, 0.3], [0.4, -0.3, 0.2]),
            fills: [0.5, 0.7, 0.3, 0.6],
        };
        let e = LiquidLoad::new(cfg, inputs).unwrap();
        let x = LoadState::from([0.2, -0.3, -0.1, 0.4, 0.35, 0.1, -0.25, -0.2]);
        let eval = |x: &LoadState, k: [f64; 9]| {
            let mut f = e.clone();
            f.set_inputs(LoadInputs::from_kinematics(k, inputs.fills))
                .unwrap();
            (f.rhs(x), f.outputs_at(x).wrench.components())
        };
        let k0 = inputs.kinematics();
        for dir in 0..(8 + 9) {
            let (mut dx, mut dk) = (LoadState::zeros(), [0.0; 9]);
            if dir < 8 {
                dx[dir] = 1.0;
            } else {
                dk[dir - 8] = 1.0;
            }
            let (ad_x, ad_w) = e.directional_derivative(&x, &dx, &dk);
            let h = 1e-6;
            let (xp, xm) = (x + dx * h, x - dx * h);
            let kp: [f64; 9] = std::array::from_fn(|i| k0[i] + h * dk[i]);
            let km: [f64; 9] = std::array::from_fn(|i| k0[i] - h * dk[i]);
            let ((rp, wp), (rm, wm)) = (eval(&xp, kp), eval(&xm, km));
            let what = if dir < 8 {
                format!("state {dir}")
            } else {
                KINEMATIC_INPUTS[dir - 8].to_string()
            };
            for i in 0..8 {
                let fd = (rp[i] - rm[i]) / (2.0 * h);
                assert!(
                    (ad_x[i] - fd).abs() <= 1e-6 * (1.0 + fd.abs()),
                    "{mode:?} d xdot[{i}] / d {what}: {} against {fd}",
                    ad_x[i]
                );
            }
            for i in 0..6 {
                let fd = (wp[i] - wm[i]) / (2.0 * h);
                assert!(
                    (ad_w[i] - fd).abs() <= 1e-6 * (1.0 + fd.abs()),
                    "{mode:?} d {} / d {what}: {} against {fd}",
                    WRENCH_OUTPUTS[i],
                    ad_w[i]
                );
            }
        }
    }
}

/// Bad input is refused with a message naming the variable, the value and the limit, and the
/// last good state is kept.
#[test]
fn bad_input_is_refused_and_the_state_kept() {
    let mut e = LiquidLoad::new(LoadConfig::default(), at_rest(0.6)).unwrap();
    let mut i = e.inputs();
    i.motion.specific_force[1] = 2.0;
    e.set_inputs(i).unwrap();
    e.step(0.1).unwrap();
    let snap = e.snapshot();
    let mut bad = e.inputs();
    bad.motion.angular_velocity[2] = f64::NAN;
    let msg = e.set_inputs(bad).unwrap_err().to_string();
    assert!(msg.contains("angular_velocity_z") && msg.contains("NaN") && msg.contains("finite"));
    let mut bad = e.inputs();
    bad.fills[0] = 1.2;
    let msg = e.set_inputs(bad).unwrap_err().to_string();
    assert!(msg.contains("fill_1") && msg.contains("1.2"), "{msg}");
    assert_eq!(e.snapshot(), snap);
    let mut bad = e.inputs();
    bad.motion.specific_force[0] = 1e300;
    bad.motion.angular_velocity[0] = 1e300;
    assert!(
        e.set_inputs(bad).is_err(),
        "an overflowing output is refused"
    );
    assert_eq!(e.snapshot(), snap);
    // Finite inputs whose sum overflows are refused at the inputs, naming the largest.
    let mut bad = e.inputs();
    bad.motion.specific_force = [1.5e308, 1.7e308, 9.81];
    let msg = e.set_inputs(bad).unwrap_err().to_string();
    assert!(
        msg.contains("specific_force_y") && msg.contains("overflow"),
        "{msg}"
    );
    assert_eq!(e.snapshot(), snap);
    let msg = LiquidLoad::new(
        LoadConfig {
            origin: [0.0, 60.0, 0.0],
            ..LoadConfig::default()
        },
        at_rest(0.6),
    )
    .unwrap_err()
    .to_string();
    assert!(
        msg.contains("origin_y") && msg.contains("60") && msg.contains("50 m"),
        "{msg}"
    );
    // Refusals left the element where it was: it continues as a twin that saw no bad input.
    let mut twin = e.clone();
    e.step(0.1).unwrap();
    twin.step(0.1).unwrap();
    assert_eq!(e.snapshot(), twin.snapshot());
}

/// A snapshot continues bit for bit; an emptied compartment comes to rest.
#[test]
fn snapshot_continues_bit_for_bit_and_an_empty_compartment_rests() {
    let mut e = LiquidLoad::new(LoadConfig::semitrailer(), at_rest(0.5)).unwrap();
    let mut i = e.inputs();
    i.motion = motion([0.5, 1.5, 9.81], [0.0, 0.0, 0.2], [0.0; 3]);
    e.set_inputs(i).unwrap();
    for _ in 0..50 {
        e.step(0.01).unwrap();
    }
    let s = e.snapshot();
    let mut f = LiquidLoad::new(LoadConfig::semitrailer(), at_rest(0.5)).unwrap();
    f.set_snapshot(&s).unwrap();
    for _ in 0..50 {
        e.step(0.01).unwrap();
        f.step(0.01).unwrap();
    }
    assert_eq!(e.snapshot(), f.snapshot());
    assert_eq!(e.outputs(), f.outputs());
    let mut i = e.inputs();
    i.fills[2] = 0.0;
    e.set_inputs(i).unwrap();
    assert_eq!((e.state()[4], e.state()[5]), (0.0, 0.0));
    assert_eq!(e.outputs().slosh_frequencies[2], 0.0);
    e.step(0.1).unwrap();
    assert_eq!((e.state()[4], e.state()[5]), (0.0, 0.0));
}

/// The single unit's yaw-roll host of check 4 in vehicle mode, written here from section 5's
/// equations of motion with the liquid replaced by the rigid payload the element publishes (a
/// point at z_G above the roll axis with the yaw inertia m L^2 / 12), not the project's vehicle
/// code. State [beta, r, phi, phi']; the liquid's increment wrench (about O on the roll axis under
/// the centre of mass, in the rolling tank frame) enters as generalised forces: F . e_Y on the
/// lateral equation, M . e_Z on the yaw equation, M_x on the roll equation.
struct YawRollHost {
    cfg: ModelConfig,
    /// The rolling point masses (m, z above the roll axis): the sprung mass and the payload.
    bodies: [(f64, f64); 2],
    iz: f64,
}

impl YawRollHost {
    fn new(e: &LiquidLoad) -> Self {
        let cfg = ModelConfig {
            steering_ratio: 1.0,
            ..ModelConfig::default()
        };
        let tr = cfg.truck;
        let p = e.payload(0);
        Self {
            cfg,
            bodies: [
                (tr.sprung_mass, tr.sprung_cg_height),
                (p.mass, p.centroid[2]),
            ],
            iz: tr.yaw_inertia + p.inertia,
        }
    }

    /// [beta', r', phi''] at state `x`, road-wheel angle `delta` and the liquid's wrench `w`
    /// (force, moment) in the tank frame.
    fn acc(&self, x: [f64; 4], delta: f64, w: &[f64; 6]) -> [f64; 3] {
        let tr = &self.cfg.truck;
        let v = self.cfg.speed;
        let [beta, r, phi, phid] = x;
        let (s, c) = phi.sin_cos();
        let ff = tr.front_cornering_stiffness * (delta - beta - tr.front_axle_distance * r / v);
        let fr = tr.rear_cornering_stiffness * (-beta + tr.rear_axle_distance * r / v);
        // Generalised forces of the liquid: e_Y = (0, c, -s), e_Z = (0, s, c) in T.
        let q_y = w[1] * c - w[2] * s;
        let q_r = w[4] * s + w[5] * c;
        let q_phi = w[3];
        let mut m = nalgebra::Matrix3::<f64>::zeros();
        let mut f = nalgebra::Vector3::<f64>::zeros();
        let m_u = tr.unsprung_mass;
        m[(0, 0)] = m_u * v;
        f[0] = ff + fr + q_y - m_u * v * r;
        m[(1, 1)] = self.iz;
        m[(1, 2)] = -tr.roll_yaw_inertia;
        f[1] = tr.front_axle_distance * ff - tr.rear_axle_distance * fr + q_r;
        m[(2, 2)] = tr.roll_inertia;
        m[(2, 1)] = -tr.roll_yaw_inertia;
        f[2] = q_phi - tr.roll_stiffness * phi - tr.roll_damping * phid;
        for &(mi, z) in &self.bodies {
            // a_Y = V beta' + V r - z c phi'' + z s (phi'^2 + r^2); a_Z = -z (s phi'' + c phi'^2);
            // a_X = r' z s + 2 r z c phi' - r V beta; Y = -z s; dY/dphi = -z c, dZ/dphi = -z s.
            m[(0, 0)] += mi * v;
            m[(0, 2)] += -mi * z * c;
            f[0] -= mi * (v * r + z * s * (phid * phid + r * r));
            m[(1, 1)] += mi * z * z * s * s;
            f[1] -= mi * z * s * (2.0 * r * z * c * phid - r * v * beta);
            m[(2, 0)] += -mi * z * c * v;
            m[(2, 2)] += mi * z * z;
            f[2] += mi * (z * c * v * r + r * r * z * z * s * c + G * z * s);
        }
        let a = m.lu().solve(&f).expect("regular");
        [a[0], a[1], a[2]]
    }
}

/// A 0.5 Hz single-sine steer (road-wheel angle, open interval 0 < t < 2 s) that reaches about
/// 0.05 g at 20 m/s.
fn steer_pulse(t: f64) -> f64 {
    if t > 0.0 && t < 2.0 {
        0.006 * (std::f64::consts::PI * t).sin()
    } else {
        0.0
    }
}

/// The explicit co-simulation of check 4 in vehicle mode at step `h` over `duration`: at t_k the
/// element gets the specific force at O (the roll axis under the centre of mass: (-r V beta,
/// V (beta' + r), g) in the yaw frame, resolved in the rolling tank frame), omega = (phi', r sin phi,
/// r cos phi) and its derivative from the host's accelerations of the last step; the host
/// integrates [t_k, t_k + h] by RK4 with the wrench held. Peaks of abs(phi), abs(theta), abs(r).
fn cosim_vehicle(h: f64, duration: f64) -> [f64; 3] {
    let mut e = LiquidLoad::new(
        LoadConfig {
            origin: [0.0, 0.0, -ModelConfig::default().truck.sprung_cg_height],
            ..LoadConfig::default()
        },
        at_rest(0.6),
    )
    .unwrap();
    let host = YawRollHost::new(&e);
    let v = host.cfg.speed;
    let mut x = [0.0f64; 4];
    let mut acc = [0.0f64; 3];
    let mut peaks = [0.0f64; 3];
    for k in 0..(duration / h).round() as usize {
        let t = k as f64 * h;
        let [beta, r, phi, phid] = x;
        let (s, c) = phi.sin_cos();
        let (ay, ax) = (v * (acc[0] + r), -r * v * beta);
        let mut i = e.inputs();
        i.motion = motion(
            [ax, ay * c + G * s, -ay * s + G * c],
            [phid, r * s, r * c],
            [acc[2], acc[1] * s + r * phid * c, acc[1] * c - r * phid * s],
        );
        e.set_inputs(i).unwrap();
        let w = e.outputs().wrench.components();
        e.step(h).unwrap();
        let f = |t: f64, x: [f64; 4]| {
            let a = host.acc(x, steer_pulse(t), &w);
            [a[0], a[1], x[3], a[2]]
        };
        let add = |x: [f64; 4], k: [f64; 4], s: f64| std::array::from_fn(|j| x[j] + s * k[j]);
        let k1 = f(t, x);
        let k2 = f(t + 0.5 * h, add(x, k1, 0.5 * h));
        let k3 = f(t + 0.5 * h, add(x, k2, 0.5 * h));
        let k4 = f(t + h, add(x, k3, h));
        x = std::array::from_fn(|j| x[j] + h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]));
        acc = host.acc(x, steer_pulse(t + h), &w);
        peaks[0] = peaks[0].max(x[2].abs());
        peaks[1] = peaks[1].max(e.state()[0].abs());
        peaks[2] = peaks[2].max(x[1].abs());
    }
    peaks
}

/// Check 4 (vehicle mode): the re-assembled single unit (the host above, the element in
/// "increment" mode) converges to the built-in vehicle model at first order, and the Richardson
/// extrapolation from 2 and 1 ms lies within 1e-4 of the built-in peaks of roll and pendulum angle
/// (and yaw rate).
#[test]
fn reassembled_vehicle_converges_to_the_built_in_model() {
    let duration: f64 = 4.0;
    let mut m = Model::new(ModelConfig {
        steering_ratio: 1.0,
        ..ModelConfig::default()
    })
    .unwrap();
    let mut reference = [0.0f64; 3];
    for _ in 0..(duration / 1e-3).round() as usize {
        m.step_steered(1e-3, steer_pulse).unwrap();
        let x = m.state();
        reference[0] = reference[0].max(x[idx::PHI].abs());
        reference[1] = reference[1].max(x[idx::THETA].abs());
        reference[2] = reference[2].max(x[idx::R].abs());
    }
    let (p2, p1) = (cosim_vehicle(2e-3, duration), cosim_vehicle(1e-3, duration));
    for (j, what) in ["roll", "pendulum", "yaw rate"].iter().enumerate() {
        let rel = |x: f64| (x - reference[j]).abs() / reference[j];
        let rich = 2.0 * p1[j] - p2[j];
        eprintln!(
            "vehicle mode, {what}: built-in peak {:.6e}; error at 2 ms {:.3e}, 1 ms {:.3e}, Richardson {:.3e}",
            reference[j],
            rel(p2[j]),
            rel(p1[j]),
            rel(rich)
        );
        assert!(
            rel(rich) < 1e-4,
            "{what}: Richardson {rich} against {}",
            reference[j]
        );
        assert!(
            (rel(p2[j]) / rel(p1[j]) - 2.0).abs() < 0.2,
            "{what}: first order, the error halves with the step"
        );
    }
    assert!(
        reference[0] > 0.005,
        "the pulse rolls the truck: {}",
        reference[0]
    );
}

/// The element keeps the terms that its inputs fix for every evaluation (the specific force's
/// field and each compartment's held terms, docs/model.md section 10.2) beside the inputs. After
/// any history of changes (accepted and refused inputs, new fills, a new configuration, a
/// restored snapshot) it computes the same bits as an element built afresh at the same
/// configuration, inputs and state: outputs, state derivative and the next step.
#[test]
fn kept_terms_follow_every_change_of_inputs_fills_and_configuration() {
    let fresh_twin = |e: &LiquidLoad| {
        let mut f = LiquidLoad::new(*e.config(), e.inputs()).unwrap();
        f.set_snapshot(&e.snapshot()).unwrap();
        f
    };
    let same = |e: &mut LiquidLoad, what: &str| {
        let mut f = fresh_twin(e);
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        let (a, b) = (e.outputs(), f.outputs());
        assert_eq!(
            bits(&a.wrench.components()),
            bits(&b.wrench.components()),
            "{what}"
        );
        assert_eq!(
            bits(a.pendulum_angles.as_slice()),
            bits(b.pendulum_angles.as_slice()),
            "{what}"
        );
        // Every other output too (rates, frequencies, surge, validity): those the parameters fix
        // are written with them, the others at each evaluation.
        assert_eq!(a, b, "{what}: every output");
        let x = *e.state();
        assert_eq!(
            bits(e.rhs(&x).as_slice()),
            bits(f.rhs(&x).as_slice()),
            "{what}"
        );
        let (mut e2, before) = (e.clone(), e.snapshot());
        e2.step(0.01).unwrap();
        f.step(0.01).unwrap();
        assert_eq!(e2.snapshot(), f.snapshot(), "{what}: the next step");
        assert_eq!(e.snapshot(), before);
    };
    let moving = |f_y: f64, w: f64, fills: [f64; MAX_COMPARTMENTS]| LoadInputs {
        motion: motion([0.4, f_y, 9.7], [w, -0.3 * w, 0.5 * w], [0.2, -w, 0.1]),
        fills,
    };
    let mut e = LiquidLoad::new(
        LoadConfig {
            origin: [0.4, -0.2, 0.3],
            ..LoadConfig::semitrailer()
        },
        moving(1.0, 0.1, [0.6, 0.5, 0.7, 0.4]),
    )
    .unwrap();
    e.step(0.05).unwrap();
    same(&mut e, "after new and a step");
    e.set_inputs(moving(2.5, -0.2, [0.6, 0.5, 0.7, 0.4]))
        .unwrap();
    same(&mut e, "after new kinematics");
    let mut bad = moving(3.0, 0.3, [0.6, 0.5, 0.7, 0.4]);
    bad.motion.specific_force[0] = 1e300;
    bad.motion.angular_velocity[0] = 1e300;
    assert!(e.set_inputs(bad).is_err());
    same(&mut e, "after refused kinematics");
    e.set_inputs(moving(-1.5, 0.25, [0.3, 0.9, 0.0, 0.55]))
        .unwrap();
    e.step(0.05).unwrap();
    same(&mut e, "after new fills");
    let mut bad = moving(-1.5, 0.25, [0.3, 0.9, 0.0, 0.55]);
    bad.fills[2] = 1.5;
    assert!(e.set_inputs(bad).is_err());
    same(&mut e, "after refused fills");
    e.set_config(LoadConfig {
        longitudinal_slosh: true,
        ..*e.config()
    })
    .unwrap();
    e.step(0.05).unwrap();
    same(&mut e, "after longitudinal slosh on and a step");
    e.set_config(LoadConfig {
        load_mode: LoadMode::Full,
        compartments: 1,
        longitudinal_slosh: false,
        ..*e.config()
    })
    .unwrap();
    same(&mut e, "after a new configuration");
    e.set_inputs(moving(0.8, -0.1, [0.45; MAX_COMPARTMENTS]))
        .unwrap();
    e.step(0.05).unwrap();
    same(&mut e, "after one more step");
}
