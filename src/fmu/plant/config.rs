//! The FMU's configuration ([`FmuConfig`]): the single unit's [`ModelConfig`] plus the fixed
//! parameters `vehicle` and `compartment_fills`, the parameter `preset` (docs/model.md sections
//! 3, 5 and 8.10) and the tractor-semitrailer's own parameters; the `vehicle.*` rows
//! ([`TRUCK_FIELDS`]) and the `tractor.*` and `semitrailer.*` rows ([`ARTICULATED_FIELDS`]), an
//! explicitly set one overriding the preset; validation for the chosen vehicle (docs/limits.md);
//! and the map onto the tractor-semitrailer's [`ArticulatedConfig`] (docs/model.md section 8.9).

use std::ops::{Deref, DerefMut};

use crate::articulated::{ArticulatedConfig, ArticulatedParams, YawPlaneParams, YAW_FIELDS};
use crate::params::{ModelConfig, ParamError, Preset, TruckParams};
use crate::quasi_static::ROLL_FIELDS;
use crate::tyre::Tyres;
use crate::vehicle::lift::{Contact, LiftConfig};

/// The fixed parameter `vehicle`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum VehicleKind {
    /// The paper's single-unit tank truck (docs/model.md section 5).
    #[default]
    SingleUnit,
    /// The tractor tank-semitrailer (docs/model.md section 8).
    TractorSemitrailer,
}

impl VehicleKind {
    pub const ALL: [VehicleKind; 2] = [VehicleKind::SingleUnit, VehicleKind::TractorSemitrailer];
    pub const fn name(self) -> &'static str {
        match self {
            VehicleKind::SingleUnit => "single_unit",
            VehicleKind::TractorSemitrailer => "tractor_semitrailer",
        }
    }
    pub const fn description(self) -> &'static str {
        match self {
            VehicleKind::SingleUnit => "the single-unit tank truck (docs/model.md section 5; parameters vehicle.*, defaults from preset)",
            VehicleKind::TractorSemitrailer => "the tractor tank-semitrailer (docs/model.md section 8; the semitrailer of preset, four compartments)",
        }
    }
    /// The FMI value (1-based position in [`VehicleKind::ALL`]).
    pub const fn code(self) -> i32 {
        match self {
            VehicleKind::SingleUnit => 1,
            VehicleKind::TractorSemitrailer => 2,
        }
    }
    pub fn from_code(code: i32) -> Option<Self> {
        Self::ALL.iter().copied().find(|v| v.code() == code)
    }
}

/// The fixed parameter `compartment_fills`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CompartmentFills {
    /// Every compartment follows the input `fill`.
    #[default]
    Common,
    /// Compartment k follows the input `fill_k`.
    Individual,
}

impl CompartmentFills {
    pub const ALL: [CompartmentFills; 2] = [CompartmentFills::Common, CompartmentFills::Individual];
    pub const fn name(self) -> &'static str {
        match self {
            CompartmentFills::Common => "common",
            CompartmentFills::Individual => "individual",
        }
    }
    pub const fn description(self) -> &'static str {
        match self {
            CompartmentFills::Common => "every compartment follows the input fill",
            CompartmentFills::Individual => "compartment k follows the input fill_k (tractor_semitrailer; the single unit's one tank follows fill)",
        }
    }
    pub const fn code(self) -> i32 {
        match self {
            CompartmentFills::Common => 1,
            CompartmentFills::Individual => 2,
        }
    }
    pub fn from_code(code: i32) -> Option<Self> {
        Self::ALL.iter().copied().find(|v| v.code() == code)
    }
}

/// A field of the single unit's [`TruckParams`] behind a `vehicle.*` parameter: its name (after
/// `vehicle.`), read and write.
pub struct TruckField {
    pub name: &'static str,
    pub get: fn(&TruckParams) -> f64,
    pub set: fn(&mut TruckParams, f64),
}

