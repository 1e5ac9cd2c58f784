//! LiquidLoad, the second model the FMU library serves (docs/model.md section 10): the liquid
//! alone as a load element for a host's vehicle model (`crate::liquid::LiquidLoad`). The host
//! sends the tank's motion (specific force at its point O, angular velocity and acceleration,
//! all in the tank frame T) and the fills; the element returns the liquid's force and moment on
//! the tank about O, the pendulums' angles and rates, their frequencies, and (as calculated
//! parameters) the rigid payload the host carries in "increment" mode.
//!
//! The model is chosen at instantiation by the GUID (FMI 2.0) or instantiation token (FMI 3.0)
//! of `LiquidLoad.fmu` / `LiquidLoad3.fmu`; the instance machinery (`super::instance::Core`:
//! state machine, logging, bad-input rules, FMU states) is the one TankerSlosh uses, with this
//! module's [`Element`] in place of the vehicle and [`variables::VARIABLES`] in place of its
//! table. No equations live here: they are the core's.
//!
//! - [`variables`]: THE LiquidLoad variable table (both model descriptions, the documentation
//!   page and the get/set dispatch are generated from it);
//! - [`structure`]: the 24 continuous states of Model Exchange (the pendulums' eight, the
//!   surge's sixteen) and the dependencies of `ModelStructure`;
//! - [`instance`]: the instance's LiquidLoad paths (values, steps, Model Exchange, directional
//!   derivatives, FMU states).

pub mod instance;
pub mod structure;
pub mod variables;

use super::plant::CompartmentFills;
use super::variables::{tank_code, tank_of_code, EnumType};
use crate::liquid::{
    LiquidLoad, LoadConfig, LoadInputs, LoadMode, LoadOutputs, LoadSnapshot, LoadState, Payload,
    SurgeModes, FILL_NAMES, KINEMATIC_INPUTS, MAX_COMPARTMENTS, STATE_NAMES, SURGE_MODES,
    SURGE_MODE_NAMES,
};
use crate::params::{check_finite, check_fraction, ParamError};
use crate::{Error, PendulumSource};

/// Model identifier and name of LiquidLoad's archives.
pub const MODEL_IDENTIFIER: &str = "LiquidLoad";
/// One line on the model, for both model descriptions.
pub const DESCRIPTION: &str = "Load element of a partially filled tank (docs/model.md section 10): the host sends the tank's motion, the FMU returns the sloshing liquid's force and moment";

/// Number of the pendulums' continuous states (theta_k, theta_k' of four compartments).
pub const N_PENDULUM_STATES: usize = 2 * MAX_COMPARTMENTS;

/// Number of continuous states of Model Exchange: the pendulums' ([`STATE_NAMES`]), then the
/// surge coordinates ([`SURGE_MODE_NAMES`]; 0 with derivative 0 without longitudinal slosh).
pub const N_STATES: usize = N_PENDULUM_STATES + SURGE_MODES;

/// Number of the derivatives and outputs one evaluation gives ([`N_STATES`], then
/// [`OUTPUT_NAMES`]).
pub const N_VALUES: usize = N_STATES + OUTPUT_NAMES.len();

/// LiquidLoad's configuration: the core's plus the choice of fills.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LoadFmuConfig {
    pub load: LoadConfig,
    pub compartment_fills: CompartmentFills,
}

impl LoadFmuConfig {
    /// The FMI value of Enumeration parameter `t` (0 for a type LiquidLoad does not have).
    pub fn code(&self, t: EnumType) -> i32 {
        match t {
            EnumType::LoadMode => self.load.load_mode.code(),
            EnumType::PendulumSource => self.load.pendulum_source.code(),
            EnumType::Tank => tank_code(self.load.tank_preset),
            EnumType::CompartmentFills => self.compartment_fills.code(),
            _ => 0,
        }
    }

