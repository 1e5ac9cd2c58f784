//! The derivatives of the single unit (docs/model.md section 5): exact directional derivatives of
//! dx/dt and of the outputs that have one, by forward-mode dual numbers through the code the
//! simulation runs, and their derivatives by the fill, by finite differences.

use nalgebra::Vector4;

use super::state::{idx, xdot_of, State};
use super::{Inputs, Model};
use crate::dual::Dual;
use crate::Error;

impl Model {
    /// Exact directional derivatives at state `x` (restricted to the mode) with the current inputs,
    /// along the tangent (`dx`, `d_steer`, `d_a_y`): of dx/dt and of [`DIFFERENTIABLE_OUTPUTS`].
    /// Forward-mode automatic differentiation ([`Dual`]) of the code that [`Model::rhs`] and the
    /// outputs run; the states a mode does not have get tangent 0, as they are zero for it.
    ///
    /// [`DIFFERENTIABLE_OUTPUTS`]: super::DIFFERENTIABLE_OUTPUTS
    pub fn directional_derivative(
        &self,
        x: &State,
        dx: &State,
        d_steer: f64,
        d_a_y: f64,
    ) -> (State, [f64; 5]) {
        let (mut xr, mut dr) = (*x, *dx);
        self.restrict(&mut xr);
        self.restrict(&mut dr);
        let xd: [Dual; 6] = std::array::from_fn(|i| Dual::new(xr[i], dr[i]));
        let a_y = Dual::new(self.inputs.a_y, d_a_y);
        let eq = self.motion();
        let delta = eq.road_wheel_angle(Dual::new(self.inputs.steer, d_steer));
        let (acc, kin) = eq.accelerations_of(xd, delta, a_y);
        let o = self.eq.output_terms(&xd, &acc, &kin, a_y);
        let xdot = [
            acc[0],
            acc[1],
            xd[idx::PHI_DOT],
            acc[2],
            xd[idx::THETA_DOT],
            acc[3],
        ];
        (State::from(xdot.map(|v| v.d)), o.map(|v| v.d))
    }

    /// d/d fill of dx/dt, of [`DIFFERENTIABLE_OUTPUTS`] and of the slosh frequency [Hz] at state
    /// `x`: the fill enters through
    /// the pendulum parameters (tank geometry, eq (39) or the modal table), so this one is a
    /// fourth-order central difference with step 1e-3 (second order, one-sided, within 2e-3 of an
    /// empty or full tank), not automatic differentiation.
    ///
    /// [`DIFFERENTIABLE_OUTPUTS`]: super::DIFFERENTIABLE_OUTPUTS
    pub fn fill_sensitivity(&self, x: &State) -> Result<(State, [f64; 5], f64), Error> {
        let eval = |fill: f64| -> Result<(State, [f64; 5], f64), Error> {
            let mut m = self.clone();
            m.set_inputs(Inputs {
                fill,
                ..self.inputs
            })?;
            let mut xr = *x;
            m.restrict(&mut xr);
            let xa = [xr[0], xr[1], xr[2], xr[3], xr[4], xr[5]];
            let eq = m.motion();
            let delta = eq.road_wheel_angle(m.inputs.steer);
            let (acc, kin) = eq.accelerations_of(xa, delta, m.inputs.a_y);
            let o = m.eq.output_terms(&xa, &acc, &kin, m.inputs.a_y);
            Ok((
                xdot_of(&xr, &Vector4::new(acc[0], acc[1], acc[2], acc[3])),
                o,
                m.eq.pendulum.frequency_hz(),
            ))
        };
        let f = self.inputs.fill;
        let h = 1e-3;
        let comb = |w: &[(f64, f64)], scale: f64| -> Result<(State, [f64; 5], f64), Error> {
            let (mut d, mut o, mut fr) = (State::zeros(), [0.0; 5], 0.0);
            for (df, wk) in w {
                let (dk, ok, fk) = eval(f + df * h)?;
                d += dk * *wk;
                for (a, b) in o.iter_mut().zip(ok) {
                    *a += wk * b;
                }
                fr += wk * fk;
            }
            Ok((d / scale, o.map(|v| v / scale), fr / scale))
        };
        if f - 2.0 * h >= 0.0 && f + 2.0 * h <= 1.0 {
            comb(
                &[(-2.0, 1.0), (-1.0, -8.0), (1.0, 8.0), (2.0, -1.0)],
                12.0 * h,
            )
        } else if f + 2.0 * h <= 1.0 {
            comb(&[(0.0, -3.0), (1.0, 4.0), (2.0, -1.0)], 2.0 * h)
        } else {
            comb(&[(0.0, 3.0), (-1.0, -4.0), (-2.0, 1.0)], 2.0 * h)
        }
    }
}
