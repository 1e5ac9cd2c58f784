//! Parameters with defaults (the paper's Table 3 truck, MODEL.md section 5) and the one place that
//! names each limit and writes each error message. Every face (FMU, C ABI, CLI) validates through
//! [`ModelConfig::validate`] and the `check_*` helpers here.

use std::fmt;

use crate::tank::{TankPreset, TankSection};

/// A rejected value: names the variable, the value and the limit it broke.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamError {
    /// Name of the variable as the interfaces spell it (e.g. `vehicle.sprung_mass`).
    pub name: String,
    /// The rejected value.
    pub value: f64,
    /// The limit, in words (e.g. "must be finite and > 0").
    pub limit: String,
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} = {} is invalid: {}",
            self.name, self.value, self.limit
        )
    }
}

impl std::error::Error for ParamError {}

impl ParamError {
    pub fn new(name: &str, value: f64, limit: impl Into<String>) -> Self {
        Self {
            name: name.to_string(),
            value,
            limit: limit.into(),
        }
    }
}

/// `value` must be finite.
pub fn check_finite(name: &str, value: f64) -> Result<f64, ParamError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(ParamError::new(name, value, "must be finite"))
    }
}

/// `value` must be finite and > 0.
pub fn check_positive(name: &str, value: f64) -> Result<f64, ParamError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(ParamError::new(name, value, "must be finite and > 0"))
    }
}

/// `value` must be finite and >= 0.
pub fn check_non_negative(name: &str, value: f64) -> Result<f64, ParamError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(ParamError::new(name, value, "must be finite and >= 0"))
    }
}

/// `value` must lie in [0, 1].
pub fn check_fraction(name: &str, value: f64) -> Result<f64, ParamError> {
    if (0.0..=1.0).contains(&value) {
        Ok(value)
    } else {
        Err(ParamError::new(name, value, "must lie in [0, 1]"))
    }
}

/// Operating mode of the dynamic model (MODEL.md section 5, "Modes").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Mode {
    /// Yaw-roll-slosh truck driven by the steer input.
    #[default]
    Vehicle,
    /// Roll and slosh of the sprung body driven by a prescribed lateral acceleration; no yaw.
    RollPlane,
    /// Slosh in a tank that does not roll, driven by a prescribed lateral acceleration.
    Tank,
}

impl Mode {
    pub const ALL: [Mode; 3] = [Mode::Vehicle, Mode::RollPlane, Mode::Tank];
    /// Interface name: `vehicle`, `roll_plane`, `tank`.
    pub fn name(self) -> &'static str {
        match self {
            Mode::Vehicle => "vehicle",
            Mode::RollPlane => "roll_plane",
            Mode::Tank => "tank",
        }
    }
}

/// How the liquid is modelled.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LiquidModel {
    /// Fixed mass plus trammel pendulum (the tank vehicle).
    #[default]
    Sloshing,
    /// All liquid rigid at its static centroid (the paper's "ordinary truck"); no slosh DOF.
    Rigid,
}

impl LiquidModel {
    /// Every model, in the order of the interfaces' codes.
    pub const ALL: [LiquidModel; 2] = [LiquidModel::Sloshing, LiquidModel::Rigid];
    /// Interface name: `sloshing`, `rigid`.
    pub fn name(self) -> &'static str {
        match self {
            LiquidModel::Sloshing => "sloshing",
            LiquidModel::Rigid => "rigid",
        }
    }
}

coded_enum!(LiquidModel);
coded_enum!(Mode);
coded_enum!(PendulumSource);

/// Where the trammel-pendulum parameters come from (MODEL.md section 4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PendulumSource {
    /// The paper's eq (39) fit with the repaired digits.
    #[default]
    Paper,
    /// First antisymmetric mode of 2-D linear potential sloshing, solved by finite elements.
    Modal,
}

