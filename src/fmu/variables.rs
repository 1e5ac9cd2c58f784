//! THE variable table: the single source of value references, names, types, units, causality,
//! variability, initial, start, min/max and descriptions of the FMU. `modelDescription.xml`,
//! `documentation/index.html` and every get/set of the FMI functions are driven by it.
//!
//! Start values are not copied here: they are read through each row's accessor from the core's
//! defaults (`ModelConfig::default()`, `Inputs::default()`), so the FMU cannot disagree with the core.

use super::liquid_load::{LoadFmuConfig, LoadFmuInputs};
use super::plant::{
    CompartmentFills, FmuConfig as ModelConfig, FmuInputs as Inputs, VehicleKind,
    ARTICULATED_FIELDS, OUTPUTS,
};
use crate::liquid::LoadMode;
use crate::outputs::OutputType;
use crate::params::{LiquidModel, Mode, PendulumSource, Preset};
use crate::tank::TankPreset;
use crate::tyre::Tyres;
use crate::vehicle::lift::Contact;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    Input,
    Output,
    /// The state derivatives `der(...)` of Model Exchange.
    Local,
    /// A parameter computed from the others and the inputs at initialization (LiquidLoad's
    /// payload: `liquid_mass_k`, ...).
    CalculatedParameter,
}

impl Causality {
    pub const fn name(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Local => "local",
            Causality::CalculatedParameter => "calculatedParameter",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

impl Variability {
    pub const fn name(self) -> &'static str {
        match self {
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Discrete => "discrete",
            Variability::Continuous => "continuous",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Initial {
    Exact,
    Calculated,
}

impl Initial {
    pub const fn name(self) -> &'static str {
        match self {
            Initial::Exact => "exact",
            Initial::Calculated => "calculated",
        }
    }
}

/// The Enumeration types of the FMU (`TypeDefinitions`). Items come from the core's `ALL` lists.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EnumType {
    Mode,
    PendulumSource,
    Liquid,
    Tank,
    Vehicle,
    CompartmentFills,
    /// LiquidLoad's `load_mode` (`crate::liquid::LoadMode`).
    LoadMode,
    /// The parameter preset (`crate::params::Preset`).
    Preset,
    /// The wheel-lift model's contact (`crate::vehicle::lift::Contact`, docs/model.md 11.2).
    Contact,
    /// The tyre model (`crate::tyre::Tyres`, docs/model.md 11.1).
    Tyres,
}

/// One enumeration item: FMI value (1-based position in the core's `ALL`), name and description.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Item {
    pub value: i32,
    pub name: &'static str,
    pub description: Option<&'static str>,
}

impl EnumType {
    /// The Enumeration types of TankerSlosh, in the order its `TypeDefinitions` lists them.
    pub const ALL: [EnumType; 9] = [
        EnumType::Mode,
        EnumType::PendulumSource,
        EnumType::Liquid,
        EnumType::Tank,
        EnumType::Vehicle,
        EnumType::CompartmentFills,
        EnumType::Preset,
        EnumType::Contact,
        EnumType::Tyres,
    ];
    /// The Enumeration types of LiquidLoad (`super::liquid_load`), in the order of its
    /// `TypeDefinitions`.
    pub const LIQUID_LOAD: [EnumType; 4] = [
        EnumType::LoadMode,
        EnumType::PendulumSource,
        EnumType::Tank,
        EnumType::CompartmentFills,
    ];

    pub const fn name(self) -> &'static str {
        match self {
            EnumType::Mode => "Mode",
            EnumType::PendulumSource => "PendulumSource",
            EnumType::Liquid => "LiquidModel",
            EnumType::Tank => "Tank",
            EnumType::Vehicle => "Vehicle",
            EnumType::CompartmentFills => "CompartmentFills",
            EnumType::LoadMode => "LoadMode",
            EnumType::Preset => "Preset",
            EnumType::Contact => "Contact",
            EnumType::Tyres => "Tyres",
        }
    }

    /// Number of items.
    pub fn count(self) -> usize {
        match self {
            EnumType::Mode => Mode::ALL.len(),
            EnumType::PendulumSource => PendulumSource::ALL.len(),
            EnumType::Liquid => LiquidModel::ALL.len(),
            EnumType::Tank => TankPreset::ALL.len() + 1,
            EnumType::Vehicle => VehicleKind::ALL.len(),
            EnumType::CompartmentFills => CompartmentFills::ALL.len(),
            EnumType::LoadMode => LoadMode::ALL.len(),
            EnumType::Preset => Preset::ALL.len(),
            EnumType::Contact => Contact::ALL.len(),
            EnumType::Tyres => Tyres::ALL.len(),
        }
    }

    /// The item with 0-based index `i`.
    pub fn item(self, i: usize) -> Item {
        match self {
            EnumType::Mode => {
                let m = Mode::ALL[i];
                Item {
                    value: i as i32 + 1,
                    name: m.name(),
                    description: Some(mode_description(m)),
                }
            }
            EnumType::PendulumSource => {
                let p = PendulumSource::ALL[i];
                Item {
                    value: i as i32 + 1,
                    name: p.name(),
                    description: Some(p.description()),
                }
            }
            EnumType::Liquid => {
                let l = LiquidModel::ALL[i];
                Item {
                    value: l.code(),
                    name: l.name(),
                    description: Some(liquid_description(l)),
                }
            }
            EnumType::Tank => match TankPreset::ALL.get(i) {
                Some(t) => Item {
                    value: t.code(),
                    name: t.name(),
                    description: Some(tank_description(*t)),
                },
                None => Item {
                    value: TANK_CUSTOM,
                    name: "custom",
                    description: Some(TANK_CUSTOM_DESCRIPTION),
                },
            },
            EnumType::Vehicle => {
                let v = VehicleKind::ALL[i];
                Item {
                    value: v.code(),
                    name: v.name(),
                    description: Some(v.description()),
                }
            }
            EnumType::CompartmentFills => {
                let f = CompartmentFills::ALL[i];
                Item {
                    value: f.code(),
                    name: f.name(),
                    description: Some(f.description()),
                }
            }
            EnumType::LoadMode => {
                let m = LoadMode::ALL[i];
                Item {
                    value: m.code(),
                    name: m.name(),
                    description: Some(m.description()),
                }
            }
            EnumType::Preset => {
                let p = Preset::ALL[i];
                Item {
                    value: p.code(),
                    name: p.name(),
                    description: Some(p.description()),
                }
            }
            EnumType::Contact => {
                let c = Contact::ALL[i];
                Item {
                    value: c.code(),
                    name: c.name(),
                    description: Some(contact_description(c)),
                }
            }
            EnumType::Tyres => {
                let t = Tyres::ALL[i];
                Item {
                    value: t.code(),
                    name: t.name(),
                    description: Some(tyres_description(t)),
                }
            }
        }
    }

