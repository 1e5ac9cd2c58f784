//! The model behind an FMU instance: the single-unit truck (docs/model.md section 5) or the tractor
//! tank-semitrailer (docs/model.md section 8), chosen by the fixed parameter `vehicle`, behind one
//! type with the methods the instance needs (configuration and inputs with rollback, step, outputs
//! by the table's index, state get/set, time). No equations live here: both models are the core's.
//!
//! The FMU's configuration is the single unit's [`ModelConfig`] plus `vehicle`,
//! `compartment_fills` and `preset`; its inputs are the single unit's plus `fill_1`..`fill_4`.
//! `preset` (`paper`, `typical`: docs/model.md sections 3, 5 and 8.10) gives the single unit's
//! `vehicle.*` parameters their defaults, which an explicitly set `vehicle.*` parameter overrides
//! ([`FmuConfig::set_preset`]). For the tractor-semitrailer the configuration maps onto
//! [`ArticulatedConfig`] (the preset's semitrailer, `ArticulatedParams::preset`) in
//! [`articulated_config`]: mode, liquid, pendulum_source, tank (or the custom axes), liquid_density,
//! slosh_damping_ratio, speed, steering_ratio and solver apply; `tank_length` and the truck's
//! `vehicle.*` parameters apply to the single unit only (the semitrailer's tank is the preset's,
//! 12 m in four compartments).
//!
//! The wheel-lift options `contact`, `tyres`, `road_friction` and `tyres_per_side.*` (docs/model.md
//! section 11; [`FmuConfig::lift`]) choose, for the single unit, the core's [`LiftModel`] (form (b),
//! the rigid-contact hybrid) in place of section 5's [`vehicle::Model`] when they differ from
//! section 5's (bilateral contact, linear tyres); with their defaults nothing changes. Model
//! Exchange takes the wheel-lift model with bilateral contact only (`tyres = magic_formula`: no
//! lift, no new state, section 5's six states; [`Plant::set_me_state`]). The
//! tractor-semitrailer has no wheel-lift model yet: [`FmuConfig::validate`] refuses the options
//! for it, by name, rather than ignore them (a host asking for the run through the lift would
//! otherwise read section 8's bilateral numbers as if they were that).
//!
//! The outputs table [`OUTPUTS`] lists the single unit's outputs (in their order, so that their
//! value references keep their meaning) and then the tractor-semitrailer's per-body, per-axle and
//! per-compartment ones; each row reads one value from either model and says in its description
//! what it reads for the other vehicle.

use std::ops::{Deref, DerefMut};

use crate::articulated::{
    self, equations::idx as aidx, ArticulatedConfig, ArticulatedParams, YawPlaneParams, YAW_FIELDS,
};
use crate::outputs::{flag, OutputType};
use crate::params::{check_fraction, ModelConfig, ParamError, Preset, TruckParams};
use crate::pendulum::PendulumParams;
use crate::quasi_static::{N_COMPARTMENTS, ROLL_FIELDS};
use crate::tyre::Tyres;
use crate::vehicle::lift::{
    Contact, Drive, LiftConfig, LiftModel, LiftOutputs, LiftSnapshot, Phase, LIFT_OUTPUTS,
};
use crate::vehicle::{self, ModelState, State};
use crate::Error;

use super::structure::{
    ARTICULATED_STATE, N_BOUND_INDICATORS, N_EVENT_INDICATORS, N_STATES, N_UNIT_STATES,
};

/// Number of continuous states a [`PlantState`] holds (the articulated model's 24; the single unit
/// uses the first 6).
pub const NX: usize = articulated::equations::NX;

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