macro_rules! truck_fields {
    ($($f:ident),* $(,)?) => {
        [$(TruckField {
            name: stringify!($f),
            get: |t: &TruckParams| t.$f,
            set: |t: &mut TruckParams, v: f64| t.$f = v,
        }),*]
    };
}

/// The `vehicle.*` parameters, in the order of their value references (bit `i` of
/// [`FmuConfig::vehicle_set`] is field `i`).
pub const TRUCK_FIELDS: [TruckField; 15] = truck_fields![
    sprung_mass,
    unsprung_mass,
    front_axle_distance,
    rear_axle_distance,
    roll_inertia,
    roll_yaw_inertia,
    yaw_inertia,
    roll_stiffness,
    roll_damping,
    sprung_cg_height,
    roll_axis_height,
    unsprung_cg_height,
    track_width,
    front_cornering_stiffness,
    rear_cornering_stiffness,
];

/// The FMU's configuration: the single unit's plus the choice of vehicle, of fills and of the
/// parameter preset, and the tractor-semitrailer's own parameters.
///
/// The preset sets the defaults of both vehicles and an explicitly set `vehicle.*`, `tractor.*` or
/// `semitrailer.*` parameter overrides them, whatever order the two are set in: `model.truck` and
/// `articulated` always hold the values in force (the preset's for each field not set, the set
/// value otherwise), `vehicle_set` and `articulated_set` which fields were set. As in a vehicle
/// file of `tanker --vehicle-file`, the tractor-semitrailer's yaw-plane fields not set follow its
/// roll plane in force (`YawPlaneParams::for_vehicle`, docs/model.md section 8).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FmuConfig {
    pub model: ModelConfig,
    pub vehicle: VehicleKind,
    pub compartment_fills: CompartmentFills,
    /// The parameter `preset`.
    pub preset: Preset,
    /// Bit `i`: the `vehicle.*` parameter [`TRUCK_FIELDS`]`[i]` was set explicitly.
    pub vehicle_set: u16,
    /// The tractor-semitrailer's parameters in force (its `roll.liquid_density` is not used: the
    /// cargo is the FMU's `liquid_density`, [`articulated_config`]).
    pub articulated: ArticulatedParams,
    /// Bit `i`: row `i` of [`ARTICULATED_FIELDS`] (`tractor.*`, `semitrailer.*`) was set
    /// explicitly.
    pub articulated_set: u64,
    /// The wheel-lift options `contact`, `tyres`, `road_friction`, `tyres_per_side.front` and
    /// `tyres_per_side.rear` (docs/model.md section 11; defaults: section 5's model).
    pub lift: LiftConfig,
}

/// A row of the tractor-semitrailer's parameters: of its roll plane
/// (`crate::quasi_static::ROLL_FIELDS`) or of its yaw plane (`crate::articulated::YAW_FIELDS`).
#[derive(Clone, Copy)]
pub enum ArticulatedField {
    Roll(usize),
    Yaw(usize),
}

/// Number of `tractor.*` and `semitrailer.*` parameters.
pub const N_ARTICULATED_FIELDS: usize = ROLL_FIELDS.len() + YAW_FIELDS.len();

/// The `tractor.*` and `semitrailer.*` parameters in the order of their value references (bit `i`
/// of [`FmuConfig::articulated_set`] is row `i`): the roll plane's rows, then the yaw plane's.
pub const ARTICULATED_FIELDS: [ArticulatedField; N_ARTICULATED_FIELDS] = {
    let mut a = [ArticulatedField::Roll(0); N_ARTICULATED_FIELDS];
    let mut i = 0;
    while i < N_ARTICULATED_FIELDS {
        a[i] = if i < ROLL_FIELDS.len() {
            ArticulatedField::Roll(i)
        } else {
            ArticulatedField::Yaw(i - ROLL_FIELDS.len())
        };
        i += 1;
    }
    a
};

