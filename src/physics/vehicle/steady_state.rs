//! The closed-form steady state of the single unit's linearised equations (docs/model.md section
//! 5, "Linearised check"): the steady turn at the current steer.

use super::Model;
use crate::G;

impl Model {
    /// Closed-form steady state of the linearised vehicle equations at the current steer:
    /// (beta, r, phi, theta).
    pub fn linear_steady_state(&self) -> [f64; 4] {
        let bd = &self.eq.bodies;
        let tr = &self.eq.config.truck;
        let v = self.eq.config.speed;
        let (lf, lr) = (tr.front_axle_distance, tr.rear_axle_distance);
        let (cf, cr) = (tr.front_cornering_stiffness, tr.rear_cornering_stiffness);
        let delta = self.road_wheel_angle();
        // Lateral and yaw balance: F_f + F_r = m V r, l_f F_f = l_r F_r.
        let l = lf + lr;
        let k_us = bd.m_total / l * (lr / cf - lf / cr);
        let r = v * delta / (l + k_us * v * v);
        let f_f = bd.m_total * v * r * lr / l;
        let beta = delta - lf * r / v - f_f / cf;
        let sm = bd.m_s * bd.h_s + bd.m_f * bd.h1 + bd.m_p * (bd.bc - bd.b_p);
        let ay = v * r;
        let (mp, ap, bp) = (bd.m_p, bd.a_p, bd.b_p);
        let (phi, theta) = if mp > 0.0 {
            let phi = (sm * ay + mp * ap * ap * ay / bp)
                / (tr.roll_stiffness - G * sm - mp * G * ap * ap / bp);
            (phi, -ap * (ay + G * phi) / (G * bp))
        } else {
            (sm * ay / (tr.roll_stiffness - G * sm), 0.0)
        };
        [beta, r, phi, theta]
    }
}
