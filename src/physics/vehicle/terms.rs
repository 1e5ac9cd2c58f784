//! The outputs of the single unit that need an evaluation (docs/model.md section 5, "Outputs"):
//! the bodies' accelerations and positions, the liquid's forces on the tank and its moment about
//! the tank's lowest point, the lateral acceleration, and the load-transfer ratio from the roll
//! moment balance of the whole vehicle, written over any [`Real`] so that their derivatives are
//! exact ([`DIFFERENTIABLE_OUTPUTS`]).

use nalgebra::Vector4;
use std::ops::{Add, Div, Mul, Sub};

use super::equations::{fmul, Real};
use super::kinematics::StageKinematics;
#[cfg(test)]
use super::state::xdot_of;
use super::state::{idx, State};
use super::unit::Unit;
use super::{Inputs, Model};
use crate::params::Mode;
use crate::G;

/// The outputs with a derivative: slosh_force, slosh_force_vertical, slosh_moment,
/// lateral_acceleration, load_transfer_ratio.
pub const DIFFERENTIABLE_OUTPUTS: [&str; 5] = [
    "slosh_force",
    "slosh_force_vertical",
    "slosh_moment",
    "lateral_acceleration",
    "load_transfer_ratio",
];

/// Everything one evaluation yields: the state derivative and what the outputs need.
#[derive(Debug, Clone, Copy)]
pub struct Evaluation {
    /// dx/dt.
    pub xdot: State,
    /// [beta', r', phi'', theta''].
    pub acc: Vector4<f64>,
    /// Lateral and vertical accelerations (a_Y, a_Z) of the bodies s, f, p [m/s^2].
    pub body_acc: [(f64, f64); 3],
    /// Positions (Y, Z) of the bodies s, f, p in the yaw frame from the roll axis [m].
    pub body_pos: [(f64, f64); 3],
    /// Lateral acceleration of the reference point [m/s^2].
    pub a_y: f64,
}

/// What the outputs need of one evaluation (generic: values or dual numbers): accelerations,
/// body accelerations and positions (s, f, p), lateral acceleration.
struct StageTerms<T> {
    acc: [T; 4],
    body_acc: [(T, T); 3],
    body_pos: [(T, T); 3],
    a_y: T,
}

impl Model {
    /// The accelerations and positions of the bodies s, f, p and the lateral acceleration, from the
    /// accelerations and kinematics of one evaluation at the current state (what
    /// [`Model::evaluate`] gives from the general body kinematics, to rounding).
    #[cfg(test)]
    fn stage_evaluation(&self, acc: &Vector4<f64>, k: &StageKinematics) -> Evaluation {
        let mut x = [0.0; 6];
        x.copy_from_slice(self.x.as_slice());
        let t = self
            .eq
            .stage_terms(&x, &[acc[0], acc[1], acc[2], acc[3]], k, self.inputs.a_y);
        Evaluation {
            xdot: xdot_of(&self.x, acc),
            acc: *acc,
            body_acc: t.body_acc,
            body_pos: t.body_pos,
            a_y: t.a_y,
        }
    }
}

impl Unit {
    /// [`DIFFERENTIABLE_OUTPUTS`] at state `x` with `inputs`, from its first stage `k_first` (and
    /// that stage's kinematics `kin`) when known, else from a fresh evaluation. (Out of line, as
    /// a step's end calls it: inlined there it costs the 1 ms step 28 instructions more.)
    #[inline(never)]
    pub(super) fn terms_at(
        &self,
        x: &State,
        k_first: Option<&State>,
        kin: &StageKinematics,
        inputs: &Inputs,
    ) -> [f64; 5] {
        match k_first {
            Some(k) => self.terms_from(x, k, kin, inputs.a_y),
            None => {
                let xa = [x[0], x[1], x[2], x[3], x[4], x[5]];
                let (acc, kin) = self.accelerations_and_kinematics(x, inputs);
                self.output_terms(&xa, &[acc[0], acc[1], acc[2], acc[3]], &kin, inputs.a_y)
            }
        }
    }

    /// [`DIFFERENTIABLE_OUTPUTS`] at state `x` from its first stage `k` = f(x) and that stage's
    /// kinematics `kin`: after a step (or `prime`) the integrator's last stage is f(time, x) with
    /// these inputs, and its accelerations and kinematics are exactly what a fresh evaluation
    /// would compute (used where they are, without a copy).
    #[inline(always)]
    pub(super) fn terms_from(
        &self,
        x: &State,
        k: &State,
        kin: &StageKinematics,
        a_y: f64,
    ) -> [f64; 5] {
        let xa = [x[0], x[1], x[2], x[3], x[4], x[5]];
        self.output_terms(&xa, &[k[0], k[1], k[3], k[5]], kin, a_y)
    }

