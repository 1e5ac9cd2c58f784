//! The reference form of the single-unit equations (docs/model.md section 5): the general
//! assembly of M(q) and f from each body's kinematics ([`Model::equations`], [`Model::evaluate`]),
//! the linearised check matrices of section 5 ([`Model::linearised`]) and the dense solve on them.
//! The fast right-hand side of the parent module is checked against these by the tests; the
//! simulation never calls them.

use nalgebra::{Matrix4, Vector4};

use super::{idx, lu_factor, lu_solve, xdot_of, Evaluation, Model, State};
use crate::params::Mode;
use crate::{trig, G};

/// Positions, velocities and accelerations of one rolling body in the yaw frame.
#[derive(Debug, Clone, Copy, Default)]
struct BodyKin {
    y: f64,
    z: f64,
    /// dY/dtheta, dZ/dtheta.
    yt: f64,
    zt: f64,
    /// dY/dt.
    yd: f64,
    /// Known parts of the accelerations (everything but the unknown second derivatives).
    ay0: f64,
    az0: f64,
}

/// The assembled equations (the reference assembly of [`Model::equations`]).
struct Built {
    m: Matrix4<f64>,
    f: Vector4<f64>,
}

impl Model {
    /// The nonlinear equations of motion M(q) [beta', r', phi'', theta'']^T = f(x, delta, V) at state
    /// `x` with the current inputs. Rows and columns of the accelerations a mode (or a missing slosh
    /// DOF) does not have are replaced by identity rows with zero right-hand side.
    pub fn equations(&self, x: &State) -> (Matrix4<f64>, Vector4<f64>) {
        let e = self.build(x);
        (e.m, e.f)
    }

    /// The bodies s, f, p with their kinematics at `x`, and the speed V of the mode.
    #[inline]
    fn body_kinematics(&self, x: &State) -> ([(f64, BodyKin); 3], f64) {
        let bd = &self.eq.bodies;
        let cfg = &self.eq.config;
        let mode = cfg.mode;
        let v = if mode == Mode::Vehicle {
            cfg.speed
        } else {
            0.0
        };
        let r = x[idx::R];
        let (phi, phid) = (x[idx::PHI], x[idx::PHI_DOT]);
        let (th, thd) = (x[idx::THETA], x[idx::THETA_DOT]);
        let (s, c) = trig::sin_cos(phi);
        // Lateral acceleration of the roll axis without the unknown V beta' part.
        let base = if mode == Mode::Vehicle {
            v * r
        } else {
            self.inputs.a_y
        };

        let kin = |y: f64, z: f64, yth: f64, zth: f64, ytt: f64, ztt: f64| -> BodyKin {
            let yy = y * c - z * s;
            let zz = y * s + z * c;
            let yt = yth * c - zth * s;
            let zt = yth * s + zth * c;
            let yttr = ytt * c - ztt * s;
            let zttr = ytt * s + ztt * c;
            BodyKin {
                y: yy,
                z: zz,
                yt,
                zt,
                yd: yt * thd - zz * phid,
                ay0: base + yttr * thd * thd
                    - 2.0 * zt * thd * phid
                    - yy * phid * phid
                    - r * r * yy,
                az0: zttr * thd * thd + 2.0 * yt * thd * phid - zz * phid * phid,
            }
        };
        let (sth, cth) = trig::sin_cos(th);
        let bodies = [
            (bd.m_s, kin(0.0, bd.h_s, 0.0, 0.0, 0.0, 0.0)),
            (bd.m_f, kin(0.0, bd.h1, 0.0, 0.0, 0.0, 0.0)),
            (
                bd.m_p,
                kin(
                    bd.a_p * sth,
                    bd.bc - bd.b_p * cth,
                    bd.a_p * cth,
                    bd.b_p * sth,
                    -bd.a_p * sth,
                    bd.b_p * cth,
                ),
            ),
        ];
        (bodies, v)
    }