impl PendulumSource {
    /// Parses `paper` or `modal`.
    pub fn parse(s: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|p| p.name() == s)
    }

    /// Every source, in the order of the FMU's enumeration items.
    pub const ALL: [PendulumSource; 2] = [PendulumSource::Paper, PendulumSource::Modal];
    /// One line on what the source is.
    pub fn description(self) -> &'static str {
        match self {
            PendulumSource::Paper => {
                "the paper's eq (39) fit, valid for height fill 0.4-0.9 and a/b 1-2"
            }
            PendulumSource::Modal => {
                "first antisymmetric mode of linear potential sloshing (finite elements), any fill"
            }
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            PendulumSource::Paper => "paper",
            PendulumSource::Modal => "modal",
        }
    }
}

/// The single-unit tank truck of the paper's Table 3 (values marked * in MODEL.md are assumptions).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TruckParams {
    /// Sprung mass m_s [kg]; its CG is at the tank bottom.
    pub sprung_mass: f64,
    /// Unsprung mass m_u [kg]; it does not roll.
    pub unsprung_mass: f64,
    /// Distance from the reference point (CG) to the front axle l_f [m].
    pub front_axle_distance: f64,
    /// Distance from the reference point (CG) to the rear axle l_r [m].
    pub rear_axle_distance: f64,
    /// Roll inertia of the sprung mass about its own CG I_x [kg m^2].
    pub roll_inertia: f64,
    /// Roll-yaw product of inertia I_xz [kg m^2].
    pub roll_yaw_inertia: f64,
    /// Yaw inertia I_z [kg m^2] (without the liquid, which adds (m_f + m_p) L^2 / 12).
    pub yaw_inertia: f64,
    /// Total suspension roll stiffness k_phi = k_ff + k_fr [N m/rad].
    pub roll_stiffness: f64,
    /// Total suspension roll damping c_phi = c_ff + c_fr [N m s/rad].
    pub roll_damping: f64,
    /// Height of the sprung CG (= tank bottom) above the roll axis h_s [m] (*).
    pub sprung_cg_height: f64,
    /// Height of the roll axis above ground h_R [m] (*).
    pub roll_axis_height: f64,
    /// Height of the unsprung CG above ground h_u [m] (*).
    pub unsprung_cg_height: f64,
    /// Track width T [m] (*).
    pub track_width: f64,
    /// Front axle cornering stiffness C_f [N/rad] (*).
    pub front_cornering_stiffness: f64,
    /// Rear axle cornering stiffness C_r [N/rad] (*).
    pub rear_cornering_stiffness: f64,
}

impl Default for TruckParams {
    fn default() -> Self {
        Self {
            sprung_mass: 5240.0,
            unsprung_mass: 1565.0,
            front_axle_distance: 3.0,
            rear_axle_distance: 2.0,
            roll_inertia: 2251.0,
            roll_yaw_inertia: 1919.0,
            yaw_inertia: 41823.0,
            roll_stiffness: 140_000.0 + 202_000.0,
            roll_damping: 6050.0 + 900.0,
            sprung_cg_height: 0.45,
            roll_axis_height: 0.70,
            unsprung_cg_height: 0.50,
            track_width: 1.86,
            front_cornering_stiffness: 300_000.0,
            rear_cornering_stiffness: 600_000.0,
        }
    }
}

