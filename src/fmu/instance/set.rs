//! Setting the variable table's slots with the bad-input rules (README, section "The FMU";
//! docs/limits.md): a refused value gives an error naming the variable, the value and the limit,
//! and nothing changes. Parameters and inputs of one call are validated and committed as one
//! change with rollback (the core refuses a change that would make an output non-finite); an input
//! set alone, what a master does every step, takes a short path.

use std::fmt::{self, Write};

use super::plant::{FmuConfig, FmuInputs as Inputs};
use super::variables::{variable, Causality, EnumType, Slot, Type, Variable, VARIABLES};
use super::{extra, worst, Core, Extra, Face, MsgBuf, Status};
use crate::params::ParamError;

/// "name = value, ..." of the values a set call assigns, formatted only when an error message
/// needs it (every value reference was checked before).
pub(crate) struct Assignments<'a, T> {
    table: &'static [Variable],
    vrs: &'a [u32],
    vals: &'a [T],
}

impl<'a, T> Assignments<'a, T> {
    /// The assignments of `vrs` to `vals`, named from `table`.
    pub(crate) fn of(table: &'static [Variable], vrs: &'a [u32], vals: &'a [T]) -> Self {
        Self { table, vrs, vals }
    }
}

impl<T: fmt::Display> fmt::Display for Assignments<'_, T> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, (r, x)) in self.vrs.iter().zip(self.vals).enumerate() {
            let name = self.table.get(*r as usize).map_or("?", |v| v.name);
            write!(f, "{}{name} = {x}", if i == 0 { "" } else { ", " })?;
        }
        Ok(())
    }
}

impl<F: Face> Core<F> {
    /// Sets Real parameters and inputs as one change.
    pub fn set_real(&mut self, fname: &str, vrs: &[u32], vals: &[f64]) -> Status {
        if self.element.is_some() {
            return self.load_set_real(fname, vrs, vals);
        }
        let mut inp = self.model.inputs();
        // Inputs only, all finite (what a master sets every step): an input is settable in every
        // state, so nothing else is checked here; anything else takes the general path below.
        let inputs_only = vrs.iter().zip(vals).all(|(r, x)| match variable(*r) {
            Some(Variable {
                slot: Slot::Input(_, set),
                causality: Causality::Input,
                ..
            }) if x.is_finite() => {
                set(&mut inp, *x);
                true
            }
            _ => false,
        });
        if inputs_only {
            let result = self.model.set_inputs(&inp);
            return self.committed(fname, result, false, &Assignments::of(VARIABLES, vrs, vals));
        }
        self.set_real_general(fname, vrs, vals)
    }

    /// [`Core::set_real`] of anything but finite inputs alone: every row checked, parameters
    /// and inputs as one change (out of line: a master's every step sets inputs only).
    #[inline(never)]
    fn set_real_general(&mut self, fname: &str, vrs: &[u32], vals: &[f64]) -> Status {
        // The configuration is copied only when a parameter is set (a master sets inputs every step).
        let mut cfg: Option<FmuConfig> = None;
        let mut inp = self.model.inputs();
        for (r, x) in vrs.iter().zip(vals.iter()) {
            match extra::<F>(*r) {
                Some(Extra::Time) => return self.refuse(format_args!("{fname}: time is invalid to set: it is the independent variable (advanced by {}DoStep or set by {}SetTime)", F::PREFIX, F::PREFIX)),
                Some(e @ Extra::EventIndicator(_)) => return self.refuse(format_args!("{fname}: value reference = {r} is invalid to set: it is {}, calculated from the states", e.name())),
                None => {}
            }
            let v = match self.row(fname, F::family(Type::Real), *r) {
                Ok(v) => v,
                Err(s) => return s,
            };
            if let Err(s) = self.settable(fname, v) {
                return s;
            }
            if !x.is_finite() {
                return self.error(format_args!(
                    "{fname}: {}",
                    ParamError::new(v.name, *x, "must be finite")
                ));
            }
            match v.slot {
                Slot::Param(_, set) => set(cfg.get_or_insert_with(|| *self.model.config()), *x),
                Slot::Input(_, set) => set(&mut inp, *x),
                _ => {}
            }
        }
        self.commit(fname, cfg, inp, &Assignments::of(VARIABLES, vrs, vals))
    }

