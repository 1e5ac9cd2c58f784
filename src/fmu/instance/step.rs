//! One Co-Simulation communication step (fmi2DoStep, fmi3DoStep) of the model in use
//! (docs/model.md sections 5, 8 and 11; the LiquidLoad element, section 10): the step's arguments
//! checked, the step taken, wheel lift reported, and the ends of a simulation that ask the host to
//! terminate (`stop_on_wheel_lift`, a pendulum at its bound, the wheel-lift model's unit on its
//! side; docs/limits.md).

use super::liquid_load::Element;
use super::{worst, Core, Face, Status, CAT_EVENTS, CAT_WARNING};
use crate::params::Num;

/// Relative tolerance of the check currentCommunicationPoint == time.
pub const TIME_TOLERANCE: f64 = 1e-9;

impl<F: Face> Core<F> {
    /// One communication step to completion. Discard when `stop_on_wheel_lift` ends the
    /// simulation (then [`Core::terminate_requested`] is true); the state is the last good one on
    /// error.
    pub fn do_step(&mut self, fname: &str, t: f64, h: f64) -> Status {
        let now = self.last_successful_time();
        if !(h.is_finite() && h > 0.0) {
            return self.error(format_args!(
                "{fname}: communicationStepSize = {h} is invalid: must be finite and > 0"
            ));
        }
        if !(t.is_finite() && (t - now).abs() <= TIME_TOLERANCE * now.abs().max(1.0)) {
            return self.error(format_args!(
                "{fname}: currentCommunicationPoint = {} is invalid: must equal the current time {} s (within {TIME_TOLERANCE:e} relative)", Num(t), Num(now)
            ));
        }
        let stepped = match self.element.as_deref_mut() {
            Some(e) => e.step(h),
            None => self.model.step(h),
        };
        match stepped {
            Ok(_) if self.element.is_some() => {
                let e = self
                    .element
                    .as_deref()
                    .expect("a LiquidLoad instance")
                    .model();
                let (time, invalid) = (e.time(), e.outputs().invalid);
                if let Some(b) = invalid {
                    self.warn_invalid(fname, time, b);
                }
                return Status::Ok;
            }
            Ok(_) => {}
            Err(e @ crate::Error::PendulumBound { .. }) => {
                // A physical bound: the simulation ends here, as with stop_on_wheel_lift.
                self.terminate_requested = true;
                self.log(
                    Status::Discard,
                    &[CAT_EVENTS, CAT_WARNING],
                    format_args!(
                        "{fname}: {e} (this step returns {}Discard and {} is true)",
                        F::PREFIX,
                        F::TERMINATED
                    ),
                );
                return Status::Discard;
            }
            Err(crate::Error::Param(e))
                if e.name == "unit_roll" && self.model.lift_model().is_some() =>
            {
                // The wheel-lift model's unit lies on its side: the end of its run, as a
                // physical bound is (the model stays at its last state, rolled_over true).
                self.terminate_requested = true;
                self.log(
                    Status::Discard,
                    &[CAT_EVENTS, CAT_WARNING],
                    format_args!(
                        "{fname}: step from t = {} s: {e} (this step returns {}Discard and {} is true)",
                        Num(now),
                        F::PREFIX,
                        F::TERMINATED
                    ),
                );
                return Status::Discard;
            }
            Err(e @ crate::Error::NonFiniteOutput { .. }) => {
                return self.error(format_args!(
                    "{fname}: step from t = {} s with h = {} s failed (the state overflows): {e}",
                    Num(now),
                    Num(h)
                ));
            }
            Err(e) => {
                return self.error(format_args!(
                    "{fname}: step from t = {} s with h = {} s failed: {e}",
                    Num(now),
                    Num(h)
                ))
            }
        }
        let (lift, ltr, invalid) = self.model.step_report();
        let time = self.model.time();
        let mut status = Status::Ok;
        if lift && !self.lifted {
            self.log(
                Status::Warning,
                &[CAT_EVENTS, CAT_WARNING],
                format_args!(
                    "{fname}: wheel lift at t = {} s: load_transfer_ratio = {} (abs >= 1)",
                    Num(time),
                    Num(ltr)
                ),
            );
            status = worst(status, Status::Warning);
        }
        self.lifted = lift;
        if let Some(b) = invalid {
            self.warn_invalid(fname, time, b);
        }
        self.warn_lift_invalid(fname, time);
        if lift && self.stop_on_wheel_lift {
            self.terminate_requested = true;
            self.log(
                Status::Discard,
                &[CAT_EVENTS, CAT_WARNING],
                format_args!(
                    "{fname}: stop_on_wheel_lift = true: a wheel lifted at t = {t} s (load_transfer_ratio = {}): \
                     the simulation ends here (this step returns {}Discard and {} is true; \
                     the results stop at t = {t} s)",
                    Num(ltr),
                    F::PREFIX,
                    F::TERMINATED,
                    t = Num(time)
                ),
            );
            status = worst(status, Status::Discard);
        }
        status
    }

    pub fn last_successful_time(&self) -> f64 {
        self.element
            .as_deref()
            .map_or_else(|| self.model.time(), Element::time)
    }

    pub fn terminate_requested(&self) -> bool {
        self.terminate_requested
    }
}