    /// Sets Enumeration parameter `t` to the item of FMI value `code`; false when it is none.
    pub fn set_code(&mut self, t: EnumType, code: i32) -> bool {
        let ok = match t {
            EnumType::LoadMode => LoadMode::from_code(code).map(|m| self.load.load_mode = m),
            EnumType::PendulumSource => {
                PendulumSource::from_code(code).map(|p| self.load.pendulum_source = p)
            }
            EnumType::Tank => tank_of_code(code).map(|t| self.load.tank_preset = t),
            EnumType::CompartmentFills => {
                CompartmentFills::from_code(code).map(|f| self.compartment_fills = f)
            }
            _ => None,
        };
        ok.is_some()
    }
}

/// LiquidLoad's inputs: the nine kinematic inputs ([`KINEMATIC_INPUTS`]), `fill` and
/// `fill_1`..`fill_4`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoadFmuInputs {
    pub kinematics: [f64; 9],
    pub fill: f64,
    pub fills: [f64; MAX_COMPARTMENTS],
}

impl Default for LoadFmuInputs {
    /// The core's: at rest on level ground, every fill 0.6.
    fn default() -> Self {
        let d = LoadInputs::default();
        Self {
            kinematics: d.kinematics(),
            fill: d.fills[0],
            fills: d.fills,
        }
    }
}

impl LoadFmuInputs {
    /// Every input checked, `fill_1`..`fill_4` whether or not they are read (an error names the
    /// variable, the value and the limit).
    #[inline]
    pub fn validate(&self) -> Result<(), ParamError> {
        // As the core's inputs (`LoadInputs::validate`): a finite sum and fills in [0, 1] pass;
        // anything else looks for the culprit.
        let fraction = |f: &f64| (0.0..=1.0).contains(f);
        let ok = self.kinematics.iter().sum::<f64>().is_finite()
            && fraction(&self.fill)
            && self.fills.iter().all(fraction);
        if ok {
            Ok(())
        } else {
            self.culprit()
        }
    }

    /// The first input that [`LoadFmuInputs::validate`] refuses, by name with its limit (the core
    /// names the largest kinematic input when only their sum overflows).
    #[cold]
    #[inline(never)]
    fn culprit(&self) -> Result<(), ParamError> {
        for (name, v) in KINEMATIC_INPUTS.iter().zip(self.kinematics) {
            check_finite(name, v)?;
        }
        check_fraction("fill", self.fill)?;
        for (name, v) in FILL_NAMES.iter().zip(self.fills) {
            check_fraction(name, v)?;
        }
        self.load_inputs(CompartmentFills::Individual).validate()
    }

    /// The core's inputs under `fills`.
    pub fn load_inputs(&self, fills: CompartmentFills) -> LoadInputs {
        LoadInputs::from_kinematics(
            self.kinematics,
            match fills {
                CompartmentFills::Common => [self.fill; MAX_COMPARTMENTS],
                CompartmentFills::Individual => self.fills,
            },
        )
    }
}

/// Names of the outputs, in the order of [`output_value`]: the wrench ([`crate::liquid::WRENCH_OUTPUTS`]),
/// then per compartment the pendulum angles, rates and slosh frequencies, the surge frequencies
/// and displacements.
pub const OUTPUT_NAMES: [&str; 6 + 5 * MAX_COMPARTMENTS] = [
    "force_x",
    "force_y",
    "force_z",
    "moment_x",
    "moment_y",
    "moment_z",
    "pendulum_angle_1",
    "pendulum_angle_2",
    "pendulum_angle_3",
    "pendulum_angle_4",
    "pendulum_rate_1",
    "pendulum_rate_2",
    "pendulum_rate_3",
    "pendulum_rate_4",
    "slosh_frequency_1",
    "slosh_frequency_2",
    "slosh_frequency_3",
    "slosh_frequency_4",
    "surge_frequency_1",
    "surge_frequency_2",
    "surge_frequency_3",
    "surge_frequency_4",
    "surge_displacement_1",
    "surge_displacement_2",
    "surge_displacement_3",
    "surge_displacement_4",
];