    /// [`Model::stage_evaluation`] at state `x` over any [`Real`].
    #[inline(always)]
    fn stage_terms<T: Real>(
        &self,
        x: &[T; 6],
        acc: &[T; 4],
        k: &StageKinematics<T>,
        a_y_in: T,
    ) -> StageTerms<T>
    where
        f64: Add<T, Output = T> + Sub<T, Output = T> + Mul<T, Output = T> + Div<T, Output = T>,
    {
        let bd = &self.bodies;
        let v = if self.config.mode == Mode::Vehicle {
            self.config.speed
        } else {
            0.0
        };
        let (r, phid) = (x[idx::R], x[idx::PHI_DOT]);
        let (betad, phidd, thdd) = (acc[0], acc[2], acc[3]);
        let w2 = phid * phid + r * r;
        // s and f sit on the tank axis: rotated (0, h), no theta dependence.
        let axis = |h: f64| {
            let (y, z) = (-h * k.s, h * k.c);
            (
                (
                    v * betad - z * phidd + k.base - y * w2,
                    y * phidd - z * phid * phid,
                ),
                (y, z),
            )
        };
        let (acc_s, pos_s) = axis(bd.h_s);
        let (acc_f, pos_f) = axis(bd.h1);
        // The ball's kinematics as the evaluation computed them.
        let ([py, pz, pyt, pzt], pay0) = (k.ball, k.pay0);
        let (phid2, thd) = (phid * phid, x[idx::THETA_DOT]);
        let thd2 = thd * thd;
        let paz0 = (bd.bc * k.c - pz) * thd2 + 2.0 * pyt * thd * phid - pz * phid2;
        let acc_p = (
            v * betad + pyt * thdd - pz * phidd + pay0,
            pzt * thdd + py * phidd + paz0,
        );
        let a_y = if self.config.mode == Mode::Vehicle {
            v * (betad + r)
        } else {
            a_y_in
        };
        StageTerms {
            acc: *acc,
            body_acc: [acc_s, acc_f, acc_p],
            body_pos: [pos_s, pos_f, (py, pz)],
            a_y,
        }
    }

    /// [`DIFFERENTIABLE_OUTPUTS`] at state `x` from the accelerations and kinematics of one
    /// evaluation there, over any [`Real`]: the liquid's forces on the tank and its moment about the
    /// tank's lowest point, the lateral acceleration, and the LTR from the roll moment balance of
    /// the whole vehicle about the ground (docs/model.md section 5).
    #[inline(always)]
    pub(super) fn output_terms<T: Real>(
        &self,
        x: &[T; 6],
        acc: &[T; 4],
        kin: &StageKinematics<T>,
        a_y_in: T,
    ) -> [T; 5]
    where
        f64: Add<T, Output = T> + Sub<T, Output = T> + Mul<T, Output = T> + Div<T, Output = T>,
    {
        let ev = self.stage_terms(x, acc, kin, a_y_in);
        let (s, c) = (kin.s, kin.c);
        let bd = &self.bodies;
        let tr = &self.config.truck;
        let masses = [bd.m_s, bd.m_f, bd.m_p];
        let (y_bot, z_bot) = (-bd.h_s * s, bd.h_s * c);
        let zero = T::cst(0.0);
        let (mut fy, mut fz, mut mom) = (zero, zero, zero);
        for i in 1..3 {
            let fyi = -masses[i] * ev.body_acc[i].0;
            let fzi = -masses[i] * (ev.body_acc[i].1 + G);
            fy = fy + fyi;
            fz = fz + fzi;
            mom = mom + ((ev.body_pos[i].0 - y_bot) * fzi - (ev.body_pos[i].1 - z_bot) * fyi);
        }
        let mut dfz = fmul(tr.unsprung_mass, tr.unsprung_cg_height) * ev.a_y
            - (tr.roll_inertia * ev.acc[2] - tr.roll_yaw_inertia * ev.acc[1]);
        for i in 0..3 {
            let (ay, az) = ev.body_acc[i];
            let (yy, zz) = ev.body_pos[i];
            dfz = dfz + masses[i] * ((tr.roll_axis_height + zz) * ay - yy * (G + az));
        }
        let ltr = bd.two_over_track * dfz / self.vertical_load(&ev.body_acc);
        [fy, fz, mom, ev.a_y, ltr]
    }

