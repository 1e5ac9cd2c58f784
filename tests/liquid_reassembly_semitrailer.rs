//! Check 4 of the load element (docs/model.md section 10.5, MODEL.md section 10) for the tractor
//! tank-semitrailer: its roll plane (docs/model.md sections 8.2-8.3, `roll_plane` mode) written
//! here as a rigid host (not the project's articulated code) that carries the four compartments'
//! liquid as the rigid payloads the element publishes, coupled by an explicit co-simulation to the
//! element in "increment" mode, converges to the built-in articulated model with the step.

use nalgebra::{SMatrix, SVector};
use tanker_slosh::articulated::{ArticulatedConfig, ArticulatedParams, Inputs, Model, Stepper};
use tanker_slosh::liquid::{LiquidLoad, LoadConfig, LoadInputs, LoadMode, Motion};
use tanker_slosh::{Mode, G};

/// The fills of the four compartments (volumes 2:1:1:2), distinct so that the four pendulums
/// differ.
const FILLS: [f64; 4] = [0.6, 0.45, 0.75, 0.55];

/// A single-sine lateral-acceleration pulse of `amplitude` [g] at 0.5 Hz (open interval
/// 0 < t < 2 s), the shape of the single unit's in tests/liquid_load.rs.
fn pulse(amplitude: f64) -> impl Fn(f64) -> f64 + Copy {
    move |t: f64| {
        if t > 0.0 && t < 2.0 {
            amplitude * G * (std::f64::consts::PI * t).sin()
        } else {
            0.0
        }
    }
}

/// The roll plane of the tractor tank-semitrailer (docs/model.md 8.2-8.3 in `roll_plane` mode),
/// written from the document: coordinates q = [th_s1, th_s2, th_s3, th_u1, th_u2, th_u3], base
/// speeds frozen, every particle's base accelerating a_y; inertia linearised in the roll angles
/// (constant mass matrix: each particle m at z above its body's roll centre has partials -z on
/// th_si and -z_ui on th_ui), applied forces with exact levers. The liquid is the element's rigid
/// payloads (points at their static centroids on body 3); the element's increment wrench acts on
/// body 3 at O = roll centre 3: its moment about O on th_s3, its force through O's travel with
/// th_u3.
struct Host {
    m_inv: SMatrix<f64, 6, 6>,
    /// Sum of m z over the rigid particles of each sprung body, and each sprung body's mass.
    mz: [f64; 3],
    m_body: [f64; 3],
    /// Kingpin heights above the roll centres (z_fr, z_52, z_53), roll centres above the axle
    /// centres z_u, tyre radii R_t.
    z_k: [f64; 3],
    z_u: [f64; 3],
    r_t: [f64; 3],
    kappa_fr: f64,
    k_f: [f64; 3],
    c_f: [f64; 3],
    k_t: [f64; 3],
    c_t: [f64; 3],
    /// Tyre moment limits W_i T_i / 2.
    lim: [f64; 3],
    k_tr: f64,
    k_c: f64,
    /// Static masses on the axle groups M_i = W_i / g and on the kingpin M_5.
    m_axle: [f64; 3],
    m_5: f64,
}

/// Host state: q then q'.
type HostState = [f64; 12];

/// The liquid's increment wrench on the host, in the tank frame about O: roll moment M_x and the
/// force's y and z components.
#[derive(Clone, Copy)]
struct Increment {
    moment_x: f64,
    force_y: f64,
    force_z: f64,
}