    pub fn items(self) -> impl Iterator<Item = Item> {
        (0..self.count()).map(move |i| self.item(i))
    }
}

/// What each mode drives, for the enumeration items and the documentation.
pub fn mode_description(mode: Mode) -> &'static str {
    match mode {
        Mode::Vehicle => {
            "yaw-roll-slosh truck driven by steer (road-wheel angle = steer / steering_ratio)"
        }
        Mode::RollPlane => {
            "roll and slosh of the sprung body driven by the input a_y; no yaw or sideslip"
        }
        Mode::Tank => "slosh in a tank that does not roll, driven by the input a_y",
    }
}

/// What each contact is, for the enumeration items and the documentation.
pub fn contact_description(c: Contact) -> &'static str {
    match c {
        Contact::Bilateral => "the ground pulls as well as pushes (section 5's model): the results stop being physical at the first wheel lift, where valid turns false",
        Contact::Unilateral => "tyres that cannot pull (single_unit, Co-Simulation only: a hybrid with a phase and a degree of freedom of its own, which Model Exchange refuses): once a side is unloaded the unit pivots about its outer contact (docs/model.md 11.2); valid stays true through the lift",
    }
}

/// What each tyre model is, for the enumeration items and the documentation.
pub fn tyres_description(t: Tyres) -> &'static str {
    match t {
        Tyres::Linear => "C alpha per axle (vehicle.*_cornering_stiffness): no load sensitivity, no friction limit",
        Tyres::MagicFormula => "the 315/80 R22.5 truck tyre's pure-slip Magic Formula with load sensitivity and the friction road_friction (single_unit; Co-Simulation, and Model Exchange with contact = bilateral; docs/model.md 11.1)",
    }
}

/// What each liquid model is, for the enumeration items and the documentation.
pub fn liquid_description(l: LiquidModel) -> &'static str {
    match l {
        LiquidModel::Sloshing => "the tank vehicle: fixed liquid mass plus a trammel pendulum (slosh degree of freedom)",
        LiquidModel::Rigid => {
            "the ordinary truck: all liquid rigid at its static centroid, no slosh degree of freedom (tanker simulate --liquid rigid)"
        }
    }
}

/// FMI value of the `tank` item `custom` (after T1..T5, whose values are the presets' codes).
pub const TANK_CUSTOM: i32 = 6;
const TANK_CUSTOM_DESCRIPTION: &str =
    "use tank_half_width and tank_half_height (default T3's axes)";

/// One line on a paper tank, for the enumeration items.
pub fn tank_description(t: TankPreset) -> &'static str {
    match t {
        TankPreset::T1 => "paper tank T1 (Table 1): area 2.4 m2, a/b = 1 (circle)",
        TankPreset::T2 => "paper tank T2 (Table 1): area 2.4 m2, a/b = 1.25",
        TankPreset::T3 => "paper tank T3 (Table 1): area 2.4 m2, a/b = 1.5",
        TankPreset::T4 => "paper tank T4 (Table 1): area 2.4 m2, a/b = 1.75",
        TankPreset::T5 => "paper tank T5 (Table 1): area 2.4 m2, a/b = 2",
    }
}

/// The FMI value of the `tank` parameter for a configuration's preset choice.
pub fn tank_code(preset: Option<TankPreset>) -> i32 {
    preset.map_or(TANK_CUSTOM, TankPreset::code)
}

/// The preset choice of an FMI value of `tank` (Some(None) = custom; None = not an item).
pub fn tank_of_code(code: i32) -> Option<Option<TankPreset>> {
    if code == TANK_CUSTOM {
        Some(None)
    } else {
        TankPreset::from_code(code).map(Some)
    }
}

/// The tyres per side of the front (`k` = 0) or rear axle.
pub fn tyres_per_side(c: &ModelConfig, k: usize) -> u32 {
    let t = c.lift.tyres_per_side;
    if k == 0 {
        t.front
    } else {
        t.rear
    }
}

/// The inputs a mode ignores.
pub fn mode_ignores(mode: Mode) -> &'static [&'static str] {
    match mode {
        Mode::Vehicle => &["a_y"],
        Mode::RollPlane | Mode::Tank => &["steer"],
    }
}

