//! Model Exchange, version-neutral (FMI 2.0 chapter 3, FMI 3.0 chapter 3): the host integrates
//! the equations of motion itself, of the single unit (docs/model.md section 5; with
//! `tyres = magic_formula` and bilateral contact the wheel-lift model of section 11 in its contact
//! phase, on the same six states) or of the tractor-semitrailer (docs/model.md section 8.3). It
//! sets the time and the 24 continuous states
//! of [`super::structure`], reads their derivatives (the core's right-hand side of the vehicle in
//! use, nothing else; 0 for the states it does not use) and the event indicators: 1 - LTR_i and
//! 1 + LTR_i, whose zeros are wheel lift on an axle group (abs(LTR_i) = 1, docs/model.md sections 5
//! and 8.3), and (pi/2)^2 - theta_c^2 per compartment, whose zeros are the tractor-semitrailer's
//! pendulum bound (docs/limits.md). `wheel_lift` and `valid` change only at events (the event
//! update); with `stop_on_wheel_lift` a lift asks the host to terminate, and a pendulum at its bound
//! always does (as Co-Simulation refuses a step past it). The faces wrap these methods in their
//! calling convention and state table.

use super::instance::{Core, Face, Status, CAT_EVENTS, CAT_WARNING};
use super::structure::{N_EVENT_INDICATORS, N_STATES, STATE_NAMES};
use crate::params::Num;

/// The index of the first value that is not finite; the common case (all finite) without a branch
/// per value.
#[inline(always)]
fn first_non_finite(v: &[f64; N_STATES]) -> Option<usize> {
    // Not finite: all exponent bits set (integer compares, no branch per value).
    const EXP: u64 = 0x7ff0_0000_0000_0000;
    if !v
        .iter()
        .fold(false, |bad, x| bad | (x.to_bits() & EXP == EXP))
    {
        None
    } else {
        v.iter().position(|x| !x.is_finite())
    }
}

/// What the event update tells the host (the fields both FMI versions have).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct EventUpdate {
    /// The FMU asks the host to end the simulation (`stop_on_wheel_lift` after a lift).
    pub terminate_simulation: bool,
}

impl<F: Face> Core<F> {
    /// Model Exchange: brings the model to the host's time and states (once per change), so that
    /// outputs and event indicators belong to them. Co-Simulation: nothing to do.
    #[inline(always)]
    pub fn me_sync(&mut self, fname: &str) -> Result<(), Status> {
        if !self.model_exchange || self.me.synced {
            return Ok(());
        }
        self.me_sync_now(fname)
    }

    /// The work of [`Core::me_sync`] once the host's states have changed.
    fn me_sync_now(&mut self, fname: &str) -> Result<(), Status> {
        if self.element.is_some() {
            return self.load_sync(fname);
        }
        let (time, x) = (self.me.time, self.me.x);
        if let Err(e) = self.model.set_me_state(time, &x) {
            return Err(self.error(format_args!(
                "{fname}: at t = {} s with the continuous states {x:?}: {e}",
                Num(time)
            )));
        }
        self.me.synced = true;
        self.me.derivatives = Some(self.model.me_derivative());
        Ok(())
    }

    /// The number of continuous states of the instance's model (TankerSlosh 24, LiquidLoad 24).
    pub fn n_states(&self) -> usize {
        if self.element.is_some() {
            crate::fmu::liquid_load::N_STATES
        } else {
            N_STATES
        }
    }

    /// The number of event indicators of the instance's model (TankerSlosh 6, LiquidLoad 0).
    pub fn n_event_indicators(&self) -> usize {
        if self.element.is_some() {
            0
        } else {
            N_EVENT_INDICATORS
        }
    }

    /// Model Exchange: sets LiquidLoad's 24 continuous states.
    fn load_set_continuous_states(&mut self, fname: &str, x: &[f64]) -> Status {
        let n = crate::fmu::liquid_load::N_STATES;
        if let Err(s) = self.check_n(fname, "nx", x.len(), n) {
            return s;
        }
        if let Some(i) = x.iter().position(|v| !v.is_finite()) {
            return self.error(format_args!(
                "{fname}: x[{i}] ({}) = {} is invalid: must be finite",
                crate::fmu::liquid_load::state_name(i),
                x[i]
            ));
        }
        self.me.x[..n].copy_from_slice(x);
        self.me.synced = false;
        self.me.derivatives = None;
        Status::Ok
    }

