//! fmi2GetDirectionalDerivative and fmi3GetDirectionalDerivative, for both interfaces: partial derivatives of the state
//! derivatives and the Real outputs with respect to the continuous states and the inputs, at the
//! current states and inputs. The single unit: exact for the states, steer and a_y (forward-mode
//! automatic differentiation of the core's right-hand side and outputs,
//! `Model::directional_derivative`, docs/model.md section 5); the fill enters through the pendulum
//! parameters (docs/model.md section 4) and is differentiated by a fourth-order central difference
//! (`Model::fill_sensitivity`). The tractor-semitrailer (docs/model.md section 8.3) and the single
//! unit's wheel-lift model (`tyres = magic_formula`, docs/model.md section 11; its equations, with
//! the Newton iteration that makes the tyre forces and loads agree, are not generic over the dual
//! type): a fourth-order central difference along the seed of the core's right-hand side and
//! outputs (`Plant::me_evaluate`), one-sided second order where a fill would leave [0, 1].

use super::instance::{Core, Face, Status};
use super::plant::{VehicleKind, N_OUTPUTS};
use super::structure::{state_of, N_STATES, N_UNIT_STATES};
use super::variables::{variable, Causality, Slot, Type, Variable};
use crate::vehicle::{State, DIFFERENTIABLE_OUTPUTS};

/// The tangent of the knowns: states, steer, a_y, fill, fill_1..fill_4.
#[derive(Default)]
struct Seed {
    /// The continuous states of `super::structure::STATE_NAMES`.
    dx: [f64; N_STATES],
    steer: f64,
    a_y: f64,
    fill: f64,
    fills: [f64; 4],
}

/// Step of the difference quotients (the tractor-semitrailer, the wheel-lift model) along a seed
/// of unit size (states of order 0.01, accelerations smooth: truncation e^4 and rounding
/// 1e-16 / e balance near 1e-4 with errors of order 1e-12 of the values; the wheel-lift model's
/// Newton iteration on the Magic Formula forces stops within 1e-12 of the weight, which the
/// quotient turns into 1e-8 of the values).
const DIFFERENCE_STEP: f64 = 1e-4;

/// The names of the arguments of the face's function, for messages.
pub struct DirectionalArgs<'a> {
    pub fname: &'a str,
    /// "vUnknown_ref" (FMI 2.0), "unknowns" (FMI 3.0).
    pub unknowns: &'a str,
    /// "vKnown_ref" (FMI 2.0), "knowns" (FMI 3.0).
    pub knowns: &'a str,
}

impl<Fc: Face> Core<Fc> {
    /// dvUnknown = J dvKnown for the unknowns `unknowns` (state derivatives, Real outputs) and the
    /// knowns `knowns` (continuous states, inputs).
    pub fn directional_derivative(
        &mut self,
        names: &DirectionalArgs,
        unknowns: &[u32],
        knowns: &[u32],
        dv_known: &[f64],
        out: &mut [f64],
    ) -> Status {
        if self.element.is_some() {
            return self.load_directional(names, unknowns, knowns, dv_known, out);
        }
        let (fname, kn, un) = (names.fname, names.knowns, names.unknowns);
        if let Err(s) = self.me_sync(fname) {
            return s;
        }
        let mut seed = Seed::default();
        for (i, (r, d)) in knowns.iter().zip(dv_known).enumerate() {
            let v = variable(*r);
            let what = match v {
                Some(v) if state_of(v).is_some() => &mut seed.dx[state_of(v).unwrap_or(0)],
                Some(Variable { causality: Causality::Input, name, .. }) => match *name {
                    "steer" => &mut seed.steer,
                    "a_y" => &mut seed.a_y,
                    "fill" => &mut seed.fill,
                    "fill_1" => &mut seed.fills[0],
                    "fill_2" => &mut seed.fills[1],
                    "fill_3" => &mut seed.fills[2],
                    "fill_4" => &mut seed.fills[3],
                    _ => return self.error(format_args!("{fname}: {kn}[{i}] = {r} ({name}) has no derivative here")),
                },
                _ => {
                    return self.error(format_args!(
                        "{fname}: {kn}[{i}] = {r} ({}) is invalid: must be a continuous state or an input",
                        v.map_or("unknown variable", |v| v.name)
                    ))
                }
            };
            *what += d;
        }
        for (i, r) in unknowns.iter().enumerate() {
            match variable(*r) {
                Some(v @ Variable { ty: Type::Real, slot: Slot::Derivative(_) | Slot::Output(_), .. }) => {
                    let _ = v;
                }
                v => {
                    return self.error(format_args!(
                        "{fname}: {un}[{i}] = {r} ({}) is invalid: must be a state derivative or a Real output",
                        v.map_or("unknown variable", |v| v.name)
                    ))
                }
            }
        }
        if self.model.vehicle() == VehicleKind::TractorSemitrailer
            || self.model.lift_model().is_some()
        {
            return self.difference_directional(fname, &seed, unknowns, out);
        }
        // The single unit: its six states and the inputs it reads (fill_1..fill_4: columns 0).
        let x = State::from_column_slice(&self.model.me_state()[..N_UNIT_STATES]);
        let dx6 = State::from_column_slice(&seed.dx[..N_UNIT_STATES]);
        let (mut dxdot, mut dout) = match self
            .model
            .directional_derivative(&x, &dx6, seed.steer, seed.a_y)
        {
            Ok(d) => d,
            Err(e) => return self.error(format_args!("{fname}: {e}")),
        };
        let mut dfreq = 0.0;
        if seed.fill != 0.0 {
            match self.model.fill_sensitivity(&x) {
                Ok((dd, dd_out, df)) => {
                    dxdot += dd * seed.fill;
                    for (a, b) in dout.iter_mut().zip(dd_out) {
                        *a += b * seed.fill;
                    }
                    dfreq = df * seed.fill;
                }
                Err(e) => {
                    return self.error(format_args!(
                        "{fname}: derivative with respect to fill: {e}"
                    ))
                }
            }
        }
        let mut dx = [0.0; N_STATES];
        dx[..N_UNIT_STATES].copy_from_slice(dx6.as_slice());
        self.model.me_restrict(&mut dx);
        for (r, o) in unknowns.iter().zip(out.iter_mut()) {
            let Some(v) = variable(*r) else { continue };
            *o = match v.slot {
                Slot::Derivative(i) => dxdot.get(i).copied().unwrap_or(0.0),
                _ if state_of(v).is_some() => dx[state_of(v).unwrap_or(0)],
                _ if v.name == "slosh_frequency" => dfreq,
                _ => DIFFERENTIABLE_OUTPUTS
                    .iter()
                    .position(|n| *n == v.name)
                    .map_or(0.0, |k| dout[k]),
            };
        }
        Status::Ok
    }