/// The parameters of one vehicle that the other does not use, for the message that names them
/// ignored: the single unit's `vehicle.*` (set explicitly) and `tank_length` (other than its
/// start), or the tractor-semitrailer's `tractor.*` and `semitrailer.*` (set explicitly) and
/// `compartment_fills = individual`; and the Magic Formula's `road_friction` and
/// `tyres_per_side.*` (other than their starts) with `tyres = linear`.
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
        let (t, t0) = (lift.tyres_per_side, start.tyres_per_side);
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
    pub fn uses_lift_model(&self) -> bool {
        self.vehicle == VehicleKind::SingleUnit
            && (self.lift.contact != Contact::Bilateral || self.lift.tyres != Tyres::Linear)
    }

    /// The parameters the chosen vehicle does not use (see [`Ignored`]).
    pub fn ignored(&self) -> Ignored<'_> {
        Ignored(self)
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
                if self.lift.tyres != Tyres::Linear {
                    return Err(ParamError::new(
                        "tyres",
                        f64::from(self.lift.tyres.code()),
                        "magic_formula tyres are built for the single unit only so far (docs/model.md 11.1): with vehicle = tractor_semitrailer tyres must be 1 (linear)",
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

/// The FMU's inputs: the single unit's plus one fill per compartment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FmuInputs {
    pub unit: vehicle::Inputs,
    /// `fill_1`..`fill_4`, front to rear [-].
    pub fills: [f64; N_COMPARTMENTS],
}

impl Default for FmuInputs {
    /// The single unit's defaults; every `fill_k` starts at `fill`'s start.
    fn default() -> Self {
        let unit = vehicle::Inputs::default();
        Self {
            unit,
            fills: [unit.fill; N_COMPARTMENTS],
        }
    }
}

impl Deref for FmuInputs {
    type Target = vehicle::Inputs;
    fn deref(&self) -> &vehicle::Inputs {
        &self.unit
    }
}

impl DerefMut for FmuInputs {
    fn deref_mut(&mut self) -> &mut vehicle::Inputs {
        &mut self.unit
    }
}

impl FmuInputs {
    /// Validates every input, `fill_1`..`fill_4` included whether or not the vehicle reads them
    /// (an error names the variable, the value and the limit).
    pub fn validate(&self) -> Result<(), ParamError> {
        self.unit.validate()?;
        for (k, f) in self.fills.iter().enumerate() {
            check_fraction(articulated::model::FILL_NAMES[k], *f)?;
        }
        Ok(())
    }

    /// The articulated model's inputs under `fills`.
    pub fn articulated(&self, fills: CompartmentFills) -> articulated::Inputs {
        articulated::Inputs {
            steer: self.unit.steer,
            a_y: self.unit.a_y,
            fills: match fills {
                CompartmentFills::Common => [self.unit.fill; N_COMPARTMENTS],
                CompartmentFills::Individual => self.fills,
            },
        }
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
    a
}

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

/// The single unit's wheel-lift model's outputs: section 5's rows as that model gives them
/// (`unit`) and its own (`lift`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LiftView {
    pub unit: vehicle::Outputs,
    pub lift: LiftOutputs,
}

impl LiftView {
    /// The view of `m` at its time and state ([`LiftModel::unit_outputs`] and
    /// [`LiftModel::outputs`]).
    pub fn of(m: &LiftModel) -> Self {
        Self {
            unit: m.unit_outputs(),
            lift: m.outputs(),
        }
    }
}

/// The articulated model's outputs and the few values the single unit's rows need besides them.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ArticulatedView {
    pub outputs: articulated::Outputs,
    /// Pendulum rate of compartment 1 [rad/s].
    pub pendulum_rate_1: f64,
    /// Vertical force of the liquid on the tank [N] (the articulated model's, all compartments).
    pub slosh_force_vertical: f64,
    /// Linear slosh frequency of compartment 1 [Hz] (0 without its slosh degree of freedom).
    pub slosh_frequency_1: f64,
}

impl ArticulatedView {
    /// The view of the articulated model `m` at its time and state (what the FMU's rows read; the
    /// CSV of `tanker simulate --vehicle tractor-semitrailer` writes the same).
    pub fn of(m: &articulated::Model) -> Self {
        let cs = &m.bodies().compartments;
        let outputs = m.outputs();
        ArticulatedView {
            outputs,
            pendulum_rate_1: m.state()[aidx::TH_DOT],
            slosh_force_vertical: outputs.slosh_force_vertical,
            slosh_frequency_1: if cs[0].active {
                cs[0].pendulum.frequency_hz()
            } else {
                0.0
            },
        }
    }
}

/// The outputs of either model, with the fields the instance reads directly.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlantOutputs {
    /// Some axle's wheels lifted (abs(LTR) >= 1 on any axle of the vehicle).
    pub wheel_lift: bool,
    /// The load-transfer ratio (for the tractor-semitrailer: the axle value of largest magnitude).
    pub load_transfer_ratio: f64,
    pub valid: bool,
    /// The first limit of docs/limits.md the single unit breaks (None for the tractor-semitrailer).
    pub invalid: Option<crate::params::Breach>,
    pub model: Outputs,
}

/// The outputs of the model in use.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Outputs {
    SingleUnit(vehicle::Outputs),
    TractorSemitrailer(ArticulatedView),
    /// The single unit's wheel-lift model.
    SingleUnitLift(LiftView),
}

impl PlantOutputs {
    /// Output `i` of [`OUTPUTS`] (NaN past the end).
    #[inline]
    pub fn value(&self, i: usize) -> f64 {
        match (OUTPUTS.get(i), &self.model) {
            (Some(r), Outputs::SingleUnit(o)) => (r.single_unit)(o),
            (Some(r), Outputs::TractorSemitrailer(o)) => (r.tractor_semitrailer)(o),
            (Some(r), Outputs::SingleUnitLift(o)) => (r.single_unit_lift)(o),
            (None, _) => f64::NAN,
        }
    }

    /// Every output of [`OUTPUTS`], in its order (Booleans as 0 or 1).
    pub fn values(&self) -> [f64; N_OUTPUTS] {
        std::array::from_fn(|i| self.value(i))
    }
}

/// One output of the FMU: its name, unit, type and description and what it reads from each model.
pub struct OutputRow {
    pub name: &'static str,
    pub unit: Option<&'static str>,
    pub ty: OutputType,
    pub description: &'static str,
    pub single_unit: fn(&vehicle::Outputs) -> f64,
    pub tractor_semitrailer: fn(&ArticulatedView) -> f64,
    /// What it reads from the single unit's wheel-lift model.
    pub single_unit_lift: fn(&LiftView) -> f64,
}