    /// Sets Enumeration parameters as one change (a code outside i32 is no item either).
    pub fn set_integer<T: Copy + Into<i64> + fmt::Display>(
        &mut self,
        fname: &str,
        vrs: &[u32],
        vals: &[T],
    ) -> Status {
        self.set_integer_of(
            fname,
            F::family(Type::Enumeration(EnumType::Mode)),
            vrs,
            vals,
        )
    }

    /// Sets Integer parameters in a face whose Integer and Enumeration families differ (FMI
    /// 3.0's Int32).
    pub fn set_int32<T: Copy + Into<i64> + fmt::Display>(
        &mut self,
        fname: &str,
        vrs: &[u32],
        vals: &[T],
    ) -> Status {
        self.set_integer_of(fname, F::family(Type::Integer), vrs, vals)
    }

    fn set_integer_of<T: Copy + Into<i64> + fmt::Display>(
        &mut self,
        fname: &str,
        fam: &str,
        vrs: &[u32],
        vals: &[T],
    ) -> Status {
        if self.element.is_some() {
            return self.load_set_integer(fname, fam, vrs, vals);
        }
        let mut cfg = *self.model.config();
        for (r, x) in vrs.iter().zip(vals.iter()) {
            let v = match self.row(fname, fam, *r) {
                Ok(v) => v,
                Err(s) => return s,
            };
            if let Err(s) = self.settable(fname, v) {
                return s;
            }
            let bad = |t: EnumType, this: &Self| {
                let mut allowed = MsgBuf::new();
                for (i, it) in t.items().enumerate() {
                    let sep = if i > 0 { ", " } else { "" };
                    let _ = write!(allowed, "{sep}{} ({})", it.value, it.name);
                }
                this.error(format_args!(
                    "{fname}: {} = {x} is invalid: must be one of {}",
                    v.name,
                    allowed.as_str()
                ))
            };
            let code = i32::try_from((*x).into()).unwrap_or(i32::MIN);
            match v.slot {
                Slot::Mode => match crate::Mode::from_code(code) {
                    Some(m) => cfg.mode = m,
                    None => return bad(EnumType::Mode, self),
                },
                Slot::PendulumSource => match crate::PendulumSource::from_code(code) {
                    Some(s) => cfg.pendulum_source = s,
                    None => return bad(EnumType::PendulumSource, self),
                },
                Slot::Liquid => match crate::LiquidModel::from_code(code) {
                    Some(l) => cfg.liquid = l,
                    None => return bad(EnumType::Liquid, self),
                },
                Slot::Tank => match super::variables::tank_of_code(code) {
                    Some(t) => cfg.tank_preset = t,
                    None => return bad(EnumType::Tank, self),
                },
                Slot::Vehicle => match super::plant::VehicleKind::from_code(code) {
                    Some(k) => cfg.vehicle = k,
                    None => return bad(EnumType::Vehicle, self),
                },
                Slot::CompartmentFills => match super::plant::CompartmentFills::from_code(code) {
                    Some(f) => cfg.compartment_fills = f,
                    None => return bad(EnumType::CompartmentFills, self),
                },
                Slot::Preset => match crate::params::Preset::from_code(code) {
                    Some(p) => cfg.set_preset(p),
                    None => return bad(EnumType::Preset, self),
                },
                Slot::Contact => match crate::vehicle::lift::Contact::from_code(code) {
                    Some(c) => cfg.lift.contact = c,
                    None => return bad(EnumType::Contact, self),
                },
                Slot::Tyres => match crate::tyre::Tyres::from_code(code) {
                    Some(t) => cfg.lift.tyres = t,
                    None => return bad(EnumType::Tyres, self),
                },
                Slot::TyresPerSide(k) => match u32::try_from(code) {
                    Ok(n @ 1..=4) if k == 0 => cfg.lift.tyres_per_side.front = n,
                    Ok(n @ 1..=4) => cfg.lift.tyres_per_side.rear = n,
                    _ => {
                        return self.error(format_args!(
                            "{fname}: {} = {x} is invalid: must be 1 (singles) to 4 tyres per side",
                            v.name
                        ))
                    }
                },
                _ => {}
            }
        }
        let inp = self.model.inputs();
        self.commit(
            fname,
            Some(cfg),
            inp,
            &Assignments::of(VARIABLES, vrs, vals),
        )
    }