/// Which value of the instance a row reads and writes.
#[derive(Clone, Copy)]
pub enum Slot {
    /// A Real parameter in the model configuration.
    Param(fn(&ModelConfig) -> f64, fn(&mut ModelConfig, f64)),
    /// A Real input.
    Input(fn(&Inputs) -> f64, fn(&mut Inputs, f64)),
    /// A Real output: index into the FMU's outputs table (`plant::OUTPUTS`).
    Output(usize),
    /// A Boolean output (`wheel_lift`, `valid`): index into the FMU's outputs table.
    BoolOutput(usize),
    /// The Enumeration parameter `mode`.
    Mode,
    /// The Enumeration parameter `pendulum_source`.
    PendulumSource,
    /// The Enumeration parameter `liquid`.
    Liquid,
    /// The Enumeration parameter `tank` (T1..T5, custom).
    Tank,
    /// The Enumeration parameter `vehicle`.
    Vehicle,
    /// The Enumeration parameter `compartment_fills`.
    CompartmentFills,
    /// The Enumeration parameter `preset`.
    Preset,
    /// The Enumeration parameter `contact`.
    Contact,
    /// The Enumeration parameter `tyres`.
    Tyres,
    /// The Integer parameter `tyres_per_side.front` (0) or `tyres_per_side.rear` (1).
    TyresPerSide(usize),
    /// The Boolean parameter `stop_on_wheel_lift` (held by the FMU glue, not the core).
    StopOnWheelLift,
    /// The derivative of continuous state `i` (index into `structure::STATE_NAMES`; LiquidLoad:
    /// into `crate::liquid::STATE_NAMES`).
    Derivative(usize),
    /// LiquidLoad: a Real parameter of its configuration (`super::liquid_load`).
    LoadParam(fn(&LoadFmuConfig) -> f64, fn(&mut LoadFmuConfig, f64)),
    /// LiquidLoad: a Real input.
    LoadInput(fn(&LoadFmuInputs) -> f64, fn(&mut LoadFmuInputs, f64)),
    /// LiquidLoad: output `i` of `super::liquid_load::OUTPUT_NAMES`.
    LoadOutput(usize),
    /// LiquidLoad: calculated parameter `i` of `super::liquid_load::PAYLOAD_NAMES`.
    Payload(usize),
    /// LiquidLoad: an Enumeration parameter of its configuration (`load_mode`, `pendulum_source`,
    /// `tank`, `compartment_fills`).
    LoadEnum(EnumType),
    /// LiquidLoad: the Integer parameter `compartments`.
    Compartments,
    /// LiquidLoad: the Integer parameter `baffles_per_compartment`.
    Baffles,
    /// LiquidLoad: the Boolean parameter `longitudinal_slosh`.
    LongitudinalSlosh,
    /// LiquidLoad: the Boolean output `valid`.
    LoadValid,
    /// Continuous state `i` (index into `structure::STATE_NAMES`; LiquidLoad: into its states,
    /// `super::liquid_load::state_name`) that is no output: a local.
    State(usize),
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Type {
    Real,
    Integer,
    Boolean,
    Enumeration(EnumType),
}

impl Type {
    /// The FMI element name of the type.
    pub const fn element(self) -> &'static str {
        match self {
            Type::Real => "Real",
            Type::Integer => "Integer",
            Type::Boolean => "Boolean",
            Type::Enumeration(_) => "Enumeration",
        }
    }
    /// The fmi2Get/Set function family that serves the type.
    pub const fn family(self) -> &'static str {
        match self {
            Type::Real => "Real",
            Type::Integer | Type::Enumeration(_) => "Integer",
            Type::Boolean => "Boolean",
        }
    }
}

/// A value of one variable.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value {
    Real(f64),
    Integer(i32),
    Boolean(bool),
}

/// One row of the table.
#[derive(Clone, Copy)]
pub struct Variable {
    pub vr: u32,
    pub name: &'static str,
    pub ty: Type,
    pub causality: Causality,
    pub variability: Variability,
    pub initial: Option<Initial>,
    pub unit: Option<&'static str>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub description: &'static str,
    pub slot: Slot,
}

impl Variable {
    /// The start value, read from the core's defaults; `None` for outputs (initial = calculated).
    pub fn start(&self) -> Option<Value> {
        let cfg = ModelConfig::default();
        match self.slot {
            Slot::Param(get, _) => Some(Value::Real(get(&cfg))),
            Slot::Input(get, _) => Some(Value::Real(get(&Inputs::default()))),
            Slot::Output(_) | Slot::BoolOutput(_) | Slot::Derivative(_) | Slot::State(_) => None,
            Slot::Mode => Some(Value::Integer(cfg.mode.code())),
            Slot::PendulumSource => Some(Value::Integer(cfg.pendulum_source.code())),
            Slot::Liquid => Some(Value::Integer(cfg.liquid.code())),
            Slot::Tank => Some(Value::Integer(tank_code(cfg.tank_preset))),
            Slot::Vehicle => Some(Value::Integer(cfg.vehicle.code())),
            Slot::CompartmentFills => Some(Value::Integer(cfg.compartment_fills.code())),
            Slot::Preset => Some(Value::Integer(cfg.preset.code())),
            Slot::Contact => Some(Value::Integer(cfg.lift.contact.code())),
            Slot::Tyres => Some(Value::Integer(cfg.lift.tyres.code())),
            Slot::TyresPerSide(k) => Some(Value::Integer(tyres_per_side(&cfg, k) as i32)),
            Slot::StopOnWheelLift => Some(Value::Boolean(false)),
            Slot::LoadParam(get, _) => Some(Value::Real(get(&LoadFmuConfig::default()))),
            Slot::LoadInput(get, _) => Some(Value::Real(get(&LoadFmuInputs::default()))),
            Slot::LoadOutput(_) | Slot::Payload(_) | Slot::LoadValid => None,
            Slot::LoadEnum(t) => Some(Value::Integer(LoadFmuConfig::default().code(t))),
            Slot::Compartments => Some(Value::Integer(
                LoadFmuConfig::default().load.compartments as i32,
            )),
            Slot::Baffles => Some(Value::Integer(
                LoadFmuConfig::default().load.baffles_per_compartment as i32,
            )),
            Slot::LongitudinalSlosh => Some(Value::Boolean(
                LoadFmuConfig::default().load.longitudinal_slosh,
            )),
        }
    }
}

macro_rules! input {
    ($vr:expr, $name:literal, $($f:ident).+, $unit:literal, $min:expr, $max:expr, $desc:literal) => {
        Variable {
            vr: $vr,
            name: $name,
            ty: Type::Real,
            causality: Causality::Input,
            variability: Variability::Continuous,
            initial: None,
            unit: Some($unit),
            min: $min,
            max: $max,
            description: $desc,
            slot: Slot::Input(|u: &Inputs| u.$($f).+, |u: &mut Inputs, v: f64| u.$($f).+ = v),
        }
    };
}

