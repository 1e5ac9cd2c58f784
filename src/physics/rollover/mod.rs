//! Rollover thresholds: the quasi-static and improved quasi-static roll-plane methods of the
//! tractor tank-semitrailer (docs/model.md section 3), and the dynamic thresholds in steer
//! manoeuvres with the single unit's steady-turn equivalent (docs/model.md section 9).

pub mod dynamic;
pub mod quasi_static;