/// `a` followed by `b`, at compile time.
macro_rules! concat_str {
    ($a:expr, $b:expr) => {{
        const A: &str = $a;
        const B: &str = $b;
        const BYTES: [u8; A.len() + B.len()] = {
            let mut out = [0u8; A.len() + B.len()];
            let (a, b) = (A.as_bytes(), B.as_bytes());
            let mut i = 0;
            while i < a.len() {
                out[i] = a[i];
                i += 1;
            }
            while i < a.len() + b.len() {
                out[i] = b[i - a.len()];
                i += 1;
            }
            out
        };
        match std::str::from_utf8(&BYTES) {
            Ok(s) => s,
            Err(_) => panic!("not UTF-8"),
        }
    }};
}

/// A single-unit output (row `$i` of `crate::outputs::OUTPUTS`) and what it reads for the
/// tractor-semitrailer.
macro_rules! unit_row {
    ($i:expr, $note:literal, $art:expr) => {
        OutputRow {
            name: crate::outputs::OUTPUTS[$i].name,
            unit: crate::outputs::OUTPUTS[$i].unit,
            ty: crate::outputs::OUTPUTS[$i].ty,
            description: concat_str!(
                crate::outputs::OUTPUTS[$i].description,
                concat!(" (tractor_semitrailer: ", $note, ")")
            ),
            single_unit: crate::outputs::OUTPUTS[$i].get,
            tractor_semitrailer: $art,
            single_unit_lift: |v| (crate::outputs::OUTPUTS[$i].get)(&v.unit),
        }
    };
}

/// A tractor-semitrailer output (row `$i` of `articulated::OUTPUTS`), 0 for the single unit.
macro_rules! articulated_row {
    ($i:expr) => {
        OutputRow {
            name: articulated::OUTPUTS[$i].name,
            unit: articulated::OUTPUTS[$i].unit,
            ty: articulated::OUTPUTS[$i].ty,
            description: concat_str!(
                articulated::OUTPUTS[$i].description,
                " (tractor_semitrailer only; single_unit: 0)"
            ),
            single_unit: |_| 0.0,
            tractor_semitrailer: |v| (articulated::OUTPUTS[$i].get)(&v.outputs),
            single_unit_lift: |_| 0.0,
        }
    };
}

/// A wheel-lift output (docs/model.md section 11): row `$i` of [`LIFT_OUTPUTS`] read from the
/// wheel-lift model, 0 (false) for section 5's single unit and the tractor-semitrailer.
macro_rules! lift_row {
    ($i:expr, $ty:expr, $unit:expr) => {
        OutputRow {
            name: LIFT_OUTPUTS[$i].name,
            unit: $unit,
            ty: $ty,
            description: concat_str!(
                LIFT_OUTPUTS[$i].description,
                " (single_unit with contact = unilateral or tyres = magic_formula, docs/model.md 11; otherwise 0: section 5's model and the tractor_semitrailer have no lift; Model Exchange takes bilateral contact only, which never lifts)"
            ),
            single_unit: |_| 0.0,
            tractor_semitrailer: |_| 0.0,
            single_unit_lift: |v| (LIFT_OUTPUTS[$i].value)(&v.lift),
        }
    };
}

/// Number of outputs.
pub const N_OUTPUTS: usize = 35;
/// Number of the rows of section 5's and section 8's models (the first rows of [`OUTPUTS`]); the
/// wheel-lift model's rows follow (`lift_height_1`..`_3`, `rolled_over`, `sliding`: 0 for the
/// tractor-semitrailer, whose lift is not built, so `tanker simulate --vehicle
/// tractor-semitrailer` writes these first rows only, its CSV and golden files as before).
pub const N_VEHICLE_OUTPUTS: usize = 30;
/// The row of `sliding` in [`OUTPUTS`] (the last).
pub const SLIDING: usize = N_OUTPUTS - 1;
/// Number of the single unit's outputs (the first rows of [`OUTPUTS`]).
pub const N_UNIT_OUTPUTS: usize = crate::outputs::N_OUTPUTS;