/// The fill of compartment `$k` (0-based), read when `compartment_fills = individual`.
macro_rules! fill_input {
    ($vr:expr, $k:expr, $name:literal, $desc:literal) => {
        Variable {
            vr: $vr,
            name: $name,
            ty: Type::Real,
            causality: Causality::Input,
            variability: Variability::Continuous,
            initial: None,
            unit: Some("1"),
            min: ZERO,
            max: Some(1.0),
            description: $desc,
            slot: Slot::Input(
                |u: &Inputs| u.fills[$k],
                |u: &mut Inputs, v: f64| u.fills[$k] = v,
            ),
        }
    };
}

/// An output row: name, unit, type and description come from the FMU's outputs table
/// (`super::plant::OUTPUTS[$i]`, the core's rows); a Real is continuous, a Boolean discrete.
macro_rules! output {
    ($vr:expr, $i:expr) => {
        Variable {
            vr: $vr,
            name: OUTPUTS[$i].name,
            ty: match OUTPUTS[$i].ty {
                OutputType::Real => Type::Real,
                OutputType::Boolean => Type::Boolean,
            },
            causality: Causality::Output,
            variability: match OUTPUTS[$i].ty {
                OutputType::Real => Variability::Continuous,
                OutputType::Boolean => Variability::Discrete,
            },
            initial: Some(Initial::Calculated),
            unit: OUTPUTS[$i].unit,
            min: None,
            max: None,
            description: OUTPUTS[$i].description,
            slot: match OUTPUTS[$i].ty {
                OutputType::Real => Slot::Output($i),
                OutputType::Boolean => Slot::BoolOutput($i),
            },
        }
    };
}

/// A fixed Integer, Enumeration or Boolean parameter without a unit, bounds or a Real slot.
macro_rules! fixed {
    ($vr:expr, $name:literal, $ty:expr, $slot:expr, $desc:literal) => {
        Variable {
            vr: $vr,
            name: $name,
            ty: $ty,
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            initial: Some(Initial::Exact),
            unit: None,
            min: None,
            max: None,
            description: $desc,
            slot: $slot,
        }
    };
}

macro_rules! param {
    ($vr:expr, $name:literal, $($f:ident).+, $var:ident, $unit:literal, $min:expr, $max:expr, $desc:literal) => {
        Variable {
            vr: $vr,
            name: $name,
            ty: Type::Real,
            causality: Causality::Parameter,
            variability: Variability::$var,
            initial: Some(Initial::Exact),
            unit: Some($unit),
            min: $min,
            max: $max,
            description: $desc,
            slot: Slot::Param(|c: &ModelConfig| c.$($f).+, |c: &mut ModelConfig, v: f64| c.$($f).+ = v),
        }
    };
}

/// A `vehicle.*` parameter: field `$i` of `super::plant::TRUCK_FIELDS`; setting it marks it set
/// explicitly, so that `preset` no longer decides it (`FmuConfig::set_preset`).
macro_rules! vehicle_param {
    ($vr:expr, $i:expr, $name:literal, $f:ident, $unit:literal, $min:expr, $desc:literal) => {
        Variable {
            vr: $vr,
            name: $name,
            ty: Type::Real,
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            initial: Some(Initial::Exact),
            unit: Some($unit),
            min: $min,
            max: None,
            description: $desc,
            slot: Slot::Param(
                |c: &ModelConfig| c.truck.$f,
                |c: &mut ModelConfig, v: f64| c.set_truck_field($i, v),
            ),
        }
    };
}

/// A `tractor.*` or `semitrailer.*` parameter: row `$i` of `super::plant::ARTICULATED_FIELDS`
/// (name, unit, bounds and description from the core's tables of the tractor-semitrailer's
/// parameters); setting it marks it set explicitly, so that `preset` no longer decides it.
macro_rules! articulated_param {
    ($vr:expr, $i:expr) => {
        Variable {
            vr: $vr,
            name: ARTICULATED_FIELDS[$i].name(),
            ty: Type::Real,
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            initial: Some(Initial::Exact),
            unit: Some(ARTICULATED_FIELDS[$i].unit()),
            min: ARTICULATED_FIELDS[$i].rule().bounds().0,
            max: ARTICULATED_FIELDS[$i].rule().bounds().1,
            description: concat_str!(
                ARTICULATED_FIELDS[$i].description(),
                " (tractor_semitrailer only)"
            ),
            slot: Slot::Param(
                |c: &ModelConfig| ARTICULATED_FIELDS[$i].get(&c.articulated),
                |c: &mut ModelConfig, v: f64| c.set_articulated_field($i, v),
            ),
        }
    };
}

/// A local, calculated, continuous Real of Model Exchange that reads `$slot`.
macro_rules! continuous_local {
    ($vr:expr, $slot:expr, $name:literal, $unit:literal, $desc:literal) => {
        Variable {
            vr: $vr,
            name: $name,
            ty: Type::Real,
            causality: Causality::Local,
            variability: Variability::Continuous,
            initial: Some(Initial::Calculated),
            unit: Some($unit),
            min: None,
            max: None,
            description: $desc,
            slot: $slot,
        }
    };
}

/// The derivative of continuous state `$i` (Model Exchange).
macro_rules! derivative {
    ($vr:expr, $i:expr, $name:literal, $unit:literal, $desc:literal) => {
        continuous_local!($vr, Slot::Derivative($i), $name, $unit, $desc)
    };
}

/// A continuous state of the tractor-semitrailer that is no output (Model Exchange; 0 for the
/// single unit).
macro_rules! state_local {
    ($vr:expr, $i:expr, $name:literal, $unit:literal, $desc:literal) => {
        continuous_local!($vr, Slot::State($i), $name, $unit, $desc)
    };
}

const ZERO: Option<f64> = Some(0.0);

