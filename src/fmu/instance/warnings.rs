//! The warnings of an instance's model leaving its range of validity, each once: the limits of
//! docs/limits.md that the configuration or the inputs break, the pendulum fit of eq (39)
//! extrapolated (docs/model.md section 4), and, after a step or at an event, the model's or the
//! wheel-lift model's (docs/model.md section 11) loss of validity (output `valid` = false).

use std::fmt;

use super::{Core, Face, Status, CAT_WARNING};
use crate::params::Num;
use crate::pendulum::{FIT_ASPECT_RANGE, FIT_FILL_RANGE};

impl<F: Face> Core<F> {
    /// Warns once per limit of docs/limits.md that the configuration (when it changed) or the inputs
    /// break. Returns whether a configuration warning was logged (the call then returns Warning); an
    /// input warning is logged only (a host's signal passing a limit is not a failed call: the output
    /// `valid` and the log tell it).
    #[inline]
    pub(super) fn warn_limits(&mut self, fname: &str, config_changed: bool) -> bool {
        let warned_config = config_changed && self.warn_config_limits(fname);
        let u = self.model.inputs();
        if let Some(b) = self.model.config().input_warning(u.steer, u.a_y) {
            if self.warned.first(b.limit) {
                self.log_warning(fname, &b);
            }
        }
        warned_config
    }

    /// The configuration's part of [`Core::warn_limits`].
    #[cold]
    #[inline(never)]
    fn warn_config_limits(&mut self, fname: &str) -> bool {
        let mut warned_config = false;
        for b in self.model.config().warnings() {
            if self.warned.first(b.limit) {
                warned_config = true;
                self.log_warning(fname, &b);
            }
        }
        warned_config
    }

    /// Logs a limit's warning.
    #[cold]
    #[inline(never)]
    fn log_warning(&self, fname: &str, b: &dyn fmt::Display) {
        self.log(
            Status::Warning,
            &[CAT_WARNING],
            format_args!("{fname}: {b}"),
        );
    }

    /// Warns once when the pendulum fit is extrapolated.
    #[inline]
    pub(super) fn warn_extrapolated(&mut self, fname: &str) -> Status {
        if self.warned_extrapolated || !self.model.fitted_pendulum().2.extrapolated {
            return Status::Ok;
        }
        self.warned_extrapolated = true;
        self.log_extrapolated(fname);
        Status::Warning
    }

    /// The message of [`Core::warn_extrapolated`].
    #[cold]
    #[inline(never)]
    fn log_extrapolated(&self, fname: &str) {
        let (name, fill, p) = self.model.fitted_pendulum();
        self.log(
            Status::Warning,
            &[CAT_WARNING],
            format_args!(
                "{fname}: {name} = {fill} (fill height {:.3}) with a/b = {:.3} lies outside the fitted box of eq (39) \
                 (fill height {}-{}, a/b {}-{}): the pendulum parameters are extrapolated",
                p.level.height_fraction,
                p.section.aspect_ratio(),
                FIT_FILL_RANGE.0,
                FIT_FILL_RANGE.1,
                FIT_ASPECT_RANGE.0,
                FIT_ASPECT_RANGE.1
            ),
        );
    }

    /// The warning, once, that the wheel-lift model (when it is the one in use) left its range of
    /// validity at `time` [s], with its reason (output valid = false): after a step
    /// (Co-Simulation), at an event (Model Exchange).
    #[inline]
    pub(crate) fn warn_lift_invalid(&mut self, fname: &str, time: f64) {
        if let Some((Some(reason), _)) = self.model.lift_report() {
            if !self.warned_lift {
                self.warned_lift = true;
                self.log(
                    Status::Warning,
                    &[CAT_WARNING],
                    format_args!(
                        "{fname}: t = {} s: the wheel-lift model leaves its range of validity (output valid = false): {reason}",
                        Num(time)
                    ),
                );
            }
        }
    }

    /// The warning, once per limit, that the model left its range of validity at `time` [s]
    /// with the breach `b` (output `valid` = false).
    pub(crate) fn warn_invalid(&mut self, fname: &str, time: f64, b: crate::params::Breach) {
        if self.warned.first(b.limit) {
            self.log(
                Status::Warning,
                &[CAT_WARNING],
                format_args!(
                    "{fname}: t = {} s: the model leaves its range of validity (output valid = false): {b}; \
                     results from here on are not physical",
                    Num(time)
                ),
            );
        }
    }
}