    /// Sets Boolean parameters: 0 is false, anything else true.
    pub fn set_boolean<T: Copy + Into<i64> + fmt::Display>(
        &mut self,
        fname: &str,
        vrs: &[u32],
        vals: &[T],
    ) -> Status {
        if self.element.is_some() {
            return self.load_set_boolean(fname, F::family(Type::Boolean), vrs, vals);
        }
        let mut stop = self.stop_on_wheel_lift;
        for (r, x) in vrs.iter().zip(vals.iter()) {
            let v = match self.row(fname, F::family(Type::Boolean), *r) {
                Ok(v) => v,
                Err(s) => return s,
            };
            if let Err(s) = self.settable(fname, v) {
                return s;
            }
            if let Slot::StopOnWheelLift = v.slot {
                stop = (*x).into() != 0;
            }
        }
        self.stop_on_wheel_lift = stop;
        Status::Ok
    }

    /// Validates and applies a new configuration and inputs at once; nothing changes on error.
    fn commit(
        &mut self,
        fname: &str,
        cfg: Option<FmuConfig>,
        inp: Inputs,
        what: &dyn fmt::Display,
    ) -> Status {
        // (Inputs alone: `set_inputs` validates them first and refuses with the same message.)
        if let Some(cfg) = &cfg {
            if let Err(e) = cfg.validate() {
                return self.error(format_args!("{fname}: {e}"));
            }
            if self.model_exchange && cfg.lift.contact != crate::vehicle::lift::Contact::Bilateral {
                return self.refuse_lift_in_me(fname, cfg);
            }
            if let Err(e) = inp.validate() {
                return self.error(format_args!("{fname}: {e}"));
            }
        }
        let config_changed = cfg.is_some();
        let result = match cfg {
            None => self.model.set_inputs(&inp),
            Some(cfg) => self.model.set_config_and_inputs(cfg, inp),
        };
        self.committed(fname, result, config_changed, what)
    }

    /// Model Exchange's refusal of unilateral contact, naming the parameter (magic_formula tyres
    /// with bilateral contact are continuous and run in Model Exchange).
    #[cold]
    #[inline(never)]
    fn refuse_lift_in_me(&self, fname: &str, cfg: &FmuConfig) -> Status {
        self.error(format_args!(
            "{fname}: contact = {} is invalid in Model Exchange: {}; instantiate the FMU for Co-Simulation",
            cfg.lift.contact.name(),
            super::plant::NO_ME_LIFT
        ))
    }

    /// The status of a change the model took (`result`), with the warnings it calls for. The core
    /// refuses a change that would make an output non-finite and keeps its state, so this only
    /// forwards and names the call and the value in the message. (The logging is out of line: what
    /// a master's every input change runs is a few tests.)
    #[inline]
    fn committed(
        &mut self,
        fname: &str,
        result: Result<(), crate::Error>,
        config_changed: bool,
        what: &dyn fmt::Display,
    ) -> Status {
        match result {
            Ok(()) => {
                self.me.derivatives = None;
                let status = self.warn_extrapolated(fname);
                let warned_config = self.warn_limits(fname, config_changed);
                if warned_config {
                    worst(status, Status::Warning)
                } else {
                    status
                }
            }
            Err(e) => self.refused(fname, e, what),
        }
    }

    /// The error status and message of a change the model refused.
    #[cold]
    #[inline(never)]
    pub(crate) fn refused(
        &mut self,
        fname: &str,
        e: crate::Error,
        what: &dyn fmt::Display,
    ) -> Status {
        match e {
            e @ crate::Error::NonFiniteOutput { .. } => {
                self.error(format_args!("{fname}: {what}: {e}"))
            }
            e => self.error(format_args!("{fname}: {e}")),
        }
    }
}