/// Every variable; the value reference of a row is its position (checked at compile time below).
pub const VARIABLES: &[Variable] = &[
    // Inputs.
    input!(0, "a_y", a_y, "m/s2", None, None,
        "Lateral acceleration of the tank (modes roll_plane and tank; ignored in mode vehicle)"),
    input!(1, "steer", steer, "rad", None, None,
        "Steer input; road-wheel angle = steer / steering_ratio (mode vehicle; ignored otherwise)"),
    input!(2, "fill", fill, "1", ZERO, Some(1.0),
        "Liquid volume fraction of the tank, 0..1 (tractor_semitrailer: of every compartment when compartment_fills = common; ignored when individual)"),
    // Outputs: rows of the core's outputs table, in its order.
    output!(3, 0),
    output!(4, 1),
    output!(5, 2),
    output!(6, 3),
    output!(7, 4),
    output!(8, 5),
    output!(9, 6),
    output!(10, 7),
    output!(11, 8),
    output!(12, 9),
    output!(13, 10),
    output!(14, 11),
    output!(15, 12),
    // Parameters.
    fixed!(16, "mode", Type::Enumeration(EnumType::Mode), Slot::Mode, "Operating mode: vehicle, roll_plane or tank"),
    param!(17, "tank_half_width", tank.a, Fixed, "m", ZERO, None, "Tank horizontal semi-axis a (> 0; default tank T3; used when tank = custom)"),
    param!(18, "tank_half_height", tank.b, Fixed, "m", ZERO, None, "Tank vertical semi-axis b (> 0; default tank T3; used when tank = custom)"),
    param!(19, "tank_length", tank_length, Fixed, "m", ZERO, None, "Tank length L (> 0; single_unit only: the semitrailer's tank is semitrailer.tank_length)"),
    param!(20, "liquid_density", liquid_density, Fixed, "kg/m3", ZERO, None, "Liquid density rho (> 0)"),
    fixed!(21, "pendulum_source", Type::Enumeration(EnumType::PendulumSource), Slot::PendulumSource, "Source of the trammel-pendulum parameters"),
    param!(22, "slosh_damping_ratio", slosh_damping_ratio, Tunable, "1", ZERO, None,
        "Slosh damping ratio zeta (>= 0): c_theta = 2 zeta omega m_p a_p^2"),
    param!(23, "speed", speed, Tunable, "m/s", ZERO, None, "Forward speed V (> 0 in mode vehicle, >= 0 otherwise)"),
    param!(24, "steering_ratio", steering_ratio, Fixed, "1", ZERO, None, "Steering ratio: road-wheel angle = steer / steering_ratio (> 0)"),
    fixed!(25, "stop_on_wheel_lift", Type::Boolean, Slot::StopOnWheelLift, "When true, a step that reaches abs(load_transfer_ratio) >= 1 returns fmi2Discard and the FMU asks to terminate"),
    vehicle_param!(26, 0, "vehicle.sprung_mass", sprung_mass, "kg", ZERO, "Sprung mass m_s (> 0); its CG is at the tank bottom (single_unit only)"),
    vehicle_param!(27, 1, "vehicle.unsprung_mass", unsprung_mass, "kg", ZERO, "Unsprung mass m_u (>= 0); it does not roll (single_unit only)"),
    vehicle_param!(28, 2, "vehicle.front_axle_distance", front_axle_distance, "m", ZERO, "Distance from the CG to the front axle l_f (> 0; single_unit only)"),
    vehicle_param!(29, 3, "vehicle.rear_axle_distance", rear_axle_distance, "m", ZERO, "Distance from the CG to the rear axle l_r (> 0; single_unit only)"),
    vehicle_param!(30, 4, "vehicle.roll_inertia", roll_inertia, "kg.m2", ZERO, "Roll inertia of the sprung mass about its CG I_x (> 0; single_unit only)"),
    vehicle_param!(31, 5, "vehicle.roll_yaw_inertia", roll_yaw_inertia, "kg.m2", None, "Roll-yaw product of inertia I_xz (finite; single_unit only)"),
    vehicle_param!(32, 6, "vehicle.yaw_inertia", yaw_inertia, "kg.m2", ZERO, "Yaw inertia I_z without the liquid (> 0; single_unit only)"),
    vehicle_param!(33, 7, "vehicle.roll_stiffness", roll_stiffness, "N.m/rad", ZERO, "Total suspension roll stiffness k_phi (> 0; single_unit only)"),
    vehicle_param!(34, 8, "vehicle.roll_damping", roll_damping, "N.m.s/rad", ZERO, "Total suspension roll damping c_phi (>= 0; single_unit only)"),
    vehicle_param!(35, 9, "vehicle.sprung_cg_height", sprung_cg_height, "m", ZERO, "Height of the sprung CG (tank bottom) above the roll axis h_s (>= 0; single_unit only)"),
    vehicle_param!(36, 10, "vehicle.roll_axis_height", roll_axis_height, "m", ZERO, "Height of the roll axis above ground h_R (>= 0; single_unit only)"),
    vehicle_param!(37, 11, "vehicle.unsprung_cg_height", unsprung_cg_height, "m", ZERO, "Height of the unsprung CG above ground h_u (>= 0; single_unit only)"),
    vehicle_param!(38, 12, "vehicle.track_width", track_width, "m", ZERO, "Track width T (> 0; single_unit only)"),
    vehicle_param!(39, 13, "vehicle.front_cornering_stiffness", front_cornering_stiffness, "N/rad", ZERO, "Front axle cornering stiffness C_f (> 0; single_unit only)"),
    vehicle_param!(40, 14, "vehicle.rear_cornering_stiffness", rear_cornering_stiffness, "N/rad", ZERO, "Rear axle cornering stiffness C_r (> 0; single_unit only)"),
    param!(41, "solver.tolerance", solver.tolerance, Fixed, "1", Some(1e-14), Some(1e-2), "Relative tolerance per step of the internal Runge-Kutta solver (RK4(3) for communication steps of up to 5 ms, Dormand-Prince 5(4) beyond), in [1e-14, 1e-2]"),
    param!(42, "solver.max_step", solver.max_step, Fixed, "s", ZERO, None, "Largest internal solver step (> 0)"),
    fixed!(43, "liquid", Type::Enumeration(EnumType::Liquid), Slot::Liquid,
        "Liquid model: sloshing (the tank vehicle) or rigid (the ordinary truck, liquid frozen at its static centroid)"),
    fixed!(44, "tank", Type::Enumeration(EnumType::Tank), Slot::Tank,
        "Tank cross-section: a paper tank T1..T5 (Table 1; its axes override tank_half_width/tank_half_height) or custom (use them)"),
    output!(45, 13),
    // The derivatives of the single unit's continuous states (Model Exchange), in the order of
    // vehicle::State; for the tractor-semitrailer those of its states of the same meaning.
    derivative!(46, 0, "der(sideslip)", "rad/s", "Derivative of the sideslip angle beta (tractor_semitrailer: v_1' / V)"),
    derivative!(47, 1, "der(yaw_rate)", "rad/s2", "Yaw acceleration r' (tractor_semitrailer: the tractor's r_1')"),
    derivative!(48, 2, "der(roll_angle)", "rad/s", "Derivative of the roll angle (= roll_rate; tractor_semitrailer: th_s3')"),
    derivative!(49, 3, "der(roll_rate)", "rad/s2", "Roll acceleration phi'' (tractor_semitrailer: the semitrailer's th_s3'')"),
    derivative!(50, 4, "der(pendulum_angle)", "rad/s", "Derivative of the pendulum angle (= pendulum_rate; tractor_semitrailer: compartment 1's)"),
    derivative!(51, 5, "der(pendulum_rate)", "rad/s2", "Pendulum acceleration theta'' (tractor_semitrailer: compartment 1's)"),
    // The tractor tank-semitrailer (docs/model.md section 8).
    fixed!(52, "vehicle", Type::Enumeration(EnumType::Vehicle), Slot::Vehicle,
        "Vehicle: single_unit (the truck of parameters vehicle.* and tank_length) or tractor_semitrailer (the tractor-semitrailer of parameters tractor.* and semitrailer.*, its tank in four compartments); defaults from preset. Of the other parameters both use mode, liquid, pendulum_source, tank, tank_half_width, tank_half_height, liquid_density, slosh_damping_ratio, speed, steering_ratio and solver.*; a parameter set that the chosen vehicle does not use is named ignored once at the end of initialization (logEvents)"),
    fixed!(53, "compartment_fills", Type::Enumeration(EnumType::CompartmentFills), Slot::CompartmentFills,
        "Tractor_semitrailer: common (every compartment follows fill) or individual (compartment k follows fill_k); the single unit's one tank follows fill"),
    fill_input!(54, 0, "fill_1", "Liquid volume fraction of compartment 1 (front), 0..1 (tractor_semitrailer with compartment_fills = individual; ignored otherwise)"),
    fill_input!(55, 1, "fill_2", "Liquid volume fraction of compartment 2, 0..1 (tractor_semitrailer with compartment_fills = individual; ignored otherwise)"),
    fill_input!(56, 2, "fill_3", "Liquid volume fraction of compartment 3, 0..1 (tractor_semitrailer with compartment_fills = individual; ignored otherwise)"),
    fill_input!(57, 3, "fill_4", "Liquid volume fraction of compartment 4 (rear), 0..1 (tractor_semitrailer with compartment_fills = individual; ignored otherwise)"),
    output!(58, 14),
    output!(59, 15),
    output!(60, 16),
    output!(61, 17),
    output!(62, 18),
    output!(63, 19),
    output!(64, 20),
    output!(65, 21),
    output!(66, 22),
    output!(67, 23),
    output!(68, 24),
    output!(69, 25),
    output!(70, 26),
    output!(71, 27),
    output!(72, 28),
    output!(73, 29),
    // The tractor-semitrailer's further continuous states (Model Exchange) that are no output.
    state_local!(74, 6, "articulation_rate", "rad/s", "Articulation rate Gamma' (tractor_semitrailer only; single_unit: 0)"),
    state_local!(75, 7, "roll_rate_1", "rad/s", "Sprung roll rate th_s1' of the tractor front (tractor_semitrailer only; single_unit: 0)"),
    state_local!(76, 8, "roll_rate_2", "rad/s", "Sprung roll rate th_s2' of the tractor rear (tractor_semitrailer only; single_unit: 0)"),
    state_local!(77, 9, "unsprung_roll_rate_1", "rad/s", "Unsprung roll rate th_u1' of the steer axle (tractor_semitrailer only; single_unit: 0)"),
    state_local!(78, 10, "unsprung_roll_rate_2", "rad/s", "Unsprung roll rate th_u2' of the drive axles (tractor_semitrailer only; single_unit: 0)"),
    state_local!(79, 11, "unsprung_roll_rate_3", "rad/s", "Unsprung roll rate th_u3' of the semitrailer axles (tractor_semitrailer only; single_unit: 0)"),
    state_local!(80, 12, "pendulum_rate_2", "rad/s", "Trammel pendulum rate of compartment 2 (tractor_semitrailer only; single_unit: 0)"),
    state_local!(81, 13, "pendulum_rate_3", "rad/s", "Trammel pendulum rate of compartment 3 (tractor_semitrailer only; single_unit: 0)"),
    state_local!(82, 14, "pendulum_rate_4", "rad/s", "Trammel pendulum rate of compartment 4 (rear) (tractor_semitrailer only; single_unit: 0)"),
    // Their derivatives and those of the states among the tractor-semitrailer's outputs, in the
    // order of structure::STATE_NAMES.
    derivative!(83, 6, "der(articulation_rate)", "rad/s2", "Articulation acceleration Gamma'' (tractor_semitrailer; single_unit: 0)"),
    derivative!(84, 7, "der(roll_rate_1)", "rad/s2", "Sprung roll acceleration th_s1'' (tractor_semitrailer; single_unit: 0)"),
    derivative!(85, 8, "der(roll_rate_2)", "rad/s2", "Sprung roll acceleration th_s2'' (tractor_semitrailer; single_unit: 0)"),
    derivative!(86, 9, "der(unsprung_roll_rate_1)", "rad/s2", "Unsprung roll acceleration th_u1'' (tractor_semitrailer; single_unit: 0)"),
    derivative!(87, 10, "der(unsprung_roll_rate_2)", "rad/s2", "Unsprung roll acceleration th_u2'' (tractor_semitrailer; single_unit: 0)"),
    derivative!(88, 11, "der(unsprung_roll_rate_3)", "rad/s2", "Unsprung roll acceleration th_u3'' (tractor_semitrailer; single_unit: 0)"),
    derivative!(89, 12, "der(pendulum_rate_2)", "rad/s2", "Pendulum acceleration of compartment 2 (tractor_semitrailer; single_unit: 0)"),
    derivative!(90, 13, "der(pendulum_rate_3)", "rad/s2", "Pendulum acceleration of compartment 3 (tractor_semitrailer; single_unit: 0)"),
    derivative!(91, 14, "der(pendulum_rate_4)", "rad/s2", "Pendulum acceleration of compartment 4 (tractor_semitrailer; single_unit: 0)"),
    derivative!(92, 15, "der(articulation_angle)", "rad/s", "Derivative of the articulation angle (= articulation_rate; tractor_semitrailer; single_unit: 0)"),
    derivative!(93, 16, "der(roll_angle_1)", "rad/s", "Derivative of roll_angle_1 (= roll_rate_1; tractor_semitrailer; single_unit: 0)"),
    derivative!(94, 17, "der(roll_angle_2)", "rad/s", "Derivative of roll_angle_2 (= roll_rate_2; tractor_semitrailer; single_unit: 0)"),
    derivative!(95, 18, "der(unsprung_roll_angle_1)", "rad/s", "Derivative of unsprung_roll_angle_1 (= unsprung_roll_rate_1; tractor_semitrailer; single_unit: 0)"),
    derivative!(96, 19, "der(unsprung_roll_angle_2)", "rad/s", "Derivative of unsprung_roll_angle_2 (= unsprung_roll_rate_2; tractor_semitrailer; single_unit: 0)"),
    derivative!(97, 20, "der(unsprung_roll_angle_3)", "rad/s", "Derivative of unsprung_roll_angle_3 (= unsprung_roll_rate_3; tractor_semitrailer; single_unit: 0)"),
    derivative!(98, 21, "der(pendulum_angle_2)", "rad/s", "Derivative of pendulum_angle_2 (= pendulum_rate_2; tractor_semitrailer; single_unit: 0)"),
    derivative!(99, 22, "der(pendulum_angle_3)", "rad/s", "Derivative of pendulum_angle_3 (= pendulum_rate_3; tractor_semitrailer; single_unit: 0)"),
    derivative!(100, 23, "der(pendulum_angle_4)", "rad/s", "Derivative of pendulum_angle_4 (= pendulum_rate_4; tractor_semitrailer; single_unit: 0)"),
    // The parameter preset (docs/model.md sections 3, 5 and 8.10).
    fixed!(101, "preset", Type::Enumeration(EnumType::Preset), Slot::Preset,
        "Parameter preset of the vehicle: paper (the paper's truck and tractor-semitrailer) or typical (published class data, docs/model.md 8.10). The preset sets the defaults of the vehicle.*, tractor.* and semitrailer.* parameters (their start values are paper's) and a parameter set explicitly overrides it, whatever order they are set in. The cargo (liquid_density, tank, fills) is not the preset's"),
    // The tractor-semitrailer's own parameters (tractor_semitrailer only; named ignored at the end
    // of initialization when set with single_unit): the roll plane's rows (docs/model.md section
    // 3), then the yaw plane's (section 8).
    articulated_param!(102, 0),
    articulated_param!(103, 1),
    articulated_param!(104, 2),
    articulated_param!(105, 3),
    articulated_param!(106, 4),
    articulated_param!(107, 5),
    articulated_param!(108, 6),
    articulated_param!(109, 7),
    articulated_param!(110, 8),
    articulated_param!(111, 9),
    articulated_param!(112, 10),
    articulated_param!(113, 11),
    articulated_param!(114, 12),
    articulated_param!(115, 13),
    articulated_param!(116, 14),
    articulated_param!(117, 15),
    articulated_param!(118, 16),
    articulated_param!(119, 17),
    articulated_param!(120, 18),
    articulated_param!(121, 19),
    articulated_param!(122, 20),
    articulated_param!(123, 21),
    articulated_param!(124, 22),
    articulated_param!(125, 23),
    articulated_param!(126, 24),
    articulated_param!(127, 25),
    articulated_param!(128, 26),
    articulated_param!(129, 27),
    articulated_param!(130, 28),
    articulated_param!(131, 29),
    articulated_param!(132, 30),
    articulated_param!(133, 31),
    articulated_param!(134, 32),
    articulated_param!(135, 33),
    articulated_param!(136, 34),
    articulated_param!(137, 35),
    articulated_param!(138, 36),
    articulated_param!(139, 37),
    articulated_param!(140, 38),
    articulated_param!(141, 39),
    articulated_param!(142, 40),
    articulated_param!(143, 41),
    articulated_param!(144, 42),
    articulated_param!(145, 43),
    articulated_param!(146, 44),
    articulated_param!(147, 45),
    articulated_param!(148, 46),
    articulated_param!(149, 47),
    articulated_param!(150, 48),
    articulated_param!(151, 49),
    articulated_param!(152, 50),
    articulated_param!(153, 51),
    articulated_param!(154, 52),
    articulated_param!(155, 53),
    articulated_param!(156, 54),
    articulated_param!(157, 55),
    articulated_param!(158, 56),
    // Through the wheel lift (docs/model.md section 11; the single unit in Co-Simulation).
    fixed!(159, "contact", Type::Enumeration(EnumType::Contact), Slot::Contact,
        "Tyre contact: bilateral (default: section 5's model, the ground pulls on a lifted tyre) or unilateral (tyres that cannot pull: once a side is unloaded the whole unit pivots about its outer contact, a hybrid with its own lift and landing events, docs/model.md 11.2). Unilateral contact: single_unit in Co-Simulation only (refused with vehicle = tractor_semitrailer and in Model Exchange, whose continuous states and event indicators do not carry the pivot's degree of freedom and its landing impact)"),
    fixed!(160, "tyres", Type::Enumeration(EnumType::Tyres), Slot::Tyres,
        "Tyre model: linear (default: C alpha per axle) or magic_formula (the 315/80 R22.5 truck tyre's pure-slip Magic Formula with load sensitivity, per tyre at each side's load, friction road_friction; docs/model.md 11.1). With magic_formula the vehicle.*_cornering_stiffness (and tractor.*/semitrailer.cornering_stiffness_*) parameters are not used. magic_formula: single_unit in Co-Simulation with either contact, in Model Exchange with contact = bilateral (a continuous model on the six states of section 5); tractor_semitrailer with contact = bilateral in both interfaces, its axle groups with 1, 4 and 4 tyres per side (docs/model.md 11.4)"),
    param!(161, "road_friction", lift.road_friction, Fixed, "1", ZERO, Some(2.0),
        "Road friction lambda_mu of the magic_formula tyres, in (0, 2] (1: the tyre data's dry road; about 0.3-0.5 wet or icy); not used with linear tyres"),
    Variable {
        vr: 162,
        name: "tyres_per_side.front",
        ty: Type::Integer,
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        initial: Some(Initial::Exact),
        unit: None,
        min: Some(1.0),
        max: Some(4.0),
        description: "Tyres per side of the front axle, 1 (singles) to 4 (magic_formula tyres: the axle's load shared among them)",
        slot: Slot::TyresPerSide(0),
    },
    Variable {
        vr: 163,
        name: "tyres_per_side.rear",
        ty: Type::Integer,
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        initial: Some(Initial::Exact),
        unit: None,
        min: Some(1.0),
        max: Some(4.0),
        description: "Tyres per side of the rear axle, 1 to 4 (default 2: duals; magic_formula tyres: the axle's load shared among them)",
        slot: Slot::TyresPerSide(1),
    },
    output!(164, 30),
    output!(165, 31),
    output!(166, 32),
    output!(167, 33),
    output!(168, 34),
];

