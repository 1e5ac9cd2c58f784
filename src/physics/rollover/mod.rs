//! Rollover thresholds (docs/model.md section 3): the quasi-static and improved quasi-static
//! roll-plane methods of the tractor tank-semitrailer.

pub mod quasi_static;