/// Every output of the FMU: the single unit's 14 in their order, then the tractor-semitrailer's.
pub const OUTPUTS: [OutputRow; N_OUTPUTS] = [
    unit_row!(0, "semitrailer sprung roll th_s3", |v| v.outputs.roll_angle),
    unit_row!(1, "pendulum_angle_1, the front compartment's", |v| v
        .outputs
        .pendulum_angles[0]),
    unit_row!(2, "summed over the compartments", |v| v.outputs.slosh_force),
    unit_row!(
        3,
        "all compartments: the fixed masses' weight and the balls' m_p (G + a_Z)",
        |v| v.slosh_force_vertical
    ),
    unit_row!(4, "summed over the compartments", |v| v
        .outputs
        .slosh_moment),
    unit_row!(5, "the tractor's", |v| v.outputs.lateral_acceleration),
    unit_row!(6, "the tractor's r_1", |v| v.outputs.yaw_rate),
    unit_row!(7, "the tractor's v_1 / V", |v| v.outputs.sideslip),
    unit_row!(8, "the semitrailer's th_s3'", |v| v.outputs.roll_rate),
    unit_row!(9, "the front compartment's", |v| v.pendulum_rate_1),
    unit_row!(10, "the axle-group value of largest magnitude", |v| v
        .outputs
        .load_transfer_ratio),
    unit_row!(11, "on any axle group", |v| flag(v.outputs.wheel_lift)),
    unit_row!(12, "the front compartment's", |v| v.slosh_frequency_1),
    unit_row!(
        13,
        "the same limits on every axle group, sprung body and compartment",
        |v| flag(v.outputs.valid)
    ),
    articulated_row!(1),
    articulated_row!(2),
    articulated_row!(3),
    articulated_row!(4),
    articulated_row!(5),
    articulated_row!(6),
    articulated_row!(7),
    articulated_row!(8),
    articulated_row!(9),
    articulated_row!(11),
    articulated_row!(12),
    articulated_row!(13),
    articulated_row!(18),
    articulated_row!(19),
    articulated_row!(20),
    articulated_row!(21),
    lift_row!(9, OutputType::Real, Some("m")),
    lift_row!(10, OutputType::Real, Some("m")),
    OutputRow {
        name: "lift_height_3",
        unit: Some("m"),
        ty: OutputType::Real,
        description: "height of axle 3's lifted tyres above the road (0 in contact; the single unit has two axles: 0; the tractor_semitrailer's lift is not built: 0)",
        single_unit: |_| 0.0,
        tractor_semitrailer: |_| 0.0,
        single_unit_lift: |_| 0.0,
    },
    lift_row!(11, OutputType::Boolean, None),
    lift_row!(12, OutputType::Boolean, None),
];

// The wheel-lift rows are the core's.
const _: () = {
    assert!(LIFT_OUTPUTS[9].name.len() == "lift_height_1".len());
    assert!(LIFT_OUTPUTS[11].name.len() == "rolled_over".len());
    assert!(LIFT_OUTPUTS[12].name.len() == "sliding".len());
    assert!(OUTPUTS[SLIDING].name.len() == "sliding".len());
    assert!(OUTPUTS[N_VEHICLE_OUTPUTS].name.len() == "lift_height_1".len());
    assert!(N_VEHICLE_OUTPUTS + 5 == N_OUTPUTS);
};

// The single unit's rows keep their names and order; the articulated rows are the contract's names.
const _: () = {
    let mut i = 0;
    while i < N_UNIT_OUTPUTS {
        assert!(OUTPUTS[i].name.len() == crate::outputs::OUTPUTS[i].name.len());
        i += 1;
    }
};

/// The model in use. One per instance, held in place (never moved on the per-step path), so the
/// size difference of the variants costs nothing and a box would only add an indirection.
#[derive(Debug, Clone)]
#[allow(clippy::large_enum_variant)]
enum Inner {
    SingleUnit(vehicle::Model),
    TractorSemitrailer(articulated::Model),
    /// The single unit with the wheel-lift options (docs/model.md section 11).
    SingleUnitLift(LiftModel),
}

/// The model behind an instance (see the module doc).
#[derive(Debug, Clone)]
pub struct Plant {
    config: FmuConfig,
    inputs: FmuInputs,
    inner: Inner,
}

const NO_DIRECTIONAL: &str = "the automatic differentiation is the single unit's";

/// Why Model Exchange does not take `contact = unilateral` (it takes `tyres = magic_formula` with
/// bilateral contact: the wheel-lift model then stays in its contact phase, a continuous model on
/// section 5's six states).
pub const NO_ME_LIFT: &str = "unilateral contact makes the single unit a hybrid: at a lift it enters a phase of its own with a new degree of freedom (the unit's roll psi about its outer contact, and its rate), which it leaves at a landing with an impact that changes the rates; the 24 continuous states and the event indicators of Model Exchange carry neither, so it runs in Co-Simulation (tyres = magic_formula with contact = bilateral is continuous and runs in Model Exchange; docs/model_exchange.md)";

/// The wheel-lift model of the FMU's configuration at rest, in contact, with its inputs.
fn lift_model(config: &FmuConfig, inputs: &FmuInputs) -> Result<LiftModel, Error> {
    let mut m = LiftModel::new(config.model, config.lift, inputs.unit.fill)?;
    m.set_state(0.0, [0.0; 8], Phase::Contact, drive_of(&inputs.unit))?;
    Ok(m)
}

/// The wheel-lift model's drive of the FMU's inputs (level road).
fn drive_of(u: &vehicle::Inputs) -> Drive {
    Drive {
        steer: u.steer,
        a_y: u.a_y,
        tilt: 0.0,
    }
}

/// Sets the wheel-lift model's fill and drive from the inputs (validated first); on error
/// nothing changes.
fn set_lift_inputs(m: &mut LiftModel, u: &vehicle::Inputs) -> Result<(), Error> {
    u.validate()?;
    let before = m.clone();
    m.set_fill(u.fill)
        .and_then(|()| m.set_drive(drive_of(u)))
        .inspect_err(|_| *m = before)
}

/// The host's continuous states of Model Exchange, in the order of `super::structure::STATE_NAMES`.
pub type MeState = [f64; N_STATES];