/// Output `i` of [`OUTPUT_NAMES`].
pub fn output_value(o: &LoadOutputs, i: usize) -> f64 {
    let k = (i.saturating_sub(6)) % MAX_COMPARTMENTS;
    match i {
        0..=5 => o.wrench.components()[i],
        6..=9 => o.pendulum_angles[k],
        10..=13 => o.pendulum_rates[k],
        14..=17 => o.slosh_frequencies[k],
        18..=21 => o.surge_frequencies[k],
        22..=25 => o.surge_displacements[k],
        _ => f64::NAN,
    }
}

/// Number of the payload's values per compartment (mass, centroid x, y, z, inertia).
pub const PAYLOAD_VALUES: usize = 5;

/// Value `j` ([`PAYLOAD_VALUES`] per compartment, compartment-major) of the payloads.
pub fn payload_value(p: &Payload, j: usize) -> f64 {
    match j % PAYLOAD_VALUES {
        0 => p.mass,
        1..=3 => p.centroid[j % PAYLOAD_VALUES - 1],
        _ => p.inertia,
    }
}

/// The model behind a LiquidLoad instance: the core's element under the FMU's configuration and
/// inputs.
#[derive(Debug, Clone)]
pub struct Element {
    config: LoadFmuConfig,
    inputs: LoadFmuInputs,
    model: LiquidLoad,
}

/// Time, states and inputs of an element: enough to continue bit for bit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElementState {
    pub config: LoadFmuConfig,
    pub inputs: LoadFmuInputs,
    pub snapshot: LoadSnapshot,
    /// The surge coordinates of Model Exchange's host (with `snapshot.x` its pendulum states);
    /// in Co-Simulation the element's own.
    pub me_surge: SurgeModes,
}

impl Element {
    /// An element at time 0, the liquid at rest.
    pub fn new(config: LoadFmuConfig, inputs: LoadFmuInputs) -> Result<Self, Error> {
        inputs.validate()?;
        let model = LiquidLoad::new(config.load, inputs.load_inputs(config.compartment_fills))?;
        Ok(Self {
            config,
            inputs,
            model,
        })
    }

    /// The element at the start values.
    pub fn start() -> Self {
        Self::new(LoadFmuConfig::default(), LoadFmuInputs::default())
            .expect("the core's defaults are valid")
    }

    pub fn config(&self) -> &LoadFmuConfig {
        &self.config
    }
    pub fn inputs(&self) -> LoadFmuInputs {
        self.inputs
    }
    pub fn model(&self) -> &LiquidLoad {
        &self.model
    }
    pub fn time(&self) -> f64 {
        self.model.time()
    }

    /// Sets the inputs; on error nothing changes.
    pub fn set_inputs(&mut self, inputs: &LoadFmuInputs) -> Result<(), Error> {
        inputs.validate()?;
        self.model
            .set_inputs(inputs.load_inputs(self.config.compartment_fills))?;
        self.inputs = *inputs;
        Ok(())
    }

    /// Sets configuration and inputs as one change (the state kept); on error nothing changes.
    pub fn set_config_and_inputs(
        &mut self,
        config: LoadFmuConfig,
        inputs: LoadFmuInputs,
    ) -> Result<(), Error> {
        inputs.validate()?;
        let before = self.model.clone();
        self.model
            .set_config(config.load)
            .and_then(|()| {
                self.model
                    .set_inputs(inputs.load_inputs(config.compartment_fills))
            })
            .inspect_err(|_| self.model = before)?;
        (self.config, self.inputs) = (config, inputs);
        Ok(())
    }

    pub fn set_time(&mut self, t: f64) -> Result<(), Error> {
        self.model.set_time(t)
    }

    pub fn step(&mut self, dt: f64) -> Result<(), Error> {
        self.model.step(dt).map(|_| ())
    }