    fn build(&self, x: &State) -> Built {
        let bd = &self.eq.bodies;
        let cfg = &self.eq.config;
        let tr = &cfg.truck;
        let mode = cfg.mode;
        let slosh = self.eq.pendulum.has_slosh();
        let (bodies, v) = self.body_kinematics(x);
        let (beta, r) = (x[idx::BETA], x[idx::R]);
        let (phi, phid) = (x[idx::PHI], x[idx::PHI_DOT]);
        let thd = x[idx::THETA_DOT];
        let base = if mode == Mode::Vehicle {
            v * r
        } else {
            self.inputs.a_y
        };
        let p = bodies[2].1;

        let mut m = Matrix4::<f64>::zeros();
        let mut f = Vector4::<f64>::zeros();
        let mut sum_mz = 0.0;
        let mut sum_my2 = 0.0;
        let mut sum_mr2 = 0.0;
        let mut sum_may0 = 0.0;
        let mut yaw_extra = 0.0;
        let mut roll_f = 0.0;
        for (mi, k) in bodies.iter() {
            sum_mz += mi * k.z;
            sum_my2 += mi * k.y * k.y;
            sum_mr2 += mi * (k.y * k.y + k.z * k.z);
            sum_may0 += mi * k.ay0;
            yaw_extra += mi * k.y * (2.0 * r * k.yd + r * v * beta);
            roll_f += mi * (k.z * k.ay0 - k.y * (k.az0 + G));
        }
        let delta = self.road_wheel_angle();
        let (ff, fr) = if mode == Mode::Vehicle {
            (
                tr.front_cornering_stiffness * (delta - beta - tr.front_axle_distance * r / v),
                tr.rear_cornering_stiffness * (-beta + tr.rear_axle_distance * r / v),
            )
        } else {
            (0.0, 0.0)
        };
        // Lateral.
        m[(0, 0)] = bd.m_total * v;
        m[(0, 2)] = -sum_mz;
        m[(0, 3)] = bd.m_p * p.yt;
        f[0] = ff + fr - tr.unsprung_mass * base - sum_may0;
        // Yaw.
        m[(1, 1)] = bd.iz + sum_my2;
        m[(1, 2)] = -tr.roll_yaw_inertia;
        f[1] = tr.front_axle_distance * ff - tr.rear_axle_distance * fr - yaw_extra;
        // Roll.
        m[(2, 0)] = -v * sum_mz;
        m[(2, 1)] = -tr.roll_yaw_inertia;
        m[(2, 2)] = tr.roll_inertia + sum_mr2;
        m[(2, 3)] = bd.m_p * (-p.z * p.yt + p.y * p.zt);
        f[2] = -tr.roll_stiffness * phi - tr.roll_damping * phid + roll_f;
        // Slosh.
        m[(3, 0)] = bd.m_p * v * p.yt;
        m[(3, 2)] = bd.m_p * (-p.z * p.yt + p.y * p.zt);
        m[(3, 3)] = bd.m_p * (p.yt * p.yt + p.zt * p.zt);
        f[3] = -bd.c_th * thd - bd.m_p * (p.yt * p.ay0 + p.zt * (p.az0 + G));

        let active = [
            mode == Mode::Vehicle,
            mode == Mode::Vehicle,
            mode != Mode::Tank,
            slosh,
        ];
        for i in 0..4 {
            if !active[i] {
                for j in 0..4 {
                    m[(i, j)] = 0.0;
                    m[(j, i)] = 0.0;
                }
                m[(i, i)] = 1.0;
                f[i] = 0.0;
            }
        }
        Built { m, f }
    }

    /// Evaluates the equations of motion at state `x` with the current inputs.
    pub fn evaluate(&self, x: &State) -> Evaluation {
        self.evaluation_with(x, self.accelerations(x))
    }