impl Host {
    /// The host of the articulated preset `v` with the liquid of `e` (its payloads relative to
    /// O = roll centre 3, at the compartments' stations of `v`).
    fn new(v: &ArticulatedParams, e: &LiquidLoad) -> Self {
        let r = &v.roll;
        let y = &v.yaw;
        let hrc = [r.r_t1 + r.z_u1, r.r_t2 + r.z_u2, r.r_t3 + r.z_u3];
        let z_u = [r.z_u1, r.z_u2, r.z_u3];
        // Particles on the sprung bodies: (mass, body, height above its roll centre).
        let mut particles = vec![(r.m_f, 0, r.z_r1), (r.m_r, 1, r.z_r2), (r.m_t, 2, r.z_r3)];
        let liquid: Vec<(f64, f64)> = (0..4)
            .map(|c| (e.payload(c).mass, e.payload(c).centroid[2]))
            .collect();
        for &(m, z) in &liquid {
            particles.push((m, 2, z));
        }
        let mut m = SMatrix::<f64, 6, 6>::zeros();
        let (mut mz, mut m_body) = ([0.0; 3], [0.0; 3]);
        for &(mass, i, z) in &particles {
            let mut w = SVector::<f64, 6>::zeros();
            w[i] = -z;
            w[3 + i] = -z_u[i];
            m += mass * w * w.transpose();
            mz[i] += mass * z;
            m_body[i] += mass;
        }
        let share = y.tractor_roll_inertia / (r.m_f + r.m_r);
        m[(0, 0)] += share * r.m_f;
        m[(1, 1)] += share * r.m_r;
        m[(2, 2)] += y.trailer_roll_inertia;
        for i in 0..3 {
            m[(3 + i, 3 + i)] += y.unsprung_roll_inertia[i];
        }
        // Static loads from the stations (docs/model.md 8.1): the semitrailer's moment balance
        // about its axle group gives the kingpin's share.
        let g = v.geometry();
        let mut trailer = (r.m_t + r.m_u3, r.m_t * g.xi_tare + r.m_u3 * g.l2);
        for (c, &(mc, _)) in liquid.iter().enumerate() {
            trailer.0 += mc;
            trailer.1 += mc * g.xi_compartments[c];
        }
        let m_5 = trailer.0 - trailer.1 / g.l2;
        let m_axle = [
            r.m_f + r.m_u1 + r.kappa_fr * m_5,
            r.m_r + r.m_u2 + (1.0 - r.kappa_fr) * m_5,
            trailer.0 - m_5,
        ];
        let tracks = [r.t_1, r.t_2, r.t_3];
        Self {
            m_inv: m.try_inverse().expect("regular mass matrix"),
            mz,
            m_body,
            z_k: hrc.map(|h| r.h_5 - h),
            z_u,
            r_t: [r.r_t1, r.r_t2, r.r_t3],
            kappa_fr: r.kappa_fr,
            k_f: [r.k_f1, r.k_f2, r.k_f3],
            c_f: y.suspension_damping,
            k_t: [r.k_t1, r.k_t2, r.k_t3],
            c_t: y.tyre_damping,
            lim: std::array::from_fn(|i| m_axle[i] * G * tracks[i] / 2.0),
            k_tr: r.k_tr,
            k_c: r.k_c,
            m_axle,
            m_5,
        }
    }

    /// The roll accelerations q'' at state `x`, lateral acceleration `a_y` and the liquid's
    /// increment `w`.
    fn acc(&self, x: &HostState, a_y: f64, w: &Increment) -> [f64; 6] {
        let mut f = SVector::<f64, 6>::zeros();
        // roll_plane: the kingpin's lateral force and the tyres' are the static shares of a_y.
        let (f_k, w_5) = (self.m_5 * a_y, self.m_5 * G);
        let kk = [self.kappa_fr, 1.0 - self.kappa_fr, -1.0];
        for i in 0..3 {
            let (s, u, sd, ud) = (x[i], x[3 + i], x[6 + i], x[9 + i]);
            let ((ss, cs), (su, cu)) = (s.sin_cos(), u.sin_cos());
            let susp = self.k_f[i] * (s - u) + self.c_f[i] * (sd - ud);
            let tyre = (self.k_t[i] * u).clamp(-self.lim[i], self.lim[i]);
            f[i] = self.mz[i] * (G * ss + a_y * cs) + kk[i] * self.z_k[i] * (f_k * cs + w_5 * ss)
                - susp;
            f[3 + i] = self.m_body[i] * self.z_u[i] * (G * su + a_y * cu)
                + kk[i] * self.z_u[i] * (f_k * cu + w_5 * su)
                + susp
                - tyre
                - self.c_t[i] * ud
                + self.m_axle[i] * a_y * self.r_t[i] * cu;
        }
        let (s1, s2, s3) = (x[0], x[1], x[2]);
        f[0] += self.k_tr * (s2 - s1);
        f[1] += -self.k_tr * (s2 - s1) + self.k_c * (s3 - s2);
        f[2] += -self.k_c * (s3 - s2);
        // The liquid's increment: its moment about O on th_s3; its force (turned from the tank
        // frame to the road by th_s3) through O's travel (-z_u3 cos u3, -z_u3 sin u3) per th_u3.
        let ((ss, cs), (su, cu)) = (s3.sin_cos(), x[5].sin_cos());
        let f_road = (
            w.force_y * cs - w.force_z * ss,
            w.force_y * ss + w.force_z * cs,
        );
        f[2] += w.moment_x;
        f[5] += -self.z_u[2] * (f_road.0 * cu + f_road.1 * su);
        let a = self.m_inv * f;
        std::array::from_fn(|j| a[j])
    }