    /// Output `i` of [`OUTPUT_NAMES`] at the current time, state and inputs.
    pub fn output(&self, i: usize) -> f64 {
        output_value(self.model.outputs(), i)
    }

    /// Calculated parameter `j` (see [`payload_value`]).
    pub fn payload(&self, j: usize) -> f64 {
        payload_value(&self.model.payload(j / PAYLOAD_VALUES), j)
    }

    /// The continuous states of Model Exchange, in the order of [`state_name`]: the pendulums',
    /// then the surge coordinates.
    pub fn me_state(&self) -> [f64; N_STATES] {
        join(self.model.state(), &self.model.surge_modes())
    }

    /// Sets time and continuous states; on error nothing changes.
    pub fn set_me_state(&mut self, time: f64, x: &[f64; N_STATES]) -> Result<(), Error> {
        let t0 = self.model.time();
        self.model.set_time(time)?;
        let (p, m) = split(x);
        self.model.set_states(&p, &m).inspect_err(|_| {
            let _ = self.model.set_time(t0);
        })
    }

    /// The derivatives at the continuous states `x` (not set), with the current inputs.
    pub fn me_rhs(&self, x: &[f64; N_STATES]) -> [f64; N_STATES] {
        let (p, m) = split(x);
        join(&self.model.rhs(&p), &self.model.surge_modes_rhs(&m))
    }

    /// Time, states and inputs.
    pub fn save(&self) -> ElementState {
        ElementState {
            config: self.config,
            inputs: self.inputs,
            snapshot: self.model.snapshot(),
            me_surge: self.model.surge_modes(),
        }
    }

    /// The element a saved state describes, built from scratch.
    pub fn restored(s: &ElementState) -> Result<Self, Error> {
        let mut e = Self::new(s.config, s.inputs)?;
        let mut snap = s.snapshot;
        snap.inputs = s.inputs.load_inputs(s.config.compartment_fills);
        e.model.set_snapshot(&snap)?;
        Ok(e)
    }

    /// The same element with the inputs `inputs` and continuous states `x` (time kept), for
    /// the fill's central differences.
    fn perturbed(&self, inputs: &LoadFmuInputs, x: &[f64; N_STATES]) -> Result<Self, Error> {
        let mut e = self.clone();
        e.set_inputs(inputs)?;
        e.set_me_state(self.time(), x)?;
        Ok(e)
    }

    /// The derivatives and the outputs of [`OUTPUT_NAMES`] at `x` with these inputs.
    fn evaluate(
        &self,
        inputs: &LoadFmuInputs,
        x: &[f64; N_STATES],
    ) -> Result<[f64; N_VALUES], Error> {
        let e = self.perturbed(inputs, x)?;
        let d = e.me_rhs(&e.me_state());
        Ok(std::array::from_fn(|i| {
            if i < N_STATES {
                d[i]
            } else {
                e.output(i - N_STATES)
            }
        }))
    }

    /// d/d `fill` (k = None) or d/d `fill_k` (Some(k), 0-based) of the derivatives and outputs
    /// (the derivatives, then [`OUTPUT_NAMES`]) at `x`: the fill enters through the pendulum
    /// parameters (tank geometry, eq (39) or the modal table), so this is a fourth-order
    /// central difference with step 1e-3 (second order, one-sided, within 2e-3 of an empty or
    /// full tank), as TankerSlosh's `fill_sensitivity`, not automatic differentiation.
    pub fn fill_sensitivity(
        &self,
        k: Option<usize>,
        x: &[f64; N_STATES],
    ) -> Result<[f64; N_VALUES], Error> {
        const H: f64 = 1e-3;
        let f0 = k.map_or(self.inputs.fill, |k| self.inputs.fills[k]);
        let stencil: &[(f64, f64)] = if f0 - 2.0 * H >= 0.0 && f0 + 2.0 * H <= 1.0 {
            &[
                (-2.0, 1.0 / 12.0),
                (-1.0, -8.0 / 12.0),
                (1.0, 8.0 / 12.0),
                (2.0, -1.0 / 12.0),
            ]
        } else if f0 + 2.0 * H <= 1.0 {
            &[(0.0, -1.5), (1.0, 2.0), (2.0, -0.5)]
        } else {
            &[(0.0, 1.5), (-1.0, -2.0), (-2.0, 0.5)]
        };
        let mut sum = [0.0; N_VALUES];
        for (step, w) in stencil {
            let mut u = self.inputs;
            match k {
                None => u.fill = f0 + step * H,
                Some(k) => u.fills[k] = f0 + step * H,
            }
            let v = self.evaluate(&u, x)?;
            for (s, v) in sum.iter_mut().zip(v) {
                *s += w * v / H;
            }
        }
        Ok(sum)
    }
}

