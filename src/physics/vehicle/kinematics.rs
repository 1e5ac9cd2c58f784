//! The kinematics of one evaluation of the single unit (docs/model.md section 5, "Bodies" and
//! "Kinematics"): the sines and cosines of the roll and pendulum angles, the lateral acceleration
//! of the roll axis, and the pendulum ball's position and theta-derivatives in the tank frame and
//! rotated into the yaw frame, which the equations of motion use and the outputs read again.

use std::ops::{Add, Div, Mul, Sub};

use super::bodies::Bodies;
use super::equations::{Real, SteerFree};

/// What the outputs need from one evaluation of [`Model::accelerations`] besides the accelerations:
/// sin and cos of the roll and pendulum angles, and the lateral acceleration of the roll axis
/// without its V beta' part; and what the accelerations need besides the steer ([`SteerFree`]).
///
/// [`Model::accelerations`]: super::Model::accelerations
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(super) struct StageKinematics<T = f64> {
    pub(super) s: T,
    pub(super) c: T,
    pub(super) st: T,
    pub(super) ct: T,
    pub(super) base: T,
    /// The ball's rotated position and theta-derivative (Y, Z, Y_theta, Z_theta: [`Ball`]'s py,
    /// pz, pyt, pzt) and the known part of its lateral acceleration ([`Ball::a_y0`]), which the
    /// equations computed and the outputs need again.
    pub(super) ball: [T; 4],
    pub(super) pay0: T,
    pub(super) solve: SteerFree<T>,
}

/// The pendulum ball p: its position in the tank frame (y, z) from the roll axis and its
/// theta-derivatives, and the same rotated by phi into the yaw frame (Y, Z).
pub(super) struct Ball<T> {
    pub(super) y: T,
    pub(super) z: T,
    pub(super) yth: T,
    pub(super) zth: T,
    pub(super) py: T,
    pub(super) pz: T,
    pub(super) pyt: T,
    pub(super) pzt: T,
}

impl<T: Real> StageKinematics<T>
where
    f64: Add<T, Output = T> + Sub<T, Output = T> + Mul<T, Output = T> + Div<T, Output = T>,
{
    /// The kinematics of the angles' sines and cosines and the roll axis's lateral acceleration;
    /// the ball's part and the solve are filled in by [`Equations::assemble`].
    ///
    /// [`Equations::assemble`]: super::equations::Equations::assemble
    #[inline(always)]
    pub(super) fn at(s: T, c: T, st: T, ct: T, base: T) -> Self {
        let zero = T::cst(0.0);
        Self {
            s,
            c,
            st,
            ct,
            base,
            ball: [zero; 4],
            pay0: zero,
            solve: SteerFree::default(),
        }
    }

    /// Keeps the ball's part: its rotated kinematics `b` (of [`StageKinematics::ball`]) and the
    /// known part of its lateral acceleration at the rates `phid`, `thd` and w2 = phid^2 + r^2,
    /// which it returns.
    #[inline(always)]
    pub(super) fn keep_ball(&mut self, b: &Ball<T>, bd: &Bodies, phid: T, thd: T, w2: T) -> T {
        let pay0 = b.a_y0(self, bd.bc, phid, thd, w2);
        (self.ball, self.pay0) = ([b.py, b.pz, b.pyt, b.pzt], pay0);
        pay0
    }

    /// With the ball's part kept at the rates `phid`, `thd` and `r`, as [`Equations::assemble`]
    /// keeps it (for the tests that build kinematics from chosen values).
    #[cfg(test)]
    pub(super) fn with_ball(mut self, bd: &Bodies, phid: T, thd: T, r: T) -> Self {
        let b = self.ball(bd);
        self.keep_ball(&b, bd, phid, thd, phid * phid + r * r);
        self
    }

    #[inline(always)]
    pub(super) fn ball(&self, bd: &Bodies) -> Ball<T> {
        let (s, c) = (self.s, self.c);
        let (y, z) = (bd.a_p * self.st, bd.bc - bd.b_p * self.ct);
        let (yth, zth) = (bd.a_p * self.ct, bd.b_p * self.st);
        Ball {
            y,
            z,
            yth,
            zth,
            py: y * c - z * s,
            pz: y * s + z * c,
            pyt: yth * c - zth * s,
            pzt: yth * s + zth * c,
        }
    }
}

impl<T: Real> Ball<T>
where
    f64: Add<T, Output = T> + Sub<T, Output = T> + Mul<T, Output = T> + Div<T, Output = T>,
{
    /// The known part of the ball's lateral acceleration (all but the unknown second
    /// derivatives), with w2 = phi'^2 + r^2; its rotated second theta-derivative is -(Y + B sin phi).
    #[inline(always)]
    fn a_y0(&self, k: &StageKinematics<T>, bc: f64, phid: T, thd: T, w2: T) -> T {
        k.base - (self.py + bc * k.s) * (thd * thd) - 2.0 * self.pzt * thd * phid - self.py * w2
    }
}