    /// One RK4 step of `h` from `t` with the increment held.
    fn rk4(
        &self,
        x: &HostState,
        t: f64,
        h: f64,
        w: &Increment,
        a_y: impl Fn(f64) -> f64,
    ) -> HostState {
        let d = |t: f64, x: &HostState| -> HostState {
            let a = self.acc(x, a_y(t), w);
            std::array::from_fn(|j| if j < 6 { x[6 + j] } else { a[j - 6] })
        };
        let add = |x: &HostState, k: &HostState, s: f64| -> HostState {
            std::array::from_fn(|j| x[j] + s * k[j])
        };
        let k1 = d(t, x);
        let k2 = d(t + 0.5 * h, &add(x, &k1, 0.5 * h));
        let k3 = d(t + 0.5 * h, &add(x, &k2, 0.5 * h));
        let k4 = d(t + h, &add(x, &k3, h));
        std::array::from_fn(|j| x[j] + h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]))
    }
}

/// The preset, and the element at roll centre 3 (O = (0, 0, -z_bottom) in T: the tank bottom R
/// is z_bottom = tank_bottom - (R_t3 + z_u3) above it) with the preset's tank and the fills.
fn parts() -> (ArticulatedParams, LiquidLoad) {
    let v = ArticulatedParams::paper();
    let r = &v.roll;
    let z_bottom = r.tank_bottom - (r.r_t3 + r.z_u3);
    let e = LiquidLoad::new(
        LoadConfig {
            load_mode: LoadMode::Increment,
            origin: [0.0, 0.0, -z_bottom],
            tank_length: r.tank_length,
            liquid_density: r.liquid_density,
            ..LoadConfig::semitrailer()
        },
        LoadInputs {
            fills: FILLS,
            ..LoadInputs::default()
        },
    )
    .unwrap();
    (v, e)
}

/// The explicit co-simulation at step `h` over `duration`: at t_k the element gets the specific
/// force at O (roll centre 3, whose road acceleration is a_y - z_u3 th_u3'' laterally), resolved
/// in the tank frame rolled by th_s3, omega = (th_s3', 0, 0) and alpha = (th_s3'', 0, 0) from the
/// host's accelerations at the end of its last step; the host integrates [t_k, t_k + h] by RK4
/// with the increment held. Peaks of abs(th_s3) and of each abs(theta_c).
fn cosim(h: f64, duration: f64, a_y: impl Fn(f64) -> f64 + Copy) -> [f64; 5] {
    let (v, mut e) = parts();
    let host = Host::new(&v, &e);
    let z_u3 = v.roll.z_u3;
    let mut x: HostState = [0.0; 12];
    let mut acc = [0.0f64; 6];
    let mut peaks = [0.0f64; 5];
    for k in 0..(duration / h).round() as usize {
        let t = k as f64 * h;
        let (ss, cs) = x[2].sin_cos();
        let a_o = a_y(t) - z_u3 * acc[5];
        let mut i = e.inputs();
        i.motion = Motion {
            specific_force: [0.0, a_o * cs + G * ss, -a_o * ss + G * cs],
            angular_velocity: [x[8], 0.0, 0.0],
            angular_acceleration: [acc[2], 0.0, 0.0],
        };
        e.set_inputs(i).unwrap();
        let o = e.outputs().wrench;
        let w = Increment {
            moment_x: o.moment[0],
            force_y: o.force[1],
            force_z: o.force[2],
        };
        e.step(h).unwrap();
        x = host.rk4(&x, t, h, &w, a_y);
        acc = host.acc(&x, a_y(t + h), &w);
        peaks[0] = peaks[0].max(x[2].abs());
        for c in 0..4 {
            peaks[1 + c] = peaks[1 + c].max(e.outputs().pendulum_angles[c].abs());
        }
    }
    peaks
}

/// The built-in articulated model in `roll_plane` mode (the preset's vehicle, T3, the fills)
/// at rest.
fn builtin_model() -> Model {
    Model::with_inputs(
        ArticulatedConfig {
            mode: Mode::RollPlane,
            vehicle: ArticulatedParams::paper(),
            stepper: Stepper::Exponential,
            ..ArticulatedConfig::default()
        },
        Inputs {
            fills: FILLS,
            ..Inputs::default()
        },
    )
    .unwrap()
}

/// The built-in model under the pulse `a_y` (held at each 0.1 ms step's midpoint): the
/// reference. Peaks of abs(roll_angle) (th_s3) and of each abs(pendulum_angle_c).
fn builtin(duration: f64, a_y: impl Fn(f64) -> f64) -> [f64; 5] {
    let mut m = builtin_model();
    let h = 1e-4;
    let mut peaks = [0.0f64; 5];
    for k in 0..(duration / h).round() as usize {
        let t = (k as f64 + 0.5) * h;
        m.set_inputs(Inputs {
            a_y: a_y(t),
            fills: FILLS,
            ..Inputs::default()
        })
        .unwrap();
        m.step(h).unwrap();
        let o = m.outputs();
        peaks[0] = peaks[0].max(o.roll_angle.abs());
        for c in 0..4 {
            peaks[1 + c] = peaks[1 + c].max(o.pendulum_angles[c].abs());
        }
    }
    peaks
}