impl ArticulatedField {
    /// The interface name (`semitrailer.k_f3`).
    pub const fn name(self) -> &'static str {
        match self {
            ArticulatedField::Roll(i) => ROLL_FIELDS[i].name,
            ArticulatedField::Yaw(i) => YAW_FIELDS[i].name,
        }
    }
    /// The unit (the FMU's spelling).
    pub const fn unit(self) -> &'static str {
        match self {
            ArticulatedField::Roll(i) => ROLL_FIELDS[i].unit,
            ArticulatedField::Yaw(i) => YAW_FIELDS[i].unit,
        }
    }
    /// How the value is checked.
    pub const fn rule(self) -> crate::params::Rule {
        match self {
            ArticulatedField::Roll(i) => ROLL_FIELDS[i].rule,
            ArticulatedField::Yaw(i) => YAW_FIELDS[i].rule,
        }
    }
    /// The one-line description.
    pub const fn description(self) -> &'static str {
        match self {
            ArticulatedField::Roll(i) => ROLL_FIELDS[i].description,
            ArticulatedField::Yaw(i) => YAW_FIELDS[i].description,
        }
    }
    /// The value in `p`.
    pub fn get(self, p: &ArticulatedParams) -> f64 {
        match self {
            ArticulatedField::Roll(i) => (ROLL_FIELDS[i].get)(&p.roll),
            ArticulatedField::Yaw(i) => (YAW_FIELDS[i].get)(&p.yaw),
        }
    }
    fn set(self, p: &mut ArticulatedParams, v: f64) {
        match self {
            ArticulatedField::Roll(i) => (ROLL_FIELDS[i].set)(&mut p.roll, v),
            ArticulatedField::Yaw(i) => (YAW_FIELDS[i].set)(&mut p.yaw, v),
        }
    }
}

impl FmuConfig {
    /// Chooses the preset: every `vehicle.*`, `tractor.*` and `semitrailer.*` parameter not set
    /// explicitly takes its value.
    pub fn set_preset(&mut self, preset: Preset) {
        self.preset = preset;
        let t = preset.truck();
        for (i, f) in TRUCK_FIELDS.iter().enumerate() {
            if self.vehicle_set & (1 << i) == 0 {
                (f.set)(&mut self.model.truck, (f.get)(&t));
            }
        }
        self.refresh_articulated();
    }

    /// Sets the `vehicle.*` parameter [`TRUCK_FIELDS`]`[i]` explicitly: the preset no longer
    /// decides it.
    pub fn set_truck_field(&mut self, i: usize, v: f64) {
        (TRUCK_FIELDS[i].set)(&mut self.model.truck, v);
        self.vehicle_set |= 1 << i;
    }

    /// Sets the `tractor.*` or `semitrailer.*` parameter [`ARTICULATED_FIELDS`]`[i]` explicitly:
    /// the preset no longer decides it (and a yaw-plane field no longer follows the roll plane).
    pub fn set_articulated_field(&mut self, i: usize, v: f64) {
        ARTICULATED_FIELDS[i].set(&mut self.articulated, v);
        self.articulated_set |= 1 << i;
        self.refresh_articulated();
    }

    /// The tractor-semitrailer in force: the preset's roll plane with the fields set, then the
    /// yaw plane that follows it (`YawPlaneParams::for_vehicle`) with the fields set.
    fn refresh_articulated(&mut self) {
        let mut p = ArticulatedParams::preset(self.preset);
        let keep = |p: &mut ArticulatedParams, this: &Self, roll: bool| {
            for (i, f) in ARTICULATED_FIELDS.iter().enumerate() {
                if matches!(f, ArticulatedField::Roll(_)) == roll
                    && this.articulated_set & (1 << i) != 0
                {
                    f.set(p, f.get(&this.articulated));
                }
            }
        };
        keep(&mut p, self, true);
        p.yaw = YawPlaneParams::for_vehicle(&p.roll);
        keep(&mut p, self, false);
        self.articulated = p;
    }