impl Plant {
    /// A model at time 0, at rest.
    pub fn new(config: FmuConfig, inputs: FmuInputs) -> Result<Self, Error> {
        inputs.validate()?;
        let inner = match config.vehicle {
            VehicleKind::SingleUnit if config.uses_lift_model() => {
                Inner::SingleUnitLift(lift_model(&config, &inputs)?)
            }
            VehicleKind::SingleUnit => {
                Inner::SingleUnit(vehicle::Model::with_inputs(config.model, inputs.unit)?)
            }
            VehicleKind::TractorSemitrailer => {
                Inner::TractorSemitrailer(articulated::Model::with_inputs(
                    articulated_config(&config),
                    inputs.articulated(config.compartment_fills),
                )?)
            }
        };
        Ok(Self {
            config,
            inputs,
            inner,
        })
    }

    /// A model in the state `s` under `config`, built from scratch.
    pub fn restored(config: FmuConfig, s: &PlantState) -> Result<Self, Error> {
        let mut p = Self::new(config, s.inputs)?;
        p.set_plant_state(s)?;
        Ok(p)
    }

    pub fn config(&self) -> &FmuConfig {
        &self.config
    }
    pub fn inputs(&self) -> FmuInputs {
        self.inputs
    }
    pub fn vehicle(&self) -> VehicleKind {
        self.config.vehicle
    }
    pub fn time(&self) -> f64 {
        match &self.inner {
            Inner::SingleUnit(m) => m.time(),
            Inner::TractorSemitrailer(m) => m.time(),
            Inner::SingleUnitLift(m) => m.time(),
        }
    }

    /// The single unit's wheel-lift model, when it is the one in use.
    pub fn lift_model(&self) -> Option<&LiftModel> {
        match &self.inner {
            Inner::SingleUnitLift(m) => Some(m),
            _ => None,
        }
    }

    /// Why the wheel-lift model is outside its validity, if it is the one in use and is (its
    /// reasons are the model's own, not all rows of docs/limits.md), and whether it has rolled
    /// over.
    pub fn lift_report(&self) -> Option<(Option<&'static str>, bool)> {
        match &self.inner {
            Inner::SingleUnitLift(m) => {
                let o = m.outputs();
                Some((o.invalid, o.rolled_over))
            }
            _ => None,
        }
    }

    /// The single unit, when it is the one in use.
    pub fn single_unit(&self) -> Option<&vehicle::Model> {
        match &self.inner {
            Inner::SingleUnit(m) => Some(m),
            Inner::TractorSemitrailer(_) | Inner::SingleUnitLift(_) => None,
        }
    }

    /// The articulated model, when it is the one in use.
    pub fn articulated(&self) -> Option<&articulated::Model> {
        match &self.inner {
            Inner::TractorSemitrailer(m) => Some(m),
            Inner::SingleUnit(_) | Inner::SingleUnitLift(_) => None,
        }
    }

    /// Sets the inputs; on error nothing changes. Every input is checked as by
    /// [`FmuInputs::validate`]; when `fill_1`..`fill_4` are the kept ones (checked when they were
    /// set: what a master's steer change is), the single unit's own [`vehicle::Model::set_inputs`]
    /// does that check, with the same names in the same order.
    pub fn set_inputs(&mut self, inputs: &FmuInputs) -> Result<(), Error> {
        let single = matches!(self.inner, Inner::SingleUnit(_));
        // (Compared one value at a time: arrays of their bits were built 8 bytes at a time and
        // compared in 16-byte loads, which cannot be forwarded from such stores and wait.)
        let fills_changed =
            (inputs.fills.iter().zip(&self.inputs.fills)).any(|(a, b)| a.to_bits() != b.to_bits());
        if fills_changed || !single {
            inputs.validate()?;
        }
        match &mut self.inner {
            Inner::SingleUnit(m) => m.set_inputs_from(&inputs.unit)?,
            Inner::TractorSemitrailer(m) => {
                m.set_inputs(inputs.articulated(self.config.compartment_fills))?
            }
            Inner::SingleUnitLift(m) => set_lift_inputs(m, &inputs.unit)?,
        }
        self.inputs = *inputs;
        Ok(())
    }

    /// Sets configuration and inputs as one change (a new `vehicle` builds the other model at the
    /// current time, at rest); on error nothing changes.
    pub fn set_config_and_inputs(
        &mut self,
        config: FmuConfig,
        inputs: FmuInputs,
    ) -> Result<(), Error> {
        inputs.validate()?;
        if config.vehicle != self.config.vehicle {
            let mut p = Self::new(config, inputs)?;
            p.set_time(self.time())?;
            *self = p;
            return Ok(());
        }
        if config.uses_lift_model() != self.config.uses_lift_model()
            || (config.uses_lift_model() && config != self.config)
        {
            // Another model, or the wheel-lift model under a new configuration: built anew and
            // put in the current state (the other model's state when it changes: at rest in
            // contact for the wheel-lift model, which starts from section 5's six states).
            let mut s = self.snapshot();
            s.inputs = inputs;
            if !config.uses_lift_model() || !self.config.uses_lift_model() {
                s.x[N_UNIT_STATES..].fill(0.0);
                s.lift = LiftRecord::default();
            }
            let p = Self::restored(config, &s)?;
            *self = p;
            return Ok(());
        }
        match &mut self.inner {
            Inner::SingleUnit(m) => m.set_config_and_inputs(config.model, inputs.unit)?,
            Inner::SingleUnitLift(m) => set_lift_inputs(m, &inputs.unit)?,
            Inner::TractorSemitrailer(m) => {
                let before = m.clone();
                m.set_config(articulated_config(&config))
                    .and_then(|()| m.set_inputs(inputs.articulated(config.compartment_fills)))
                    .inspect_err(|_| *m = before)?
            }
        }
        self.config = config;
        self.inputs = inputs;
        Ok(())
    }