/// The quantities compared: the semitrailer's sprung roll th_s3 and the four pendulum angles.
const NAMES: [&str; 5] = [
    "roll_angle (th_s3)",
    "pendulum_angle_1",
    "pendulum_angle_2",
    "pendulum_angle_3",
    "pendulum_angle_4",
];

/// At pulse `amplitude` [g]: the built-in peaks and the co-simulation's signed errors relative
/// to them at 2 ms and at 1 ms, and of the Richardson extrapolations 2 x(1 ms) - x(2 ms) and
/// 2 x(0.5 ms) - x(1 ms).
fn errors(amplitude: f64) -> ([f64; 5], [[f64; 4]; 5]) {
    let duration = 4.0;
    let a_y = pulse(amplitude);
    let reference = builtin(duration, a_y);
    let [p2, p1, p05] = [2e-3, 1e-3, 5e-4].map(|h| cosim(h, duration, a_y));
    let errs = std::array::from_fn(|j| {
        let rel = |x: f64| (x - reference[j]) / reference[j];
        let e = [
            rel(p2[j]),
            rel(p1[j]),
            rel(2.0 * p1[j] - p2[j]),
            rel(2.0 * p05[j] - p1[j]),
        ];
        eprintln!(
            "{amplitude} g, {}: built-in peak {:.6e}; error at 2 ms {:.3e}, 1 ms {:.3e}, Richardson 2/1 ms {:+.3e}, 1/0.5 ms {:+.3e}",
            NAMES[j], reference[j], e[0], e[1], e[2], e[3]
        );
        e
    });
    (reference, errs)
}

/// The element and the built-in model carry the same liquid: each compartment's mass and static
/// centroid height above roll centre 3 (the host's payloads) are the built-in's.
#[test]
fn the_payloads_are_the_built_in_liquid() {
    let (_, e) = parts();
    let m = builtin_model();
    for c in 0..4 {
        let cp = &m.bodies().compartments[c];
        let p = &cp.pendulum;
        let z = (p.fixed_mass * cp.z_fixed + p.pendulum_mass * (cp.b_centre - p.b_p)) / p.mass;
        let q = e.payload(c);
        assert!((q.mass - p.mass).abs() <= 1e-12 * p.mass, "mass {c}");
        assert!((q.centroid[2] - z).abs() <= 1e-12, "centroid {c}");
        assert!(e.bodies(c).m_p > 0.0, "compartment {c} sloshes");
    }
}

/// Check 4 (docs/model.md 10.5) for the semitrailer's four compartments in `roll_plane` mode:
/// the host above with the element in "increment" mode converges to the built-in articulated
/// model at first order (the errors in the peaks of th_s3 and of the four pendulum angles halve
/// from 2 ms to 1 ms), and the Richardson extrapolation from 2 and 1 ms lies within 1e-4 of the
/// built-in peaks, at MODEL.md's 0.05 g pulse (the pendulums swing to 0.24-0.25 rad) and at half
/// of it.
///
/// The co-simulation's own limit (Richardson from 1 and 0.5 ms) lies within 2e-5 of the
/// built-in peaks at both amplitudes (measured 1.1e-5 at most): the built-in balls move exactly
/// in the tank's roll as the element's do (docs/model.md 8.2 item 5). With their partials taken
/// at th_s3 = 0, as before the fourth round, that limit differed by up to 2.8e-4 at 0.05 g
/// (pendulum 3), growing like the amplitude squared: the balls' centripetal acceleration
/// -th_s3'^2 r and the half of their Coriolis acceleration that the element has and they had not.
#[test]
fn reassembled_roll_plane_semitrailer_converges_to_the_built_in_model() {
    for amplitude in [0.05, 0.025] {
        let (reference, errs) = errors(amplitude);
        assert!(
            reference[0] > 0.2 * amplitude,
            "the pulse rolls the semitrailer: {}",
            reference[0]
        );
        for (j, what) in NAMES.iter().enumerate() {
            let [e2, e1, rich, limit] = errs[j];
            assert!(
                e2.abs() > 1e-4,
                "{amplitude} g, {what}: the coupling's error is measured: {e2}"
            );
            assert!(
                (e2 / e1 - 2.0).abs() < 0.1,
                "{amplitude} g, {what}: first order, the error halves with the step: {e2} {e1}"
            );
            assert!(
                rich.abs() < 1e-4,
                "{amplitude} g, {what}: Richardson {rich}"
            );
            assert!(
                limit.abs() < 2e-5,
                "{amplitude} g, {what}: the co-simulation's limit {limit}"
            );
        }
    }
}