    /// The sum of the vertical wheel loads, the LTR's denominator in [`Unit::output_terms`]:
    /// m_u G + sum over s, f, p of m_i (G + a_Z,i), from the bodies' accelerations (a_Y, a_Z).
    #[inline(always)]
    fn vertical_load<T: Real>(&self, body_acc: &[(T, T); 3]) -> T
    where
        f64: Add<T, Output = T> + Sub<T, Output = T> + Mul<T, Output = T> + Div<T, Output = T>,
    {
        let bd = &self.bodies;
        let masses = [bd.m_s, bd.m_f, bd.m_p];
        let mut sum_fz = T::cst(fmul(self.config.truck.unsprung_mass, G));
        for i in 0..3 {
            sum_fz = sum_fz + masses[i] * (G + body_acc[i].1);
        }
        sum_fz
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::ModelConfig;
    use crate::vehicle::ModelState;

    /// The outputs' body accelerations and positions, built from the kinematics of the lean
    /// evaluation, equal those of the general body kinematics of [`Model::evaluate`].
    #[test]
    fn stage_evaluation_equals_general_kinematics() {
        let mut bits = crate::physics::xorshift(12345);
        let mut rnd = move || (bits() % 2_000_001) as f64 / 1_000_000.0 - 1.0;
        for mode in Mode::ALL {
            for fill in [0.0, 0.3, 0.7, 1.0] {
                let cfg = ModelConfig {
                    mode,
                    ..ModelConfig::default()
                };
                let mut m = Model::with_inputs(
                    cfg,
                    Inputs {
                        steer: 0.05,
                        a_y: 2.0,
                        fill,
                    },
                )
                .unwrap();
                for _ in 0..200 {
                    let x: [f64; 6] =
                        std::array::from_fn(|i| rnd() * if i == 4 { 3.0 } else { 0.5 });
                    let s = ModelState {
                        time: 0.0,
                        x,
                        h_next: 0.0,
                        inputs: m.inputs(),
                    };
                    m.set_state(&s).unwrap();
                    let x = *m.state();
                    let general = m.evaluate(&x);
                    let (acc, kin) = m.accelerations_and_kinematics(&x);
                    let lean = m.stage_evaluation(&acc, &kin);
                    assert_eq!(lean.acc, general.acc);
                    assert_eq!(lean.xdot, general.xdot);
                    assert_eq!(lean.a_y, general.a_y);
                    for i in 0..3 {
                        let (a, b) = (lean.body_acc[i], general.body_acc[i]);
                        let scale = 1.0 + b.0.abs().max(b.1.abs());
                        assert!(
                            (a.0 - b.0).abs() <= 1e-13 * scale
                                && (a.1 - b.1).abs() <= 1e-13 * scale,
                            "{mode:?} {i}: {a:?} {b:?}"
                        );
                        let (p, q) = (lean.body_pos[i], general.body_pos[i]);
                        assert!(
                            (p.0 - q.0).abs() <= 1e-15 && (p.1 - q.1).abs() <= 1e-15,
                            "{mode:?} {i}: {p:?} {q:?}"
                        );
                    }
                }
            }
        }
    }

    /// Where the vertical wheel loads sum to zero the LTR is not finite, though every other
    /// quantity is small: what the model's finite-output check (every change computes the terms
    /// and refuses a non-finite one) must catch without any bound.
    #[test]
    fn ltr_is_not_finite_where_the_vertical_loads_vanish() {
        let mut cfg = ModelConfig::default();
        (cfg.truck.unsprung_mass, cfg.truck.sprung_cg_height) = (0.0, 1.0);
        let m = Model::with_inputs(
            cfg,
            Inputs {
                fill: 0.0,
                ..Inputs::default()
            },
        )
        .unwrap();
        let (bd, phi) = (&m.eq.bodies, std::f64::consts::FRAC_PI_2);
        assert_eq!((bd.m_f, bd.m_p, bd.h_s), (0.0, 0.0, 1.0));
        let (s, c) = phi.sin_cos();
        assert_eq!(s, 1.0);
        let kin = StageKinematics::at(s, c, 0.0, 1.0, 0.0).with_ball(bd, 0.0, 0.0, 0.0);
        // Roll acceleration G about the roll axis at a roll of 90 degrees: the sprung mass falls
        // freely (a_Z = -G), and it is the only mass on the wheels.
        let acc = [0.0, 0.0, G, 0.0];
        let terms =
            m.eq.output_terms(&[0.0, 0.0, phi, 0.0, 0.0, 0.0], &acc, &kin, 0.0);
        assert!(!terms[4].is_finite(), "{terms:?}");
        let bad = Model::new(ModelConfig::default()).unwrap();
        let before = bad.snapshot();
        let err = bad
            .eq
            .check_outputs(&State::zeros(), &terms, 0.0)
            .unwrap_err();
        assert!(err.to_string().contains("load_transfer_ratio"), "{err}");
        assert_eq!(bad.snapshot(), before);
        // The same with a small roll acceleration is finite.
        let acc = [0.0, 0.0, 0.5 * G, 0.0];
        let terms =
            m.eq.output_terms(&[0.0, 0.0, phi, 0.0, 0.0, 0.0], &acc, &kin, 0.0);
        assert!(terms.iter().all(|t| t.is_finite()), "{terms:?}");
    }
}