    /// Moves the model to time `t`, state and inputs kept; on error nothing changes.
    pub fn set_time(&mut self, t: f64) -> Result<(), Error> {
        let mut s = self.snapshot();
        s.time = t;
        self.set_plant_state(&s)
    }

    /// Advances by `dt` with the inputs held; on error nothing changes.
    pub fn step(&mut self, dt: f64) -> Result<(), Error> {
        match &mut self.inner {
            Inner::SingleUnit(m) => m.step(dt).map(|_| ()),
            Inner::TractorSemitrailer(m) => m.step(dt).map(|_| ()),
            Inner::SingleUnitLift(m) => m.step(dt),
        }
    }

    /// Output `i` of [`OUTPUTS`]; for the single unit's own rows, read in place (what a master
    /// reads every step), without assembling the outputs (inlined with the single unit's read:
    /// fmi2GetReal then reads a value without a call).
    #[inline(always)]
    pub fn output(&self, i: usize) -> f64 {
        match &self.inner {
            Inner::SingleUnit(m) if i < N_UNIT_OUTPUTS => m.output(i),
            _ => self.assembled_output(i),
        }
    }

    /// Output `i` from the assembled outputs (out of line, so that the single unit's read above
    /// stays small enough to inline).
    #[inline(never)]
    fn assembled_output(&self, i: usize) -> f64 {
        self.outputs().value(i)
    }

    /// Whether a wheel lifted, the load-transfer ratio, and the first limit of docs/limits.md
    /// broken (the single unit's): the fields of [`Plant::outputs`] a step's end reports, without
    /// assembling the rest.
    #[inline]
    pub fn step_report(&self) -> (bool, f64, Option<crate::params::Breach>) {
        match &self.inner {
            Inner::SingleUnit(m) => {
                let (ltr, invalid) = m.lift_and_validity();
                (vehicle::wheel_lifts(ltr), ltr, invalid)
            }
            Inner::TractorSemitrailer(m) => {
                let o = m.outputs();
                (o.wheel_lift, o.load_transfer_ratio, o.invalid)
            }
            Inner::SingleUnitLift(m) => {
                let ltr = m.evaluation().ltr();
                let lifted = m.phase() != Phase::Contact || vehicle::wheel_lifts(ltr);
                (lifted, ltr, None)
            }
        }
    }

    /// The outputs at the current time and state.
    #[inline]
    pub fn outputs(&self) -> PlantOutputs {
        match &self.inner {
            Inner::SingleUnit(m) => {
                let o = m.outputs();
                PlantOutputs {
                    wheel_lift: o.wheel_lift,
                    load_transfer_ratio: o.load_transfer_ratio,
                    valid: o.valid,
                    invalid: o.invalid,
                    model: Outputs::SingleUnit(o),
                }
            }
            Inner::TractorSemitrailer(m) => {
                let v = ArticulatedView::of(m);
                PlantOutputs {
                    wheel_lift: v.outputs.wheel_lift,
                    load_transfer_ratio: v.outputs.load_transfer_ratio,
                    valid: v.outputs.valid,
                    invalid: v.outputs.invalid,
                    model: Outputs::TractorSemitrailer(v),
                }
            }
            Inner::SingleUnitLift(m) => {
                let v = LiftView::of(m);
                PlantOutputs {
                    wheel_lift: v.unit.wheel_lift,
                    load_transfer_ratio: v.unit.load_transfer_ratio,
                    valid: v.unit.valid,
                    invalid: None,
                    model: Outputs::SingleUnitLift(v),
                }
            }
        }
    }

    /// The pendulum whose fit is extrapolated, if any (else the single unit's or the front
    /// compartment's), with the input that sets its fill and that fill, for the instance's warning.
    pub fn fitted_pendulum(&self) -> (&'static str, f64, &PendulumParams) {
        match &self.inner {
            Inner::SingleUnit(m) => ("fill", self.inputs.fill, m.pendulum()),
            Inner::SingleUnitLift(m) => ("fill", self.inputs.fill, m.model().pendulum()),
            Inner::TractorSemitrailer(m) => {
                let cs = &m.bodies().compartments;
                let c = cs.iter().position(|c| c.pendulum.extrapolated).unwrap_or(0);
                let name = match self.config.compartment_fills {
                    CompartmentFills::Common => "fill",
                    CompartmentFills::Individual => articulated::model::FILL_NAMES[c],
                };
                (name, m.inputs().fills[c], &cs[c].pendulum)
            }
        }
    }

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

    // ---- Model Exchange: the continuous states of `super::structure` ------------------------

