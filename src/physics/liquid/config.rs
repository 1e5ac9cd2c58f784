//! The load element's configuration and inputs (docs/model.md sections 10.1 and 10.3): the load
//! mode, the compartments and their tank, the host's point O, the solver, the kinematic inputs and
//! the fills, with their interface names and limits.

use super::{Motion, Vec3, MAX_BAYS, MAX_COMPARTMENTS};
use crate::params::{
    check_finite, check_fraction, check_non_negative, check_positive, ParamError, PendulumSource,
    SolverSettings,
};
use crate::tank::{TankPreset, TankSection};

/// Largest distance of the host's point O from the tank reference point R, per component [m].
pub const ORIGIN_LIMIT: f64 = 50.0;

/// What the element returns (docs/model.md section 10.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LoadMode {
    /// The pendulum model's wrench minus the rigid payload's (the host carries the liquid rigid).
    #[default]
    Increment,
    /// The whole liquid's wrench (the host carries no liquid).
    Full,
}

impl LoadMode {
    /// Every mode, in the order of the interfaces' codes.
    pub const ALL: [LoadMode; 2] = [LoadMode::Increment, LoadMode::Full];
    /// Interface name: `increment`, `full`.
    pub fn name(self) -> &'static str {
        match self {
            LoadMode::Increment => "increment",
            LoadMode::Full => "full",
        }
    }
    /// One line for the enumeration items and the documentation.
    pub fn description(self) -> &'static str {
        match self {
            LoadMode::Increment => {
                "the wrench of the sloshing liquid minus that of the rigid payload the host carries \
                 (liquid_mass_k at liquid_cg_k with liquid_inertia_k): 0 at rest; stable in an \
                 explicit coupling at any fill"
            }
            LoadMode::Full => {
                "the whole liquid's wrench (weight included); the host carries no liquid"
            }
        }
    }
}

/// The semitrailer's compartment volumes (= lengths), front to rear (section 8: 2:1:1:2).
pub const SEMITRAILER_VOLUMES: [f64; MAX_COMPARTMENTS] = [2.0, 1.0, 1.0, 2.0];

/// Everything the element needs besides its inputs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoadConfig {
    pub load_mode: LoadMode,
    /// The host's point O relative to the tank reference point R, in T [m].
    pub origin: Vec3<f64>,
    /// 1 (one tank) or 4 (the semitrailer's compartments, volumes 2:1:1:2, contiguous, front to
    /// rear, centred on R).
    pub compartments: usize,
    /// Custom tank cross-section (used when `tank_preset` is None).
    pub tank: TankSection,
    pub tank_preset: Option<TankPreset>,
    /// Length of the whole tank [m] (all compartments together).
    pub tank_length: f64,
    pub liquid_density: f64,
    pub pendulum_source: PendulumSource,
    /// Slosh damping ratio zeta [-] of every compartment.
    pub slosh_damping_ratio: f64,
    /// Longitudinal slosh (docs/model.md section 13): one surge spring-mass per bay. Off by
    /// default, so that section 10's results stay bit for bit; a host that brakes or accelerates
    /// switches it on.
    pub longitudinal_slosh: bool,
    /// Solid transverse baffles per compartment, equally spaced: b + 1 bays of L_k / (b + 1)
    /// (0 to `MAX_BAYS - 1`; orifices are not modelled).
    pub baffles_per_compartment: usize,
    /// Damping ratio of the surge spring-masses [-].
    pub longitudinal_damping_ratio: f64,
    pub solver: SolverSettings,
}

impl Default for LoadConfig {
    /// One compartment: the single unit's tank (T3's section, 5.3 m), water, O = R, increment.
    fn default() -> Self {
        Self {
            load_mode: LoadMode::Increment,
            origin: [0.0; 3],
            compartments: 1,
            tank: TankPreset::T3.section(),
            tank_preset: None,
            tank_length: 5.3,
            liquid_density: crate::WATER_DENSITY,
            pendulum_source: PendulumSource::Paper,
            slosh_damping_ratio: 0.0,
            longitudinal_slosh: false,
            baffles_per_compartment: 0,
            longitudinal_damping_ratio: 0.0,
            solver: SolverSettings::default(),
        }
    }
}

impl LoadConfig {
    /// The semitrailer's tank of section 8: four compartments over 12 m.
    pub fn semitrailer() -> Self {
        Self {
            compartments: 4,
            tank_length: crate::quasi_static::SemitrailerParams::default().tank_length,
            ..Self::default()
        }
    }

    /// The tank cross-section in use.
    pub fn section(&self) -> TankSection {
        self.tank_preset.map_or(self.tank, TankPreset::section)
    }

    /// Compartment lengths L_k [m] and stations x_k (centre of the compartment in front of R) [m].
    pub fn layout(&self) -> ([f64; MAX_COMPARTMENTS], [f64; MAX_COMPARTMENTS]) {
        let (mut len, mut x) = ([0.0; MAX_COMPARTMENTS], [0.0; MAX_COMPARTMENTS]);
        if self.compartments == 1 {
            len[0] = self.tank_length;
            return (len, x);
        }
        let total: f64 = SEMITRAILER_VOLUMES.iter().sum();
        let mut front = self.tank_length / 2.0;
        for k in 0..MAX_COMPARTMENTS {
            len[k] = self.tank_length * SEMITRAILER_VOLUMES[k] / total;
            x[k] = front - len[k] / 2.0;
            front -= len[k];
        }
        (len, x)
    }

