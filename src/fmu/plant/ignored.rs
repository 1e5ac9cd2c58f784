//! The parameters of the FMU's configuration that the chosen vehicle does not use (the single
//! unit's `vehicle.*` and `tank_length` with `vehicle = tractor_semitrailer`, the
//! tractor-semitrailer's `tractor.*`, `semitrailer.*` and `compartment_fills` with `vehicle =
//! single_unit`; docs/model.md section 8.9) and the Magic Formula's parameters with linear tyres
//! (docs/model.md section 11.1): the message of the end of initialization that names them ignored.

use super::config::{CompartmentFills, FmuConfig, VehicleKind, ARTICULATED_FIELDS, TRUCK_FIELDS};
use crate::params::ModelConfig;
use crate::tyre::Tyres;

/// The parameters of one vehicle that the other does not use, for the message that names them
/// ignored: the single unit's `vehicle.*` (set explicitly) and `tank_length` (other than its
/// start), or the tractor-semitrailer's `tractor.*` and `semitrailer.*` (set explicitly) and
/// `compartment_fills = individual`; and the Magic Formula's `road_friction` and
/// `tyres_per_side.*` (other than their starts) with `tyres = linear`, and `tyres_per_side.*`
/// with the tractor-semitrailer's Magic Formula tyres (its axle groups have their own counts).
pub struct Ignored<'a>(&'a FmuConfig);

impl Ignored<'_> {
    /// Whether there is any.
    pub fn any(&self) -> bool {
        self.each(&mut |_, _, _| {}) | self.each_tyre(&mut |_, _| {})
    }

    /// Calls `f` with each Magic Formula parameter's name and value that linear tyres ignore;
    /// true if there was one.
    fn each_tyre(&self, f: &mut dyn FnMut(&'static str, String)) -> bool {
        let (lift, start) = (&self.0.lift, crate::vehicle::lift::LiftConfig::default());
        if lift.tyres != Tyres::Linear {
            return false;
        }
        let mut any = false;
        if lift.road_friction.to_bits() != start.road_friction.to_bits() {
            any = true;
            f(
                "road_friction",
                crate::params::Num(lift.road_friction).to_string(),
            );
        }
        any | self.each_tyre_count(&mut |name, v| f(name, v))
    }

    /// Calls `f` with each of the single unit's `tyres_per_side.*` set other than its start; true
    /// if there was one.
    fn each_tyre_count(&self, f: &mut dyn FnMut(&'static str, String)) -> bool {
        let (t, t0) = (
            self.0.lift.tyres_per_side,
            crate::vehicle::lift::LiftConfig::default().tyres_per_side,
        );
        let mut any = false;
        for (name, v, v0) in [
            ("tyres_per_side.front", t.front, t0.front),
            ("tyres_per_side.rear", t.rear, t0.rear),
        ] {
            if v != v0 {
                any = true;
                f(name, v.to_string());
            }
        }
        any
    }

    /// Calls `f` with each ignored parameter's name and value; true if there was one.
    fn each(&self, f: &mut dyn FnMut(&'static str, &'static str, String)) -> bool {
        let c = self.0;
        let mut any = false;
        match c.vehicle {
            VehicleKind::TractorSemitrailer => {
                for (i, t) in TRUCK_FIELDS.iter().enumerate() {
                    if c.vehicle_set & (1 << i) != 0 {
                        any = true;
                        f(
                            "vehicle.",
                            t.name,
                            crate::params::Num((t.get)(&c.model.truck)).to_string(),
                        );
                    }
                }
                if c.model.tank_length.to_bits() != ModelConfig::default().tank_length.to_bits() {
                    any = true;
                    f(
                        "",
                        "tank_length",
                        crate::params::Num(c.model.tank_length).to_string(),
                    );
                }
                // Its Magic Formula tyres have the axle groups' own counts (docs/model.md 11.4);
                // with linear tyres `each_tyre` names these.
                if c.lift.tyres != Tyres::Linear {
                    any |= self.each_tyre_count(&mut |name, v| f("", name, v));
                }
            }
            VehicleKind::SingleUnit => {
                for (i, a) in ARTICULATED_FIELDS.iter().enumerate() {
                    if c.articulated_set & (1 << i) != 0 {
                        any = true;
                        f(
                            "",
                            a.name(),
                            crate::params::Num(a.get(&c.articulated)).to_string(),
                        );
                    }
                }
                if c.compartment_fills == CompartmentFills::Individual {
                    any = true;
                    f("", "compartment_fills", "individual".to_string());
                }
            }
        }
        any
    }
}

impl std::fmt::Display for Ignored<'_> {
    /// `vehicle = tractor_semitrailer does not use vehicle.roll_stiffness = 2000000, ...: ignored`.
    /// With linear tyres and Magic Formula parameters set, `tyres = linear does not use
    /// road_friction = 0.5 (the Magic Formula's parameters): ignored` follows, after "; " when
    /// both are said.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let mut list = String::new();
        let vehicles = self.each(&mut |prefix, name, value| {
            let sep = if list.is_empty() { "" } else { ", " };
            list.push_str(&format!("{sep}{prefix}{name} = {value}"));
        });
        if vehicles {
            let (vehicle, whose) = match self.0.vehicle {
                VehicleKind::TractorSemitrailer => ("tractor_semitrailer", "the single unit's"),
                VehicleKind::SingleUnit => ("single_unit", "the tractor-semitrailer's"),
            };
            write!(
                f,
                "vehicle = {vehicle} does not use {list} ({whose} parameters): ignored"
            )?;
        }
        let mut tyres = String::new();
        if self.each_tyre(&mut |name, value| {
            let sep = if tyres.is_empty() { "" } else { ", " };
            tyres.push_str(&format!("{sep}{name} = {value}"));
        }) {
            let sep = if vehicles { "; " } else { "" };
            write!(
                f,
                "{sep}tyres = linear does not use {tyres} (the Magic Formula's parameters): ignored"
            )?;
        }
        Ok(())
    }
}

impl FmuConfig {
    /// The parameters the chosen vehicle does not use (see [`Ignored`]).
    pub fn ignored(&self) -> Ignored<'_> {
        Ignored(self)
    }
}