    /// The evaluation at `x` given its accelerations [beta', r', phi'', theta''] (from
    /// [`Model::accelerations`] at the same `x` and inputs): body kinematics only, no solve.
    fn evaluation_with(&self, x: &State, acc: Vector4<f64>) -> Evaluation {
        let (b, v) = self.body_kinematics(x);
        let kin = [b[0].1, b[1].1, b[2].1];
        let r = x[idx::R];
        let (betad, phidd, thdd) = (acc[0], acc[2], acc[3]);
        let mut body_acc = [(0.0, 0.0); 3];
        let mut body_pos = [(0.0, 0.0); 3];
        for (i, k) in kin.iter().enumerate() {
            body_acc[i] = (
                v * betad + k.yt * thdd - k.z * phidd + k.ay0,
                k.zt * thdd + k.y * phidd + k.az0,
            );
            body_pos[i] = (k.y, k.z);
        }
        let xdot = xdot_of(x, &acc);
        let a_y = if self.eq.config.mode == Mode::Vehicle {
            v * (betad + r)
        } else {
            self.inputs.a_y
        };
        Evaluation {
            xdot,
            acc,
            body_acc,
            body_pos,
            a_y,
        }
    }

    /// Linearised mass matrix and right-hand side of docs/model.md section 5 ("Check") at x_i = 0, for
    /// state `x` and the current inputs: M [beta', r', phi'', theta''] = f.
    pub fn linearised(&self, x: &State) -> (Matrix4<f64>, Vector4<f64>) {
        let bd = &self.eq.bodies;
        let tr = &self.eq.config.truck;
        let v = self.eq.config.speed;
        let sm = bd.m_s * bd.h_s + bd.m_f * bd.h1 + bd.m_p * (bd.bc - bd.b_p);
        let j = tr.roll_inertia
            + bd.m_s * bd.h_s * bd.h_s
            + bd.m_f * bd.h1 * bd.h1
            + bd.m_p * (bd.bc - bd.b_p).powi(2);
        let (mp, ap, bp) = (bd.m_p, bd.a_p, bd.b_p);
        let lever = bd.bc - bd.b_p;
        let m = Matrix4::new(
            bd.m_total * v,
            0.0,
            -sm,
            mp * ap,
            0.0,
            bd.iz,
            -tr.roll_yaw_inertia,
            0.0,
            -sm * v,
            -tr.roll_yaw_inertia,
            j,
            -mp * ap * lever,
            mp * ap * v,
            0.0,
            -mp * ap * lever,
            mp * ap * ap,
        );
        let (beta, r, phi, phid, th, thd) = (x[0], x[1], x[2], x[3], x[4], x[5]);
        let delta = self.road_wheel_angle();
        let ff = tr.front_cornering_stiffness * (delta - beta - tr.front_axle_distance * r / v);
        let fr = tr.rear_cornering_stiffness * (-beta + tr.rear_axle_distance * r / v);
        let f = Vector4::new(
            ff + fr - bd.m_total * v * r,
            tr.front_axle_distance * ff - tr.rear_axle_distance * fr,
            sm * v * r
                - tr.roll_damping * phid
                - (tr.roll_stiffness - G * sm) * phi
                - mp * G * ap * th,
            -mp * ap * (v * r + G * phi) - mp * G * bp * th - bd.c_th * thd,
        );
        (m, f)
    }
}

/// Solves M a = f for a general M and f with the solve the simulation runs: the LU factors of
/// `vehicle::lu_factor` (Gaussian elimination without pivoting, docs/model.md section 5,
/// "Solving M a = f") and `vehicle::lu_solve`. Not finite when a pivot is zero. (Named after the
/// solve over the known zeros of M that it replaced.)
#[inline]
pub fn solve_structured(m: &Matrix4<f64>, f: &Vector4<f64>) -> Vector4<f64> {
    let rows: [[f64; 4]; 4] = std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)]));
    Vector4::from(lu_solve(&lu_factor(rows), [f[0], f[1], f[2], f[3]]))
}