    /// Whether the single unit runs the wheel-lift model ([`LiftModel`]): the options differ from
    /// section 5's (bilateral contact, linear tyres).
    ///
    /// [`LiftModel`]: crate::vehicle::lift::LiftModel
    pub fn uses_lift_model(&self) -> bool {
        self.vehicle == VehicleKind::SingleUnit
            && (self.lift.contact != Contact::Bilateral || self.lift.tyres != Tyres::Linear)
    }

    /// Validates the configuration for the chosen vehicle, an error naming the FMU's variable:
    /// the common parameters, both vehicles' own parameters (a value outside a variable's range is
    /// refused whether or not the vehicle uses it), and the limits that tie the tank and speed to
    /// the chosen vehicle (the single unit's track, or the semitrailer's `semitrailer.t_3`).
    pub fn validate(&self) -> Result<(), ParamError> {
        match self.vehicle {
            VehicleKind::SingleUnit => {
                self.model.validate()?;
                self.lift.validate()?;
                if self.uses_lift_model() && self.model.mode == crate::Mode::Tank {
                    return Err(ParamError::new(
                        "mode",
                        f64::from(self.model.mode.code()),
                        "contact = unilateral and tyres = magic_formula need mode vehicle or roll_plane (tank does not roll)",
                    ));
                }
                self.articulated.validate()
            }
            VehicleKind::TractorSemitrailer => {
                self.model.validate_values()?;
                self.lift.validate()?;
                if self.lift.contact != Contact::Bilateral {
                    return Err(ParamError::new(
                        "contact",
                        f64::from(self.lift.contact.code()),
                        "unilateral contact is built for the single unit only so far (docs/model.md 11.2): with vehicle = tractor_semitrailer contact must be 1 (bilateral)",
                    ));
                }
                let a = articulated_config(self);
                let names = match self.model.tank_preset {
                    Some(_) => ("tank", "tank"),
                    None => ("tank_half_width", "tank_half_height"),
                };
                a.vehicle.validate()?;
                a.vehicle.roll.check_tank(&a.tank, names)?;
                a.validate()
            }
        }
    }

    /// The warning limits of docs/limits.md the configuration breaks, with the chosen vehicle's
    /// masses, track and tank (the single unit's, or the tractor-semitrailer's:
    /// `ArticulatedConfig::warnings`).
    pub fn warnings(&self) -> Vec<crate::params::Breach> {
        match self.vehicle {
            VehicleKind::SingleUnit => self.model.warnings(),
            VehicleKind::TractorSemitrailer => articulated_config(self).warnings(),
        }
    }
}

impl Deref for FmuConfig {
    type Target = ModelConfig;
    fn deref(&self) -> &ModelConfig {
        &self.model
    }
}

impl DerefMut for FmuConfig {
    fn deref_mut(&mut self) -> &mut ModelConfig {
        &mut self.model
    }
}

/// The articulated model's configuration under the FMU's parameters (see the module doc).
pub fn articulated_config(c: &FmuConfig) -> ArticulatedConfig {
    let m = &c.model;
    let mut a = ArticulatedConfig {
        mode: m.mode,
        tank: m.section(),
        liquid: m.liquid,
        pendulum_source: m.pendulum_source,
        slosh_damping_ratio: m.slosh_damping_ratio,
        speed: m.speed,
        steering_ratio: m.steering_ratio,
        solver: m.solver,
        vehicle: c.articulated,
        ..ArticulatedConfig::default()
    };
    // The semitrailer's tank is its own (`semitrailer.tank_length` and the compartments); the
    // liquid is the FMU's `liquid_density` (the preset chooses the vehicle, not its cargo).
    a.vehicle.roll.liquid_density = m.liquid_density;
    // The tyres and the road (docs/model.md 11.4); the axle groups' tyre counts are the core's
    // defaults (`tyres_per_side.*` are the single unit's two axles).
    a.tyres = crate::articulated::AxleTyres {
        tyres: c.lift.tyres,
        road_friction: c.lift.road_friction,
        ..crate::articulated::AxleTyres::default()
    };
    a
}