    /// The directional derivative of the tractor-semitrailer and of the wheel-lift model: a
    /// difference quotient along the seed of the derivatives and outputs at the host's states
    /// (`Plant::me_evaluate`, a copy of the model: the instance is not changed).
    fn difference_directional(
        &mut self,
        fname: &str,
        seed: &Seed,
        unknowns: &[u32],
        out: &mut [f64],
    ) -> Status {
        let (x, u) = (self.me_states(), self.model.inputs());
        let size = seed
            .dx
            .iter()
            .chain(&seed.fills)
            .chain(&[seed.steer, seed.a_y, seed.fill])
            .fold(0.0f64, |m, v| m.max(v.abs()));
        if size == 0.0 {
            out.fill(0.0);
            return Status::Ok;
        }
        let e = DIFFERENCE_STEP / size;
        let at = |k: f64| {
            let mut ui = u;
            ui.unit.steer += k * e * seed.steer;
            ui.unit.a_y += k * e * seed.a_y;
            ui.unit.fill += k * e * seed.fill;
            for (f, d) in ui.fills.iter_mut().zip(&seed.fills) {
                *f += k * e * d;
            }
            let xi: [f64; N_STATES] = std::array::from_fn(|i| x[i] + k * e * seed.dx[i]);
            (xi, ui)
        };
        // Central where every fill stays in [0, 1] two steps either way, else one-sided inward.
        let fits = |k: f64| at(k).1.validate().is_ok();
        let stencil: &[(f64, f64)] = if fits(2.0) && fits(-2.0) {
            &[
                (-2.0, 1.0 / 12.0),
                (-1.0, -8.0 / 12.0),
                (1.0, 8.0 / 12.0),
                (2.0, -1.0 / 12.0),
            ]
        } else if fits(2.0) {
            &[(0.0, -1.5), (1.0, 2.0), (2.0, -0.5)]
        } else if fits(-2.0) {
            &[(0.0, 1.5), (-1.0, -2.0), (-2.0, 0.5)]
        } else {
            return self.error(format_args!(
                "{fname}: the seed moves a fill out of [0, 1] both ways within {e:e}: no difference quotient"
            ));
        };
        let mut d_der = [0.0; N_STATES];
        let mut d_out = [0.0; N_OUTPUTS];
        for &(k, w) in stencil {
            let (xi, ui) = at(k);
            let (der, o) = match self.model.me_evaluate(self.model.time(), &xi, ui) {
                Ok(v) => v,
                Err(e) => {
                    return self.error(format_args!(
                        "{fname}: difference quotient of the {}: {e}",
                        if self.model.lift_model().is_some() {
                            "wheel-lift model"
                        } else {
                            "tractor-semitrailer"
                        }
                    ))
                }
            };
            for (a, b) in d_der.iter_mut().zip(der) {
                *a += w * b / e;
            }
            for (a, b) in d_out.iter_mut().zip(o) {
                *a += w * b / e;
            }
        }
        for (r, o) in unknowns.iter().zip(out.iter_mut()) {
            *o = match variable(*r).map(|v| v.slot) {
                Some(Slot::Derivative(i)) => d_der[i],
                Some(Slot::Output(k)) => d_out[k],
                _ => 0.0,
            };
        }
        Status::Ok
    }
}
