//! The equations of motion of the single unit (docs/model.md section 5, "Tyres" and "Equations of
//! motion"; the appendix, "Solving M a = f"): M [beta', r', phi'', theta''] = f + delta b assembled
//! as plain arrays over any [`Real`] (values, or dual numbers for exact derivatives), and solved
//! through the factors of M ([`lu_factor`], [`lu_solve`]), which are the steer-free part of an
//! evaluation.

use std::ops::{Add, Div, Mul, Sub};

use super::bodies::Bodies;
use super::kinematics::StageKinematics;
use super::lu::{lu_factor, lu_solve, Factors};
use crate::dual::{Dual, Scalar};
use crate::params::{Mode, ModelConfig};
use crate::pendulum::PendulumParams;
use crate::G;

/// The scalars the equations of motion are written over (`f64`, [`Dual`]): a [`Scalar`] that
/// `f64` constants also combine with from the left.
pub trait Real: Scalar + Default
where
    f64: Add<Self, Output = Self>
        + Sub<Self, Output = Self>
        + Mul<Self, Output = Self>
        + Div<Self, Output = Self>,
{
}
impl Real for f64 {}
impl Real for Dual {}

/// The part of one evaluation that does not depend on the steer. The steer enters the equations
/// linearly, through the front tyre force only: M a = f + delta b with b = df/d delta.
/// [`Equations::assemble`] factors M ([`lu_factor`]); [`Equations::finish`] solves with the
/// factors for any steer ([`lu_solve`]: no trigonometry, no division).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(super) struct SteerFree<T = f64> {
    /// The LU factors of M ([`lu_factor`]).
    lu: Factors<T>,
    /// The right-hand side at road-wheel angle 0, and its derivative by the road-wheel angle.
    f: [T; 4],
    b: [T; 4],
}

/// The equations of motion of a [`Model`] (its configuration, bodies and pendulum), borrowed apart
/// from its state and kept kinematics, so that a step can write its last stage's kinematics into
/// the model while the equations are borrowed.
#[derive(Clone, Copy)]
pub(super) struct Equations<'a> {
    pub(super) config: &'a ModelConfig,
    pub(super) bodies: &'a Bodies,
    pub(super) pendulum: &'a PendulumParams,
}

