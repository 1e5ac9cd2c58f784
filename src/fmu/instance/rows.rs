//! The rows a value reference names, with the bad-input rules of value references (README, section
//! "The FMU"): an unknown reference, one of another type family, or a variable not settable in the
//! current state is refused before anything changes, with an error naming the variable and the
//! function to use. The rows themselves point into the core (`super::super::variables`,
//! docs/model.md sections 2-8).

use super::serialize::{FmiState, Phase};
use super::variables::{Causality, Slot, Type, Variability, Variable};
use super::{extra, Core, Extra, Face, Status};

impl<F: Face> Core<F> {
    /// The row of `vr` if it exists and is served by the family `fam` (`F::family`).
    #[inline]
    pub(crate) fn row(&self, fname: &str, fam: &str, vr: u32) -> Result<&'static Variable, Status> {
        // The per-step case (a row of the table in the family asked for) without the refusals'
        // formatting; everything else, by the rules below.
        if extra::<F>(vr).is_none() {
            if let Some(v) = self.table().get(vr as usize) {
                let f = F::family(v.ty);
                // Same literal first (no memcmp on the per-step path), then by content.
                if std::ptr::eq(f, fam) || f == fam {
                    return Ok(v);
                }
            }
        }
        self.row_refused(fname, fam, vr)
    }

    /// [`Core::row`]'s refusals (and the rows it did not take on its fast path).
    #[cold]
    #[inline(never)]
    fn row_refused(&self, fname: &str, fam: &str, vr: u32) -> Result<&'static Variable, Status> {
        // LiquidLoad has no event indicators: of the face's extra variables only `time`.
        let load = self.element.is_some();
        if let Some(e) = extra::<F>(vr).filter(|e| !load || *e == Extra::Time) {
            return Err(self.refuse(format_args!(
                "{fname}: value reference = {vr} ({}) is invalid: the variable is a {}, use {}Get{}",
                e.name(),
                F::element(Type::Real),
                F::PREFIX,
                F::family(Type::Real)
            )));
        }
        let table = self.table();
        let Some(v) = table.get(vr as usize) else {
            let extras: String = F::EXTRA
                .iter()
                .filter(|(_, e)| !load || *e == Extra::Time)
                .map(|(r, e)| format!(" or {r} ({})", e.name()))
                .collect();
            return Err(self.refuse(format_args!(
                "{fname}: value reference = {vr} is invalid: must be < {}{extras} (unknown variable)",
                table.len()
            )));
        };
        let f = F::family(v.ty);
        // Same literal first (no memcmp on the per-step path), then by content.
        if !(std::ptr::eq(f, fam) || f == fam) {
            return Err(self.refuse(format_args!(
                "{fname}: value reference = {vr} ({}) is invalid: the variable is a {}, use {}Get/Set{f}",
                v.name,
                F::element(v.ty),
                F::PREFIX
            )));
        }
        Ok(v)
    }

    /// Whether `v` may be set now: inputs always; parameters before the end of initialization;
    /// tunable parameters also in Step Mode and Event Mode, no parameter in Continuous-Time Mode;
    /// outputs and derivatives never.
    #[inline]
    pub(crate) fn settable(&self, fname: &str, v: &Variable) -> Result<(), Status> {
        // Inputs always (the per-step case).
        if v.causality == Causality::Input {
            Ok(())
        } else {
            self.settable_by_phase(fname, v)
        }
    }

    /// [`Core::settable`] for every causality.
    #[cold]
    #[inline(never)]
    fn settable_by_phase(&self, fname: &str, v: &Variable) -> Result<(), Status> {
        let phase = self.state.phase();
        match (v.causality, v.variability) {
            (Causality::Output | Causality::Local | Causality::CalculatedParameter, _) => Err(self.refuse(format_args!(
                "{fname}: {} is invalid to set: it is {}",
                v.name,
                match v.slot {
                    Slot::Derivative(_) => "a state derivative",
                    Slot::State(_) => "a continuous state (set with the continuous states of Model Exchange)",
                    Slot::Payload(_) => "a calculated parameter",
                    _ => "an output",
                }
            ))),
            (Causality::Parameter, _) if phase == Phase::ContinuousTime => Err(self.refuse(format_args!(
                "{fname}: {} is invalid to set in state {}: parameters change only in event mode",
                v.name,
                self.state.name()
            ))),
            (Causality::Parameter, Variability::Fixed) if phase != Phase::Setup => {
                Err(self.refuse(format_args!(
                    "{fname}: {} is invalid to set in state {}: it is a fixed parameter, settable only before {}ExitInitializationMode",
                    v.name,
                    self.state.name(),
                    F::PREFIX
                )))
            }
            _ => Ok(()),
        }
    }
}
