//! Reading the variable table's slots, by type family (fmi2GetReal/Integer/Boolean,
//! fmi3GetFloat64/Int32/Enumeration-as-Int64/Boolean): the outputs the model computes
//! (docs/model.md sections 5 and 8 through `super::super::plant::OUTPUTS`), the continuous states
//! and their derivatives (Model Exchange's host values first, docs/model_exchange.md), and the
//! parameters and inputs in force. The discrete outputs of Model Exchange read their values as of
//! the last event.

use super::plant::{MeState, PlantOutputs as Outputs, OUTPUTS};
use super::variables::{variable, EnumType, Slot, Type, Variable};
use super::{extra, Core, Extra, Face, Status};

impl<F: Face> Core<F> {
    /// The host's continuous states (Model Exchange) or the model's (Co-Simulation).
    pub(crate) fn me_states(&self) -> MeState {
        if self.model_exchange {
            self.me.x
        } else {
            self.model.me_state()
        }
    }

    /// The outputs at the host's time and states (Model Exchange: synced first). A failed sync is
    /// an error already logged; the outputs are then those of the last good state.
    pub fn outputs(&mut self) -> Outputs {
        let _ = self.me_sync("outputs");
        self.model.outputs()
    }

    /// The Real values of `vrs`.
    pub fn get_real(&mut self, fname: &str, vrs: &[u32], out: &mut [f64]) -> Status {
        if self.element.is_some() {
            return self.load_get_real(fname, vrs, out);
        }
        if let Err(s) = self.me_sync(fname) {
            return s;
        }
        for (r, o) in vrs.iter().zip(out.iter_mut()) {
            *o = match variable(*r) {
                // Outputs first: what a master reads every step (an output row is always a Real).
                Some(Variable {
                    slot: Slot::Output(i),
                    ..
                }) if !(self.model_exchange && *i == super::structure::SIDESLIP_OUTPUT) => {
                    self.model.output(*i)
                }
                // A state derivative: the model holds the current states (Model Exchange: synced
                // above).
                Some(Variable {
                    slot: Slot::Derivative(i),
                    ..
                }) => self.model.me_derivative()[*i],
                // A continuous state that is no output (Model Exchange: the host's, synced above).
                Some(Variable {
                    slot: Slot::State(i),
                    ..
                }) => self.model.me_state()[*i],
                _ => match self.get_real_other(fname, *r) {
                    Ok(v) => v,
                    Err(s) => return s,
                },
            };
        }
        Status::Ok
    }

    /// The Real value of row `r` that is no output, derivative or state of the model, and the
    /// sideslip in Model Exchange (out of line: what a master reads every step is above).
    #[inline(never)]
    fn get_real_other(&mut self, fname: &str, r: u32) -> Result<f64, Status> {
        Ok(match variable(r) {
            Some(Variable {
                slot: Slot::Output(i),
                ..
            }) => {
                if self.model_exchange
                    && *i == super::structure::SIDESLIP_OUTPUT
                    && self.model.config().mode == crate::params::Mode::Vehicle
                {
                    // The sideslip, a state of mode vehicle, reads the host's value: the model
                    // holds the tractor-semitrailer's v_1 = beta V, whose quotient by V may
                    // differ in the last bit. (In the other modes it is no state of the model
                    // and reads 0, as the derivatives and dependencies declare.)
                    self.me.x[super::structure::SIDESLIP]
                } else {
                    self.model.output(*i)
                }
            }
            _ => match extra::<F>(r) {
                Some(Extra::EventIndicator(i)) => self.model.event_indicators()[i],
                Some(_) if self.model_exchange => self.me.time,
                Some(_) => self.model.time(),
                None => {
                    let v = self.row(fname, F::family(Type::Real), r)?;
                    match v.slot {
                        Slot::Param(get, _) => get(self.model.config()),
                        Slot::Input(get, _) => get(&self.model.inputs()),
                        _ => f64::NAN,
                    }
                }
            },
        })
    }

    /// The Integer (Enumeration) values of `vrs`.
    pub fn get_integer<T: From<i32>>(&mut self, fname: &str, vrs: &[u32], out: &mut [T]) -> Status {
        self.get_integer_of(
            fname,
            F::family(Type::Enumeration(EnumType::Mode)),
            vrs,
            out,
        )
    }

    /// The Integer values of `vrs` in a face whose Integer and Enumeration families differ
    /// (FMI 3.0's Int32).
    pub fn get_int32<T: From<i32>>(&mut self, fname: &str, vrs: &[u32], out: &mut [T]) -> Status {
        self.get_integer_of(fname, F::family(Type::Integer), vrs, out)
    }

    fn get_integer_of<T: From<i32>>(
        &mut self,
        fname: &str,
        fam: &str,
        vrs: &[u32],
        out: &mut [T],
    ) -> Status {
        if self.element.is_some() {
            return self.load_get_integer(fname, fam, vrs, out);
        }
        for (r, o) in vrs.iter().zip(out.iter_mut()) {
            let v = match self.row(fname, fam, *r) {
                Ok(v) => v,
                Err(s) => return s,
            };
            let c = self.model.config();
            *o = T::from(match v.slot {
                Slot::Mode => c.mode.code(),
                Slot::PendulumSource => c.pendulum_source.code(),
                Slot::Liquid => c.liquid.code(),
                Slot::Tank => super::variables::tank_code(c.tank_preset),
                Slot::Vehicle => c.vehicle.code(),
                Slot::CompartmentFills => c.compartment_fills.code(),
                Slot::Preset => c.preset.code(),
                Slot::Contact => c.lift.contact.code(),
                Slot::Tyres => c.lift.tyres.code(),
                Slot::TyresPerSide(k) => super::variables::tyres_per_side(c, k) as i32,
                _ => 0,
            });
        }
        Status::Ok
    }

    /// The Boolean values of `vrs`.
    pub fn get_boolean<T: From<bool>>(
        &mut self,
        fname: &str,
        vrs: &[u32],
        out: &mut [T],
    ) -> Status {
        if self.element.is_some() {
            return self.load_get_boolean(fname, F::family(Type::Boolean), vrs, out);
        }
        if let Err(s) = self.me_sync(fname) {
            return s;
        }
        let outputs = self.model.outputs();
        for (r, o) in vrs.iter().zip(out.iter_mut()) {
            let v = match self.row(fname, F::family(Type::Boolean), *r) {
                Ok(v) => v,
                Err(s) => return s,
            };
            *o = T::from(match v.slot {
                // Model Exchange: the discrete outputs change only at events.
                Slot::BoolOutput(i) if self.model_exchange => match OUTPUTS[i].name {
                    "wheel_lift" => self.lifted,
                    "valid" => self.held_valid,
                    "sliding" => self.held_sliding,
                    // rolled_over: false (bilateral contact never pivots).
                    _ => outputs.value(i) != 0.0,
                },
                Slot::BoolOutput(i) => outputs.value(i) != 0.0,
                Slot::StopOnWheelLift => self.stop_on_wheel_lift,
                _ => false,
            });
        }
        Status::Ok
    }

    /// A type family without variables (String; in FMI 3.0 also Float32, Int8, ..., Binary): any
    /// value reference is refused with the variable's own family named.
    pub fn no_variables(&self, fname: &str, fam: &str, vrs: &[u32]) -> Status {
        match vrs.first() {
            None => Status::Ok,
            Some(r) => match self.row(fname, fam, *r) {
                Ok(_) => Status::Ok,
                Err(s) => s,
            },
        }
    }
}