    /// The single unit, or the error that this is available for it only.
    fn single(&self) -> Result<&vehicle::Model, Error> {
        match &self.inner {
            Inner::SingleUnit(m) => Ok(m),
            Inner::TractorSemitrailer(_) => {
                Err(ParamError::new("vehicle", 2.0, NO_DIRECTIONAL).into())
            }
            Inner::SingleUnitLift(_) => Err(ParamError::new(
                "tyres",
                f64::from(self.config.lift.tyres.code()),
                "the automatic differentiation is section 5's model's (contact = bilateral, tyres = linear); the wheel-lift model's directional derivative is a difference quotient",
            )
            .into()),
        }
    }

    /// The speed that turns the articulated model's v_1 into the sideslip state v_1 / V (0 outside
    /// mode vehicle, where v_1 is no state and the sideslip output reads 0).
    fn sideslip_speed(&self) -> f64 {
        if self.config.mode == crate::Mode::Vehicle {
            self.config.speed
        } else {
            0.0
        }
    }

    /// The articulated model's state vector of the continuous states `x`.
    fn articulated_state(&self, x: &MeState) -> [f64; NX] {
        let mut a = [0.0; NX];
        for (i, j) in ARTICULATED_STATE.iter().enumerate() {
            a[*j] = x[i];
        }
        a[aidx::V1] = x[0] * self.sideslip_speed();
        a
    }

    /// The continuous states (or their derivatives) of an articulated state vector (or its
    /// derivative).
    fn me_of_articulated(&self, a: &articulated::equations::State) -> MeState {
        let v = self.sideslip_speed();
        let mut x: MeState = std::array::from_fn(|i| a[ARTICULATED_STATE[i]]);
        x[0] = if v > 0.0 { a[aidx::V1] / v } else { 0.0 };
        x
    }

    /// Model Exchange: sets time and continuous states (`super::structure::STATE_NAMES`); the
    /// states the vehicle or mode does not have are not used (zero for the model). The wheel-lift
    /// model takes them with bilateral contact only (`tyres = magic_formula`): it is then in its
    /// contact phase, psi = psi' = 0, and the host's six states are all it has; unilateral
    /// contact is refused ([`NO_ME_LIFT`]).
    pub fn set_me_state(&mut self, time: f64, x: &MeState) -> Result<(), Error> {
        let mut s = PlantState {
            time,
            x: [0.0; NX],
            h_next: 0.0,
            inputs: self.inputs,
            lift: LiftRecord::default(),
        };
        match &self.inner {
            Inner::SingleUnit(_) => s.x[..N_UNIT_STATES].copy_from_slice(&x[..N_UNIT_STATES]),
            Inner::SingleUnitLift(m) if m.lift_config().contact != Contact::Bilateral => {
                return Err(ParamError::new(
                    "contact",
                    f64::from(m.lift_config().contact.code()),
                    NO_ME_LIFT,
                )
                .into())
            }
            Inner::SingleUnitLift(_) => s.x[..N_UNIT_STATES].copy_from_slice(&x[..N_UNIT_STATES]),
            Inner::TractorSemitrailer(_) => s.x = self.articulated_state(x),
        }
        self.set_plant_state(&s)
    }

    /// The continuous states of the model (the states it does not use: 0).
    pub fn me_state(&self) -> MeState {
        match &self.inner {
            Inner::SingleUnit(m) => {
                let mut x = [0.0; N_STATES];
                x[..N_UNIT_STATES].copy_from_slice(m.state().as_slice());
                x
            }
            Inner::TractorSemitrailer(m) => self.me_of_articulated(m.state()),
            // Section 5's six states (Model Exchange takes bilateral contact only: psi = psi' = 0).
            Inner::SingleUnitLift(m) => {
                let mut x = [0.0; N_STATES];
                x[..N_UNIT_STATES].copy_from_slice(&m.state().as_slice()[..N_UNIT_STATES]);
                x
            }
        }
    }

    /// The derivatives of the continuous states at the model's state (`der(...)`; 0 for the
    /// states the model does not use).
    pub fn me_derivative(&mut self) -> MeState {
        let mut d = [0.0; N_STATES];
        match &mut self.inner {
            Inner::SingleUnit(m) => d[..N_UNIT_STATES].copy_from_slice(m.derivative().as_slice()),
            Inner::TractorSemitrailer(m) => {
                let a = m.derivative();
                d = self.me_of_articulated(&a);
            }
            Inner::SingleUnitLift(m) => {
                d[..N_UNIT_STATES].copy_from_slice(&m.evaluation().xdot.as_slice()[..N_UNIT_STATES])
            }
        }
        d
    }

    /// The derivatives at the continuous states `x` (restricted to the mode first, as setting
    /// them would), with the current inputs and parameters; the model is not changed.
    pub fn me_rhs(&self, x: &MeState) -> MeState {
        let mut d = [0.0; N_STATES];
        match &self.inner {
            Inner::SingleUnit(m) => {
                let mut s = State::from_column_slice(&x[..N_UNIT_STATES]);
                m.restrict(&mut s);
                d[..N_UNIT_STATES].copy_from_slice(m.rhs(&s).as_slice());
            }
            Inner::TractorSemitrailer(m) => {
                let mut a = articulated::equations::State::from(self.articulated_state(x));
                m.restrict(&mut a);
                d = self.me_of_articulated(&m.rhs(&a));
            }
            Inner::SingleUnitLift(m) => {
                // The wheel-lift model's own evaluation (Model Exchange: bilateral contact, in
                // the contact phase), at the host's six states restricted as setting them would.
                let mut s = *m.state();
                s.as_mut_slice()[..N_UNIT_STATES].copy_from_slice(&x[..N_UNIT_STATES]);
                m.restrict_state(&mut s, m.phase());
                let e = m.evaluate(&s, m.phase(), &m.drive());
                d[..N_UNIT_STATES].copy_from_slice(&e.xdot.as_slice()[..N_UNIT_STATES]);
            }
        }
        d
    }