impl Equations<'_> {
    /// The road-wheel angle delta = steer / steering_ratio [rad] of the steer input `steer` [rad]
    /// (what [`Equations::finish`] takes: a caller that holds the steer over several evaluations
    /// divides once).
    #[inline(always)]
    pub(super) fn road_wheel_angle<T: Real>(&self, steer: T) -> T
    where
        f64: Add<T, Output = T> + Sub<T, Output = T> + Mul<T, Output = T> + Div<T, Output = T>,
    {
        steer / self.config.steering_ratio
    }

    /// [`Model::accelerations_and_kinematics`] over any [`Real`], with the road-wheel angle
    /// `delta` ([`Equations::road_wheel_angle`]) and the input a_y given (the fill enters through
    /// the bodies): `f64` for simulation, [`Dual`] for directional derivatives of the same code.
    /// [`Equations::assemble`], then [`Equations::finish`].
    ///
    /// [`Model::accelerations_and_kinematics`]: super::Model::accelerations_and_kinematics
    #[inline(always)]
    pub(super) fn accelerations_of<T: Real>(
        &self,
        x: [T; 6],
        delta: T,
        a_y: T,
    ) -> ([T; 4], StageKinematics<T>)
    where
        f64: Add<T, Output = T> + Sub<T, Output = T> + Mul<T, Output = T> + Div<T, Output = T>,
    {
        let kin = self.assemble(x, a_y);
        (self.finish(&kin.solve, delta), kin)
    }

    /// Everything of one evaluation at `x` that does not depend on the steer: the kinematics and
    /// the equations of [`Equations::system`], with M's LU factors ([`lu_factor`]).
    #[inline(always)]
    fn assemble<T: Real>(&self, x: [T; 6], a_y: T) -> StageKinematics<T>
    where
        f64: Add<T, Output = T> + Sub<T, Output = T> + Mul<T, Output = T> + Div<T, Output = T>,
    {
        let (mut kin, m, f, b) = self.system(x, a_y);
        kin.solve = SteerFree {
            lu: lu_factor(m),
            f,
            b,
        };
        kin
    }

    /// The equations of motion at `x` as [`Model::equations`] writes them, M [beta', r', phi'',
    /// theta''] = f + delta b: the full 4x4 M, the right-hand side f at road-wheel angle 0 and
    /// b = df/d delta (the steer enters through the front tyre force only), with the closed-form
    /// sums over the two bodies that do not slosh; and the kinematics the outputs need (the
    /// solve not yet filled in). A new term of the equations is one entry here.
    ///
    /// [`Model::equations`]: super::Model::equations
    #[inline(always)]
    #[allow(clippy::type_complexity)]
    pub(super) fn system<T: Real>(
        &self,
        x: [T; 6],
        a_y: T,
    ) -> (StageKinematics<T>, [[T; 4]; 4], [T; 4], [T; 4])
    where
        f64: Add<T, Output = T> + Sub<T, Output = T> + Mul<T, Output = T> + Div<T, Output = T>,
    {
        let bd = &self.bodies;
        let cfg = &self.config;
        let tr = &cfg.truck;
        let vehicle = cfg.mode == Mode::Vehicle;
        let v = if vehicle { cfg.speed } else { 0.0 };
        let (beta, r, phi, phid, th, thd) = (x[0], x[1], x[2], x[3], x[4], x[5]);
        let ((s, c), (st, ct)) = T::sin_cos_pair(phi, th);
        let base = if vehicle { r * v } else { a_y };
        let mut kin = StageKinematics::at(s, c, st, ct, base);
        let ball = kin.ball(bd);
        let (y, z, yth, zth) = (ball.y, ball.z, ball.yth, ball.zth);
        let (py, pz, pyt) = (ball.py, ball.pz, ball.pyt);
        let (phid2, thd2, r2) = (phid * phid, thd * thd, r * r);
        let w2 = phid2 + r2;
        // Rotation-invariant products of the ball's tank-frame kinematics: p . p_theta and
        // p x p_theta.
        let q = y * yth + z * zth;
        let cross = y * zth - z * yth;
        let pay0 = kin.keep_ball(&ball, bd, phid, thd, w2);
        let mp = bd.m_p;
        // Sums over the bodies; s and f sit on the tank axis (y = 0, no theta dependence).
        let (mh, mh2) = (bd.mh_sf, bd.mh2_sf);
        let sum_mz = mh * c + mp * pz;
        let sum_my2 = mh2 * s * s + mp * py * py;
        let sum_mr2 = mh2 + mp * (y * y + z * z);
        let sum_may0 = bd.m_sf * base + mh * s * w2 + mp * pay0;
        let pyd = pyt * thd - pz * phid;
        let yaw_extra = r * (2.0 * phid * mh2 * s * c - v * beta * mh * s)
            + mp * py * r * (2.0 * pyd + v * beta);
        // pz a_Y0 - py (a_Z0 + G) of the ball, and p_theta . (a_0 + G) in closed form.
        let p_moment = base * pz - thd2 * y * bd.bc - 2.0 * thd * phid * q - r2 * py * pz - py * G;
        let p_slosh =
            base * pyt + thd2 * (bd.bc * zth - q) - phid2 * q - r2 * py * pyt + ball.pzt * G;
        let roll_f = mh * (c * base + s * G) + mh2 * s * c * r2 + mp * p_moment;
        // The tyre forces at road-wheel angle 0: F_f = C_f (delta - beta - l_f r / V) is
        // ff + C_f delta, and F_r = C_r (-beta + l_r r / V) (their rows are identity rows outside
        // vehicle mode, where 1 / V is kept as 0).
        let (lf, lr, c_f) = (
            tr.front_axle_distance,
            tr.rear_axle_distance,
            tr.front_cornering_stiffness,
        );
        let r_v = r * bd.inv_speed;
        let ff = c_f * (-beta - lf * r_v);
        let fr = tr.rear_cornering_stiffness * (-beta + lr * r_v);
        let (zero, one) = (T::cst(0.0), T::cst(1.0));
        let ixz = T::cst(-tr.roll_yaw_inertia);
        // M [beta', r', phi'', theta''] = f + delta b. Rows: lateral, yaw, roll, slosh; each
        // entry written once (zeros as zeros). (The products of parameters: kept in `Bodies`.)
        let mut m = [
            [T::cst(bd.m_total_v), zero, -sum_mz, mp * pyt],
            [zero, bd.iz + sum_my2, ixz, zero],
            [-v * sum_mz, ixz, tr.roll_inertia + sum_mr2, mp * cross],
            [
                bd.m_p_v * pyt,
                zero,
                mp * cross,
                mp * (yth * yth + zth * zth),
            ],
        ];
        let mut f = [
            ff + fr - tr.unsprung_mass * base - sum_may0,
            lf * ff - lr * fr - yaw_extra,
            -tr.roll_stiffness * phi - tr.roll_damping * phid + roll_f,
            -bd.c_th * thd - mp * p_slosh,
        ];
        let mut b = [T::cst(c_f), T::cst(fmul(lf, c_f)), zero, zero];
        // Accelerations a mode (or a missing slosh DOF) does not have: identity rows and columns
        // with zero right-hand sides.
        let active = [
            vehicle,
            vehicle,
            cfg.mode != Mode::Tank,
            self.pendulum.has_slosh(),
        ];
        for i in 0..4 {
            if !active[i] {
                for j in 0..4 {
                    (m[i][j], m[j][i]) = (zero, zero);
                }
                (m[i][i], f[i], b[i]) = (one, zero, zero);
            }
        }
        (kin, m, f, b)
    }

    /// The accelerations [beta', r', phi'', theta''] from the steer-free part `a` of an evaluation
    /// and the road-wheel angle `delta` [rad] ([`Equations::road_wheel_angle`]): M's factors solved
    /// with f + delta b. The same operations whether `a` was assembled just now or kept from the
    /// last stage of a step, so a steer change at a kept state needs no new evaluation and gives
    /// the same bits as one.
    #[inline(always)]
    pub(super) fn finish<T: Real>(&self, a: &SteerFree<T>, delta: T) -> [T; 4]
    where
        f64: Add<T, Output = T> + Sub<T, Output = T> + Mul<T, Output = T> + Div<T, Output = T>,
    {
        lu_solve(&a.lu, std::array::from_fn(|i| a.f[i] + delta * a.b[i]))
    }
}

/// a b of two `f64` in the generic code (where the bound `f64: Mul<T>` would otherwise shadow
/// `f64: Mul<f64>` in type inference).
#[inline(always)]
pub(super) fn fmul(a: f64, b: f64) -> f64 {
    a * b
}
