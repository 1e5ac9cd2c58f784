//! An instance's life cycle besides stepping: the experiment's settings (fmi2SetupExperiment,
//! fmi3EnterInitializationMode), the end of initialization, where the configuration is final and
//! the parameters the chosen vehicle ignores are named (docs/model.md section 8.9), and the reset
//! to the start values.

use super::liquid_load::Element;
use super::serialize::FmiState;
use super::{default_model, Core, Face, Status, CAT_EVENTS};
use crate::params::WarnOnce;

impl<F: Face> Core<F> {
    /// The experiment's settings (fmi2SetupExperiment, fmi3EnterInitializationMode): the start
    /// time is taken, the tolerance noted as ignored.
    pub fn experiment(
        &mut self,
        fname: &str,
        tol: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Status {
        if !start.is_finite() {
            return self.error(format_args!(
                "{fname}: startTime = {start} is invalid: must be finite"
            ));
        }
        if let Some(tol) = tol {
            if !(tol.is_finite() && tol > 0.0) {
                return self.error(format_args!("{fname}: tolerance = {tol} is invalid: must be finite and > 0 (or toleranceDefined = {}False)", F::PREFIX));
            }
        }
        if let Some(stop) = stop {
            if !(stop.is_finite() && stop >= start) {
                return self.error(format_args!("{fname}: stopTime = {stop} is invalid: must be finite and >= startTime = {start}"));
            }
        }
        // `set_time` changes nothing on error.
        let set = match self.element.as_deref_mut() {
            Some(e) => e.set_time(start),
            None => self.model.set_time(start),
        };
        if let Err(e) = set {
            return self.error(format_args!("{fname}: {e}"));
        }
        self.me = self.me_of_model();
        if let Some(t) = tol {
            self.log(
                Status::Ok,
                &[CAT_EVENTS],
                format_args!(
                    "{fname}: tolerance = {t} ignored: the internal solver uses solver.tolerance = {}",
                    self.model.config().solver.tolerance
                ),
            );
        }
        Status::Ok
    }

    /// The end of initialization, where the configuration is final: the parameters set that the
    /// chosen vehicle does not use are named ignored, once, at logEvents. Model Exchange:
    /// `wheel_lift` decided at the initial state.
    pub fn exit_initialization(&mut self) {
        if self.element.is_none() && self.model.config().ignored().any() {
            self.log_ignored();
        }
        if self.model_exchange {
            self.me = self.me_of_model();
            self.lifted = self.model.outputs().wheel_lift;
        }
    }

    /// The message of the parameters the chosen vehicle ignores.
    #[cold]
    #[inline(never)]
    fn log_ignored(&self) {
        self.log(
            Status::Ok,
            &[CAT_EVENTS],
            format_args!(
                "{}ExitInitializationMode: {}",
                F::PREFIX,
                self.model.config().ignored()
            ),
        );
    }

    /// Back to the just-instantiated state: time 0, start values. Logging settings are kept.
    pub fn reset(&mut self) -> Status {
        self.model = default_model();
        if let Some(e) = self.element.as_deref_mut() {
            *e = Element::start();
        }
        self.stop_on_wheel_lift = false;
        self.lifted = self.model.outputs().wheel_lift;
        self.warned_extrapolated = false;
        self.warned_lift = false;
        self.warned = WarnOnce::default();
        self.terminate_requested = false;
        self.held_valid = true;
        self.held_sliding = false;
        self.me = self.me_of_model();
        self.state = F::State::INSTANTIATED;
        Status::Ok
    }
}