    /// The derivatives and the outputs (`OUTPUTS`, Booleans as 0 or 1) at time `time`, the
    /// continuous states `x` and the inputs `inputs`, from a copy of the model (this one is not
    /// changed); an error as setting them would give.
    pub fn me_evaluate(
        &self,
        time: f64,
        x: &MeState,
        inputs: FmuInputs,
    ) -> Result<(MeState, [f64; N_OUTPUTS]), Error> {
        let mut p = self.clone();
        p.set_inputs(&inputs)?;
        p.set_me_state(time, x)?;
        Ok((p.me_derivative(), p.outputs().values()))
    }

    /// Zeroes in `x` the continuous states the vehicle and mode do not have.
    pub fn me_restrict(&self, x: &mut MeState) {
        match &self.inner {
            Inner::SingleUnit(m) => {
                let mut s = State::from_column_slice(&x[..N_UNIT_STATES]);
                m.restrict(&mut s);
                x[..N_UNIT_STATES].copy_from_slice(s.as_slice());
                x[N_UNIT_STATES..].fill(0.0);
            }
            Inner::SingleUnitLift(m) => {
                let mut s = crate::vehicle::lift::LiftState::zeros();
                s.as_mut_slice()[..N_UNIT_STATES].copy_from_slice(&x[..N_UNIT_STATES]);
                m.restrict_state(&mut s, m.phase());
                x[..N_UNIT_STATES].copy_from_slice(&s.as_slice()[..N_UNIT_STATES]);
                x[N_UNIT_STATES..].fill(0.0);
            }
            Inner::TractorSemitrailer(m) => {
                let keep = *x;
                let mut a = articulated::equations::State::from(self.articulated_state(x));
                m.restrict(&mut a);
                for (i, j) in ARTICULATED_STATE.iter().enumerate() {
                    x[i] = if a[*j] == 0.0 { 0.0 } else { keep[i] };
                }
            }
        }
    }

    /// The event indicators at the model's state: [1 - LTR, 1 + LTR, 1, 1, 1, 1, 1, 1, 1, 1] for
    /// the single unit; for the tractor-semitrailer [1 - r_1, 1 + r_1, 1 - r_2, 1 + r_2, 1 - r_3,
    /// 1 + r_3] with r_i its axles' ratios without the +-1 limit (`articulated::Model::lift_ratios`),
    /// then (pi/2)^2 - theta_c^2 per compartment (`articulated::Model::pendulum_bound_margins`).
    pub fn event_indicators(&self) -> [f64; N_EVENT_INDICATORS] {
        let mut z = [1.0; N_EVENT_INDICATORS];
        let (r, n) = match &self.inner {
            Inner::SingleUnit(m) => ([m.outputs().load_transfer_ratio, 0.0, 0.0], 1),
            Inner::SingleUnitLift(m) => ([m.evaluation().ltr(), 0.0, 0.0], 1),
            Inner::TractorSemitrailer(m) => {
                let bound = N_EVENT_INDICATORS - N_BOUND_INDICATORS;
                z[bound..].copy_from_slice(&m.pendulum_bound_margins());
                (m.lift_ratios(), 3)
            }
        };
        for (k, r) in r.iter().take(n).enumerate() {
            z[2 * k] = 1.0 - r;
            z[2 * k + 1] = 1.0 + r;
        }
        z
    }

    /// The first compartment whose pendulum is at or past its bound (the tractor-semitrailer's
    /// [`articulated::model::PENDULUM_BOUND`]) at the model's state, with its angle; None for the
    /// single unit.
    pub fn pendulum_at_bound(&self) -> Option<(usize, f64)> {
        match &self.inner {
            Inner::SingleUnit(_) | Inner::SingleUnitLift(_) => None,
            Inner::TractorSemitrailer(m) => {
                let margins = m.pendulum_bound_margins();
                let c = (0..margins.len()).find(|c| margins[*c] <= 0.0)?;
                Some((c + 1, m.state()[aidx::TH + c]))
            }
        }
    }

    /// The single unit's directional derivative (docs/model.md section 5).
    pub fn directional_derivative(
        &self,
        x: &State,
        dx: &State,
        dsteer: f64,
        da_y: f64,
    ) -> Result<(State, [f64; vehicle::DIFFERENTIABLE_OUTPUTS.len()]), Error> {
        Ok(self.single()?.directional_derivative(x, dx, dsteer, da_y))
    }

    /// The single unit's sensitivity to the fill.
    #[allow(clippy::type_complexity)]
    pub fn fill_sensitivity(
        &self,
        x: &State,
    ) -> Result<(State, [f64; vehicle::DIFFERENTIABLE_OUTPUTS.len()], f64), Error> {
        self.single()?.fill_sensitivity(x)
    }
}