    fn check_n(&self, fname: &str, what: &str, n: usize, want: usize) -> Result<(), Status> {
        if n == want {
            Ok(())
        } else {
            Err(self.error(format_args!(
                "{fname}: {what} = {n} is invalid: must be {want}"
            )))
        }
    }

    /// Asks for event mode (a step event: located within the host's step) when a discrete
    /// output without an event indicator would change at the host's states. TankerSlosh:
    /// `sliding` (magic_formula tyres; with linear tyres it is always false and this asks
    /// nothing). LiquidLoad: `valid`, or a pendulum past its bound. Both: terminateSimulation once
    /// a stop was requested.
    ///
    /// # Safety
    /// Each pointer is NULL (refused) or writable.
    pub unsafe fn completed_integrator_step<T: From<bool>>(
        &mut self,
        fname: &str,
        enter_event_mode: *mut T,
        terminate_simulation: *mut T,
    ) -> Status {
        if enter_event_mode.is_null() {
            return self.null_arg(fname, "enterEventMode");
        }
        if terminate_simulation.is_null() {
            return self.null_arg(fname, "terminateSimulation");
        }
        let mut event = false;
        if self.element.is_some() {
            if let Err(s) = self.me_sync(fname) {
                return s;
            }
            let e = self
                .element
                .as_deref()
                .expect("a LiquidLoad instance")
                .model();
            event = e.outputs().valid() != self.held_valid || e.pendulum_past_bound().is_some();
        } else if self.model.config().lift.tyres != crate::tyre::Tyres::Linear {
            if let Err(s) = self.me_sync(fname) {
                return s;
            }
            event = self.model.outputs().sliding() != self.held_sliding;
        }
        *enter_event_mode = T::from(event);
        *terminate_simulation = T::from(self.terminate_requested);
        Status::Ok
    }

    pub fn set_time(&mut self, fname: &str, t: f64) -> Status {
        if !t.is_finite() {
            return self.error(format_args!(
                "{fname}: time = {t} is invalid: must be finite"
            ));
        }
        // The equations are autonomous: the time changes neither outputs nor derivatives.
        self.me.time = t;
        if self.me.synced {
            let now = self
                .element
                .as_deref()
                .map_or_else(|| self.model.time(), |e| e.time());
            self.me.synced = now == t;
        }
        Status::Ok
    }

    #[inline]
    pub fn set_continuous_states(&mut self, fname: &str, x: &[f64]) -> Status {
        if self.element.is_some() {
            return self.load_set_continuous_states(fname, x);
        }
        let Ok(x) = <&[f64; N_STATES]>::try_from(x) else {
            return self
                .check_n(fname, "nx", x.len(), N_STATES)
                .err()
                .unwrap_or(Status::Error);
        };
        // Fixed size: the check and the copy compile to straight-line vector code.
        if let Some(i) = first_non_finite(x) {
            return self.error(format_args!(
                "{fname}: x[{i}] ({}) = {} is invalid: must be finite",
                STATE_NAMES[i], x[i]
            ));
        }
        self.me.x = *x;
        self.me.synced = false;
        self.me.derivatives = None;
        Status::Ok
    }

    /// dx/dt at the host's states: one evaluation of the core's right-hand side per new state
    /// (the states a mode does not have are zero for it and get derivative 0).
    #[inline]
    pub fn get_derivatives(&mut self, fname: &str, out: &mut [f64]) -> Status {
        if let Err(s) = self.check_n(fname, "nx", out.len(), self.n_states()) {
            return s;
        }
        if self.element.is_some() {
            let d = self.load_derivatives();
            if let Some(i) = d.iter().position(|v| !v.is_finite()) {
                return self.error(format_args!(
                    "{fname}: der({}) = {} at t = {} s: the equations of motion overflow at these states",
                    crate::fmu::liquid_load::state_name(i),
                    d[i],
                    Num(self.me.time)
                ));
            }
            out.copy_from_slice(&d);
            return Status::Ok;
        }
        if self.me.derivatives.is_none() {
            let d = if self.me.synced {
                self.model.me_derivative()
            } else {
                self.model.me_rhs(&self.me.x)
            };
            if let Some(i) = first_non_finite(&d) {
                return self.error(format_args!(
                    "{fname}: der({}) = {} at t = {} s: the equations of motion are singular or overflow at these states",
                    STATE_NAMES[i],
                    d[i],
                    Num(self.me.time)
                ));
            }
            self.me.derivatives = Some(d);
        }
        if let Some(d) = &self.me.derivatives {
            out.copy_from_slice(d);
        }
        Status::Ok
    }

