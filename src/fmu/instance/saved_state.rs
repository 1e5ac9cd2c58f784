//! An instance's FMU states (fmi2GetFMUstate, fmi3GetFMUState and their set, serialize and
//! deserialize): what is saved ([`Saved`]), restoring it exactly (the model built from scratch,
//! nothing changed on error), and the serialized form, checked as far as restoring it would
//! (`super::super::serialize`, `super::super::liquid_load::instance` for LiquidLoad). The C
//! pointers are `super::super::fmu_state`'s.

use super::liquid_load::Element;
use super::plant::Plant;
use super::serialize::{self, FmiState, Saved};
use super::{Core, Face, FmuModel, MeCache, Status};

/// The model identifier of an instance's model.
fn model_name(liquid_load: bool) -> &'static str {
    if liquid_load {
        super::liquid_load::MODEL_IDENTIFIER
    } else {
        super::xml::MODEL_IDENTIFIER
    }
}

impl<F: Face> Core<F> {
    pub fn save(&self) -> Saved<F::State> {
        let mut model = self.model.snapshot();
        if self.model_exchange {
            // The host's time and states, even when nothing was computed from them yet (all of
            // them, the ones the vehicle does not use too, so that they come back bit for bit).
            model.time = self.me.time;
            model.x = self.me.x;
        }
        Saved {
            state: self.state,
            config: *self.model.config(),
            model,
            stop_on_wheel_lift: self.stop_on_wheel_lift,
            lifted: self.lifted,
            warned_extrapolated: self.warned_extrapolated,
            terminate_requested: self.terminate_requested,
            held_valid: self.held_valid,
            held_sliding: self.held_sliding,
            me_states: self.model_exchange,
            element: self.element.is_some().then(|| self.load_save()),
        }
    }

    /// The model a saved state describes, built from scratch (so that restoring does not depend on
    /// what the instance did before).
    fn model_of(s: &Saved<F::State>) -> Result<FmuModel, crate::Error> {
        if s.me_states {
            let mut p = Plant::new(s.config, s.model.inputs)?;
            p.set_me_state(s.model.time, &s.model.x)?;
            Ok(p)
        } else {
            Plant::restored(s.config, &s.model)
        }
    }

    /// Refuses a saved state of the other interface (Event Mode in a Co-Simulation instance, ...).
    fn same_interface(&self, fname: &str, s: &Saved<F::State>) -> Result<(), Status> {
        match s.state.model_exchange() {
            Some(me) if me != self.model_exchange => Err(self.error(format_args!(
                "{fname}: the FMU state is in state {} of {}, but this instance was instantiated as {}",
                s.state.name(),
                if me { "Model Exchange" } else { "Co-Simulation" },
                F::interface(self.model_exchange)
            ))),
            _ => Ok(()),
        }
    }

    /// Restores a saved state exactly; nothing changes on error.
    pub fn restore(&mut self, fname: &str, s: &Saved<F::State>) -> Status {
        if let Err(st) = self.same_interface(fname, s) {
            return st;
        }
        if s.element.is_some() != self.element.is_some() {
            return self.error(format_args!(
                "{fname}: the FMU state is one of {}, but this instance is one of {}",
                model_name(s.element.is_some()),
                model_name(self.element.is_some())
            ));
        }
        if let Some(e) = &s.element {
            let st = self.load_restore(fname, e, s.me_states);
            if st == Status::Ok {
                self.terminate_requested = s.terminate_requested;
                self.state = s.state;
            }
            return st;
        }
        let m = match Self::model_of(s) {
            Ok(m) => m,
            Err(e) => return self.error(format_args!("{fname}: {e}")),
        };
        self.model = m;
        self.stop_on_wheel_lift = s.stop_on_wheel_lift;
        self.lifted = s.lifted;
        self.warned_extrapolated = s.warned_extrapolated;
        self.terminate_requested = s.terminate_requested;
        self.held_valid = s.held_valid;
        self.held_sliding = s.held_sliding;
        self.me = if s.me_states {
            // The model holds these states (restricted to its mode): bit for bit what was saved.
            MeCache {
                time: s.model.time,
                x: s.model.x,
                synced: true,
                derivatives: None,
            }
        } else {
            MeCache::of(&self.model)
        };
        self.state = s.state;
        Status::Ok
    }

    /// The length of this instance's serialized FMU states (TankerSlosh's [`serialize::LEN`],
    /// LiquidLoad's own).
    pub fn serialized_len(&self) -> usize {
        if self.element.is_some() {
            super::liquid_load::instance::LOAD_LEN
        } else {
            serialize::LEN
        }
    }

    /// Writes `s` into `out` ([`Core::serialized_len`] bytes).
    pub fn serialize(&self, s: &Saved<F::State>, out: &mut [u8]) {
        match &s.element {
            Some(e) => super::liquid_load::instance::encode(s, e, self.fingerprint, out),
            None => serialize::encode(
                s,
                self.fingerprint,
                (&mut out[..serialize::LEN])
                    .try_into()
                    .expect("serialize::LEN bytes"),
            ),
        }
    }

    /// A serialized state made by this FMU, checked as far as restoring it would.
    pub fn deserialize(&self, fname: &str, bytes: &[u8]) -> Result<Saved<F::State>, Status> {
        if self.element.is_some() {
            let s = super::liquid_load::instance::decode(bytes, self.fingerprint, self.save())
                .map_err(|e| self.error(format_args!("{fname}: {e}")))?;
            self.same_interface(fname, &s)?;
            let e = s.element.as_ref().expect("decoded with the element");
            return match Element::restored(e) {
                Ok(_) => Ok(s),
                Err(e) => Err(self.error(format_args!(
                    "{fname}: serialized state holds an invalid value: {e}"
                ))),
            };
        }
        let s = serialize::decode(bytes, self.fingerprint)
            .map_err(|e| self.error(format_args!("{fname}: {e}")))?;
        self.same_interface(fname, &s)?;
        // A step-size proposal the integrator would refuse at once (it needs h > 1e-14 max(1, |t|))
        // would leave an instance that can never step again.
        let (h, floor) = (s.model.h_next, 1e-14 * s.model.time.abs().max(1.0));
        if h != 0.0 && h.is_finite() && h <= floor {
            return Err(self.error(format_args!("{fname}: serialized state solver.h_next = {h:e} is invalid: must be 0 or > {floor:e} s (1e-14 max(1, |time|))")));
        }
        match Self::model_of(&s) {
            Ok(_) => Ok(s),
            Err(e @ crate::Error::NonFiniteOutput { .. }) => {
                Err(self.error(format_args!("{fname}: serialized state: {e}")))
            }
            Err(e) => Err(self.error(format_args!(
                "{fname}: serialized state holds an invalid value: {e}"
            ))),
        }
    }
}