/// The name of continuous state `i`: the pendulums' ([`STATE_NAMES`]), then the surge
/// coordinates ([`SURGE_MODE_NAMES`]).
pub fn state_name(i: usize) -> &'static str {
    if i < N_PENDULUM_STATES {
        STATE_NAMES[i]
    } else {
        SURGE_MODE_NAMES[i - N_PENDULUM_STATES]
    }
}

/// The continuous states of Model Exchange of the pendulums' `x` and the surge coordinates `m`.
pub fn join(x: &LoadState, m: &SurgeModes) -> [f64; N_STATES] {
    std::array::from_fn(|i| {
        if i < N_PENDULUM_STATES {
            x[i]
        } else {
            m[i - N_PENDULUM_STATES]
        }
    })
}

/// The pendulums' states and the surge coordinates of Model Exchange's states `x`.
pub fn split(x: &[f64; N_STATES]) -> (LoadState, SurgeModes) {
    (
        LoadState::from_fn(|i, _| x[i]),
        std::array::from_fn(|i| x[N_PENDULUM_STATES + i]),
    )
}

/// What LiquidLoad's documentation page says of its behaviour (both FMI versions).
pub const BEHAVIOUR: &[&str] = &[
    "DoStep integrates the pendulums from the current time to t + h with the internal embedded Runge-Kutta \
     solver (solver.tolerance, solver.max_step), the inputs held constant over the step; with longitudinal_slosh \
     the surge spring-masses of every bay (docs/model.md section 13) are advanced exactly over the step. In Model \
     Exchange the host integrates the 24 continuous states pendulum_angle_k, pendulum_rate_k, \
     surge_displacement_k, surge_rate_k, surge_spread_k and surge_spread_rate_k (the bays' mean surge and the \
     front bay's surge less the mean, which carry every bay exactly; a compartment the configuration does not \
     use, or without longitudinal slosh, keeps 0); there are no event indicators.",
    "Bad values (NaN or infinite inputs, a fill outside [0, 1], an origin beyond 50 m of R, non-positive \
     dimensions, compartments other than 1 or 4, unknown value references, fixed parameters after \
     initialization, corrupt serialized states) return an Error status with a message naming the variable, the \
     value and the limit; the element keeps its last good state.",
    "Directional derivatives: exact for the continuous states and the nine kinematic inputs (forward-mode \
     automatic differentiation of the core's equations); the fills enter through the pendulum parameters and are \
     differentiated by a fourth-order central difference with step 1e-3 (second order, one-sided, within 2e-3 of \
     an empty or full compartment).",
    "The calculated parameters liquid_mass_k, liquid_cg_x_k, liquid_cg_y_k, liquid_cg_z_k and liquid_inertia_k \
     are the rigid payload at the compartment's current fill: read them after initialization and again if the \
     fills change.",
    "An FMU state serializes to a versioned (format 2, with the surge states), CRC-32-checked byte vector \
     without pointers; it restores bit for bit in any LiquidLoad instance and is refused by TankerSlosh \
     instances; a state of format 1 (before longitudinal slosh) is refused by name.",
];
