//! Time, state and inputs of either model ([`PlantState`], with the wheel-lift model's discrete
//! state, [`LiftRecord`]; docs/model.md sections 5, 8.3 and 11.2): a snapshot, and setting it, which
//! restores the model bit for bit. The serialized FMU state carries it (`crate::fmu::serialize`).

use super::{drive_of, set_lift_inputs, FmuInputs, Inner, Plant, NX};
use crate::articulated;
use crate::vehicle::lift::{LiftSnapshot, Phase};
use crate::vehicle::ModelState;
use crate::Error;

/// Time, state and inputs of either model: enough to continue bit for bit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlantState {
    pub time: f64,
    /// The continuous states (the single unit's in x[0..6], the rest zero).
    pub x: [f64; NX],
    pub h_next: f64,
    pub inputs: FmuInputs,
    /// The wheel-lift model's discrete state (its psi and psi' are x[6] and x[7]); at rest in
    /// contact for the other models.
    pub lift: LiftRecord,
}

/// The wheel-lift model's state besides its continuous states, time and step: what an FMU state
/// carries for it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LiftRecord {
    pub phase: Phase,
    pub rolled_over: bool,
    pub lifts: u32,
    pub landings: u32,
    pub impact_energy_loss: f64,
}

impl Default for LiftRecord {
    fn default() -> Self {
        Self {
            phase: Phase::Contact,
            rolled_over: false,
            lifts: 0,
            landings: 0,
            impact_energy_loss: 0.0,
        }
    }
}

impl Plant {
    /// Time, state and inputs.
    pub fn snapshot(&self) -> PlantState {
        let mut x = [0.0; NX];
        let mut lift = LiftRecord::default();
        let (time, h_next) = match &self.inner {
            Inner::SingleUnitLift(m) => {
                let s = m.snapshot();
                x[..s.x.len()].copy_from_slice(&s.x);
                lift = LiftRecord {
                    phase: s.phase,
                    rolled_over: s.rolled_over,
                    lifts: s.lifts,
                    landings: s.landings,
                    impact_energy_loss: s.impact_energy_loss,
                };
                (s.time, s.h_next)
            }
            Inner::SingleUnit(m) => {
                let s = m.snapshot();
                x[..s.x.len()].copy_from_slice(&s.x);
                (s.time, s.h_next)
            }
            Inner::TractorSemitrailer(m) => {
                let s = m.snapshot();
                x = s.x;
                (s.time, s.h_next)
            }
        };
        PlantState {
            time,
            x,
            h_next,
            inputs: self.inputs,
            lift,
        }
    }

    /// Sets time, state and inputs; on error nothing changes. A snapshot restores the model bit
    /// for bit.
    pub fn set_plant_state(&mut self, s: &PlantState) -> Result<(), Error> {
        s.inputs.validate()?;
        match &mut self.inner {
            Inner::SingleUnit(m) => {
                let mut x = [0.0; 6];
                x.copy_from_slice(&s.x[..6]);
                m.set_state(&ModelState {
                    time: s.time,
                    x,
                    h_next: s.h_next,
                    inputs: s.inputs.unit,
                })?
            }
            Inner::TractorSemitrailer(m) => m.set_state(&articulated::ModelState {
                time: s.time,
                x: s.x,
                h_next: s.h_next,
                inputs: s.inputs.articulated(self.config.compartment_fills),
            })?,
            Inner::SingleUnitLift(m) => {
                let before = m.clone();
                set_lift_inputs(m, &s.inputs.unit)
                    .and_then(|()| {
                        let mut x = [0.0; 8];
                        x.copy_from_slice(&s.x[..8]);
                        m.restore(&LiftSnapshot {
                            time: s.time,
                            x,
                            phase: s.lift.phase,
                            drive: drive_of(&s.inputs.unit),
                            h_next: s.h_next,
                            rolled_over: s.lift.rolled_over,
                            lifts: s.lift.lifts,
                            landings: s.lift.landings,
                            impact_energy_loss: s.lift.impact_energy_loss,
                        })
                    })
                    .inspect_err(|_| *m = before)?
            }
        }
        self.inputs = s.inputs;
        Ok(())
    }
}