// The value reference of each row is its index: lookups are O(1) and never ambiguous.
const _: () = {
    let mut i = 0;
    while i < VARIABLES.len() {
        assert!(VARIABLES[i].vr as usize == i);
        i += 1;
    }
};

/// The row of a value reference.
pub fn variable(vr: u32) -> Option<&'static Variable> {
    VARIABLES.get(vr as usize)
}

/// The row of a name.
pub fn by_name(name: &str) -> Option<&'static Variable> {
    VARIABLES.iter().find(|v| v.name == name)
}

/// Unit definitions: name and SI base-unit exponents (kg, m, s, rad).
pub struct Unit {
    pub name: &'static str,
    pub kg: i32,
    pub m: i32,
    pub s: i32,
    pub rad: i32,
}

pub const UNITS: &[Unit] = &[
    Unit {
        name: "1",
        kg: 0,
        m: 0,
        s: 0,
        rad: 0,
    },
    Unit {
        name: "Hz",
        kg: 0,
        m: 0,
        s: -1,
        rad: 0,
    },
    Unit {
        name: "N",
        kg: 1,
        m: 1,
        s: -2,
        rad: 0,
    },
    Unit {
        name: "N.m",
        kg: 1,
        m: 2,
        s: -2,
        rad: 0,
    },
    Unit {
        name: "N.m.s/rad",
        kg: 1,
        m: 2,
        s: -1,
        rad: -1,
    },
    Unit {
        name: "N.m/rad",
        kg: 1,
        m: 2,
        s: -2,
        rad: -1,
    },
    Unit {
        name: "N/rad",
        kg: 1,
        m: 1,
        s: -2,
        rad: -1,
    },
    Unit {
        name: "kg",
        kg: 1,
        m: 0,
        s: 0,
        rad: 0,
    },
    Unit {
        name: "kg.m2",
        kg: 1,
        m: 2,
        s: 0,
        rad: 0,
    },
    Unit {
        name: "kg/m3",
        kg: 1,
        m: -3,
        s: 0,
        rad: 0,
    },
    Unit {
        name: "m",
        kg: 0,
        m: 1,
        s: 0,
        rad: 0,
    },
    Unit {
        name: "m/s",
        kg: 0,
        m: 1,
        s: -1,
        rad: 0,
    },
    Unit {
        name: "m/s2",
        kg: 0,
        m: 1,
        s: -2,
        rad: 0,
    },
    Unit {
        name: "rad",
        kg: 0,
        m: 0,
        s: 0,
        rad: 1,
    },
    Unit {
        name: "rad/s",
        kg: 0,
        m: 0,
        s: -1,
        rad: 1,
    },
    Unit {
        name: "rad/s2",
        kg: 0,
        m: 0,
        s: -2,
        rad: 1,
    },
    Unit {
        name: "s",
        kg: 0,
        m: 0,
        s: 1,
        rad: 0,
    },
];

/// Log categories of the FMU (`LogCategories`), in the order of the instance's enable flags.
pub const LOG_CATEGORIES: [(&str, &str); 3] = [
    ("logStatusError", "Errors: rejected calls and values, integration failures"),
    ("logStatusWarning", "Warnings, logged whatever the debug setting: values past a warning limit, loss of validity, wheel lift, extrapolated pendulum fit, early end by stop_on_wheel_lift"),
    ("logEvents", "Events: wheel lift, ignored experiment settings"),
];