    /// Validates every parameter; the first violation is returned.
    pub fn validate(&self) -> Result<(), ParamError> {
        TankSection::new(self.tank.a, self.tank.b)?;
        check_positive("tank_length", self.tank_length)?;
        check_positive("liquid_density", self.liquid_density)?;
        check_non_negative("slosh_damping_ratio", self.slosh_damping_ratio)?;
        check_non_negative(
            "longitudinal_damping_ratio",
            self.longitudinal_damping_ratio,
        )?;
        if self.baffles_per_compartment >= MAX_BAYS {
            return Err(ParamError::new(
                "baffles_per_compartment",
                self.baffles_per_compartment as f64,
                format!("must be at most {}", MAX_BAYS - 1),
            ));
        }
        if self.compartments != 1 && self.compartments != MAX_COMPARTMENTS {
            return Err(ParamError::new(
                "compartments",
                self.compartments as f64,
                "must be 1 or 4",
            ));
        }
        for (name, v) in ["origin_x", "origin_y", "origin_z"].iter().zip(self.origin) {
            if !(v.abs() <= ORIGIN_LIMIT) {
                return Err(ParamError::new(
                    name,
                    v,
                    format!(
                        "must be finite, within {ORIGIN_LIMIT} m of the tank reference point R"
                    ),
                ));
            }
        }
        self.solver.validate()
    }
}

/// The inputs, held constant over a step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoadInputs {
    pub motion: Motion,
    /// Volume fraction per compartment [-] (only the first `compartments` are used).
    pub fills: [f64; MAX_COMPARTMENTS],
}

impl Default for LoadInputs {
    /// At rest on level ground (f = (0, 0, g)), every compartment at fill 0.6.
    fn default() -> Self {
        Self {
            motion: Motion {
                specific_force: [0.0, 0.0, crate::G],
                angular_velocity: [0.0; 3],
                angular_acceleration: [0.0; 3],
            },
            fills: [0.6; MAX_COMPARTMENTS],
        }
    }
}

/// Interface names of the kinematic inputs, in the order of [`LoadInputs::kinematics`].
pub const KINEMATIC_INPUTS: [&str; 9] = [
    "specific_force_x",
    "specific_force_y",
    "specific_force_z",
    "angular_velocity_x",
    "angular_velocity_y",
    "angular_velocity_z",
    "angular_acceleration_x",
    "angular_acceleration_y",
    "angular_acceleration_z",
];

/// Interface names of the wrench's components, in the order of [`Wrench::components`].
pub const WRENCH_OUTPUTS: [&str; 6] = [
    "force_x", "force_y", "force_z", "moment_x", "moment_y", "moment_z",
];

impl LoadInputs {
    /// The nine kinematic inputs, in the order of [`KINEMATIC_INPUTS`].
    pub fn kinematics(&self) -> [f64; 9] {
        let m = &self.motion;
        let (f, w, a) = (m.specific_force, m.angular_velocity, m.angular_acceleration);
        [f[0], f[1], f[2], w[0], w[1], w[2], a[0], a[1], a[2]]
    }

    /// Inputs with the kinematics `k` (order of [`KINEMATIC_INPUTS`]) and these fills.
    pub fn from_kinematics(k: [f64; 9], fills: [f64; MAX_COMPARTMENTS]) -> Self {
        Self {
            motion: Motion {
                specific_force: [k[0], k[1], k[2]],
                angular_velocity: [k[3], k[4], k[5]],
                angular_acceleration: [k[6], k[7], k[8]],
            },
            fills,
        }
    }

    /// Validates the inputs (finite kinematics; fills in [0, 1]).
    #[inline]
    pub fn validate(&self) -> Result<(), ParamError> {
        // A sum of finite values is finite unless it overflows; only a non-finite sum (or a fill
        // out of [0, 1]) looks for the culprit.
        let fills_ok = self.fills.iter().all(|f| (0.0..=1.0).contains(f));
        if self.kinematics().iter().sum::<f64>().is_finite() && fills_ok {
            Ok(())
        } else {
            Err(self.culprit())
        }
    }

    /// The refusal of inputs that [`LoadInputs::validate`] found wrong: the first non-finite
    /// kinematic input, else the first fill out of [0, 1], else the largest input (a sum that
    /// overflows).
    #[cold]
    #[inline(never)]
    fn culprit(&self) -> ParamError {
        let k = self.kinematics();
        KINEMATIC_INPUTS
            .iter()
            .zip(k)
            .find_map(|(name, v)| check_finite(name, v).err())
            .or_else(|| {
                self.fills
                    .iter()
                    .enumerate()
                    .find_map(|(k, f)| check_fraction(FILL_NAMES[k], *f).err())
            })
            .unwrap_or_else(|| {
                let (name, v) = KINEMATIC_INPUTS
                    .iter()
                    .zip(k)
                    .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
                    .expect("nine inputs");
                ParamError::new(name, v, "makes the inputs' sum overflow (beyond 1e308)")
            })
    }
}

/// Interface names of the per-compartment fills.
pub const FILL_NAMES: [&str; MAX_COMPARTMENTS] = ["fill_1", "fill_2", "fill_3", "fill_4"];