    /// [1 - LTR_1, 1 + LTR_1, ..., 1 + LTR_3] (`Plant::event_indicators`): a zero of any is
    /// abs(LTR_i) = 1, the onset of wheel lift on an axle group.
    pub fn get_event_indicators(&mut self, fname: &str, out: &mut [f64]) -> Status {
        if let Err(s) = self.check_n(fname, "ni", out.len(), self.n_event_indicators()) {
            return s;
        }
        if self.element.is_some() {
            return Status::Ok;
        }
        if let Err(s) = self.me_sync(fname) {
            return s;
        }
        out.copy_from_slice(&self.model.event_indicators());
        Status::Ok
    }

    pub fn get_continuous_states(&mut self, fname: &str, out: &mut [f64]) -> Status {
        let n = self.n_states();
        if let Err(s) = self.check_n(fname, "nx", out.len(), n) {
            return s;
        }
        out.copy_from_slice(&self.me.x[..n]);
        Status::Ok
    }

    /// Angles and rates of a rolling, sloshing truck are of order 0.1 to 1 (rad, rad/s).
    pub fn get_nominals(&mut self, fname: &str, out: &mut [f64]) -> Status {
        if let Err(s) = self.check_n(fname, "nx", out.len(), self.n_states()) {
            return s;
        }
        out.fill(1.0);
        Status::Ok
    }

    /// Model Exchange's end at a pendulum's bound: `bound` is the compartment (1-based) whose
    /// pendulum is at or past pi/2 at the host's states, with its angle; the first time, the
    /// master is asked to terminate, with a warning.
    fn terminate_at_bound(&mut self, fname: &str, bound: Option<(usize, f64)>) {
        let Some((c, angle)) = bound else { return };
        if self.terminate_requested {
            return;
        }
        self.terminate_requested = true;
        self.log(
            Status::Warning,
            &[CAT_EVENTS, CAT_WARNING],
            format_args!(
                "{fname}: at t = {} s compartment {c}'s pendulum angle {} rad is at or past its bound \
                 pi/2 (the liquid would climb above the tank's centre, where no \
                 equivalent-pendulum model holds: docs/limits.md): terminateSimulation",
                Num(self.me.time),
                Num(angle)
            ),
        );
    }

    /// The event iteration: `wheel_lift` takes the value abs(LTR) >= 1 of the current states and
    /// `valid` its current value (LiquidLoad: `valid` only); a lift with `stop_on_wheel_lift`
    /// asks the host to terminate. No discrete state needs another iteration and no time event is
    /// scheduled.
    pub fn update_discrete_states(&mut self, fname: &str) -> Result<EventUpdate, Status> {
        self.me_sync(fname)?;
        if let Some(e) = self.element.as_deref() {
            let (o, bound) = (e.model().outputs(), e.model().pendulum_past_bound());
            self.held_valid = o.valid();
            let time = self.me.time;
            if let Some(b) = o.invalid {
                self.warn_invalid(fname, time, b);
            }
            self.terminate_at_bound(fname, bound);
            return Ok(EventUpdate {
                terminate_simulation: self.terminate_requested,
            });
        }
        let outputs = self.model.outputs();
        let lift = outputs.wheel_lift;
        if lift != self.lifted {
            self.log(
                Status::Ok,
                &[CAT_EVENTS],
                format_args!(
                    "{fname}: wheel_lift = {lift} at t = {} s: load_transfer_ratio = {}",
                    Num(self.me.time),
                    Num(outputs.load_transfer_ratio)
                ),
            );
        }
        self.lifted = lift;
        self.held_valid = outputs.valid;
        let sliding = outputs.sliding();
        if sliding != self.held_sliding {
            self.log(
                Status::Ok,
                &[CAT_EVENTS],
                format_args!(
                    "{fname}: sliding = {sliding} at t = {} s",
                    Num(self.me.time)
                ),
            );
        }
        self.held_sliding = sliding;
        if !outputs.valid {
            self.warn_lift_invalid(fname, self.me.time);
        }
        self.terminate_at_bound(fname, self.model.pendulum_at_bound());
        if lift && self.stop_on_wheel_lift && !self.terminate_requested {
            self.terminate_requested = true;
            self.log(
                Status::Ok,
                &[CAT_EVENTS],
                format_args!(
                    "{fname}: stop_on_wheel_lift: terminateSimulation at t = {} s",
                    Num(self.me.time)
                ),
            );
        }
        Ok(EventUpdate {
            terminate_simulation: self.terminate_requested,
        })
    }
}