impl TruckParams {
    /// Validates every field; the error names the field as `vehicle.<name>`.
    pub fn validate(&self) -> Result<(), ParamError> {
        check_positive("vehicle.sprung_mass", self.sprung_mass)?;
        check_non_negative("vehicle.unsprung_mass", self.unsprung_mass)?;
        check_positive("vehicle.front_axle_distance", self.front_axle_distance)?;
        check_positive("vehicle.rear_axle_distance", self.rear_axle_distance)?;
        check_positive("vehicle.roll_inertia", self.roll_inertia)?;
        check_finite("vehicle.roll_yaw_inertia", self.roll_yaw_inertia)?;
        check_positive("vehicle.yaw_inertia", self.yaw_inertia)?;
        check_positive("vehicle.roll_stiffness", self.roll_stiffness)?;
        check_non_negative("vehicle.roll_damping", self.roll_damping)?;
        check_non_negative("vehicle.sprung_cg_height", self.sprung_cg_height)?;
        check_non_negative("vehicle.roll_axis_height", self.roll_axis_height)?;
        check_non_negative("vehicle.unsprung_cg_height", self.unsprung_cg_height)?;
        check_positive("vehicle.track_width", self.track_width)?;
        check_positive(
            "vehicle.front_cornering_stiffness",
            self.front_cornering_stiffness,
        )?;
        check_positive(
            "vehicle.rear_cornering_stiffness",
            self.rear_cornering_stiffness,
        )?;
        Ok(())
    }
}

/// Settings of the internal integrator (an embedded Runge-Kutta pair with error control).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolverSettings {
    /// The embedded pair (default `Auto`: RK4(3) for calls of up to 5 ms, Dormand-Prince 5(4) for
    /// longer ones; see [`crate::integrate::Method`]).
    pub method: crate::integrate::Method,
    /// Relative tolerance per step [-].
    pub tolerance: f64,
    /// Largest internal step [s].
    pub max_step: f64,
}

impl Default for SolverSettings {
    fn default() -> Self {
        Self {
            method: crate::integrate::Method::Auto,
            tolerance: 1e-8,
            max_step: 0.05,
        }
    }
}

impl SolverSettings {
    pub fn validate(&self) -> Result<(), ParamError> {
        if !(self.tolerance.is_finite() && self.tolerance >= 1e-14 && self.tolerance <= 1e-2) {
            return Err(ParamError::new(
                "solver.tolerance",
                self.tolerance,
                "must lie in [1e-14, 1e-2]",
            ));
        }
        check_positive("solver.max_step", self.max_step)?;
        Ok(())
    }
}

/// Everything the dynamic model needs besides its inputs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModelConfig {
    pub mode: Mode,
    /// Tank cross-section (default T3).
    pub tank: TankSection,
    /// Tank length L [m] (default 5.3 m, the truck's).
    pub tank_length: f64,
    /// Liquid density rho [kg/m^3].
    pub liquid_density: f64,
    pub liquid: LiquidModel,
    pub pendulum_source: PendulumSource,
    /// Slosh damping ratio zeta [-]: c_theta = 2 zeta omega m_p a_p^2.
    pub slosh_damping_ratio: f64,
    /// Forward speed V [m/s] (vehicle mode).
    pub speed: f64,
    /// Steering ratio: road-wheel angle = steer / steering_ratio [-].
    pub steering_ratio: f64,
    pub truck: TruckParams,
    pub solver: SolverSettings,
}

impl Default for ModelConfig {
    fn default() -> Self {
        Self {
            mode: Mode::Vehicle,
            tank: TankPreset::T3.section(),
            tank_length: 5.3,
            liquid_density: crate::WATER_DENSITY,
            liquid: LiquidModel::Sloshing,
            pendulum_source: PendulumSource::Paper,
            slosh_damping_ratio: 0.0,
            speed: 20.0,
            steering_ratio: 1.0,
            truck: TruckParams::default(),
            solver: SolverSettings::default(),
        }
    }
}

impl ModelConfig {
    /// Validates every parameter; the first violation is returned.
    pub fn validate(&self) -> Result<(), ParamError> {
        TankSection::new(self.tank.a, self.tank.b)?;
        check_positive("tank_length", self.tank_length)?;
        check_positive("liquid_density", self.liquid_density)?;
        check_non_negative("slosh_damping_ratio", self.slosh_damping_ratio)?;
        if self.mode == Mode::Vehicle {
            check_positive("speed", self.speed)?;
        } else {
            check_non_negative("speed", self.speed)?;
        }
        check_positive("steering_ratio", self.steering_ratio)?;
        self.truck.validate()?;
        self.solver.validate()
    }
}
