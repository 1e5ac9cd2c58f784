//! The liquid as a load element for the host's own vehicle model (docs/model.md section 10;
//! MODEL.md section 10): the host sends the tank's motion (specific force at its point O, angular
//! velocity and acceleration, all in the tank frame T), the element returns the liquid's force and
//! moment on the tank about O. Each compartment carries section 4's trammel pendulum with its own
//! fill; one compartment (the single unit's tank) or the semitrailer's four of section 8.
//!
//! - [`equations`]: one compartment's pendulum and wrench, generic over the scalar;
//! - this module: the configuration, the inputs and their limits, and the element's lifecycle
//!   (state, integration, outputs checked finite at every change, rollback on refusal).
//!
//! Load modes ([`LoadMode`]): `increment` (default) returns the pendulum model's wrench minus that
//! of the rigid payload the host carries (the whole liquid as a point mass at its static centroid,
//! published by [`LiquidLoad::payload`]), so the weight is never counted twice and an explicit
//! coupling stays stable at any fill; `full` returns the whole liquid's wrench (with the line
//! mass's pitch and yaw inertia), for a host that carries no liquid.

pub mod equations;

use std::sync::Arc;

use nalgebra::SVector;

use crate::dual::Dual;
use crate::integrate::{Integrator, StepStats};
use crate::params::{
    check_finite, check_fraction, check_non_negative, check_positive, Breach, LiquidModel,
    ParamError, PendulumSource, SolverSettings, PENDULUM_ANGLE, SURGE_ANGLE,
};
use crate::pendulum::{ModalTable, PendulumParams, SurgeTable, PENDULUM_BOUND};
use crate::tank::{TankPreset, TankSection};
use crate::Error;

pub use equations::{CompartmentBodies, Field, Held, Motion, SurgeBodies, Vec3, Wrench, MAX_BAYS};

/// Length of the surge state: (u, u') per bay of every compartment, compartment k's bay j at
/// `2 (k MAX_BAYS + j)`.
pub const SURGE_STATES: usize = 2 * MAX_COMPARTMENTS * MAX_BAYS;

/// Largest number of compartments (the semitrailer's four).
pub const MAX_COMPARTMENTS: usize = 4;

/// The element's state: [theta_1, theta_1', ..., theta_4, theta_4'] [rad, rad/s]; the unused
/// compartments' entries stay 0.
pub type LoadState = SVector<f64, { 2 * MAX_COMPARTMENTS }>;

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

coded_enum!(LoadMode);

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
    pub fn validate(&self) -> Result<(), ParamError> {
        // A sum of finite values is finite unless it overflows; only a non-finite sum (or a fill
        // out of [0, 1]) looks for the culprit.
        let k = self.kinematics();
        let fills_ok = self.fills.iter().all(|f| (0.0..=1.0).contains(f));
        if k.iter().sum::<f64>().is_finite() && fills_ok {
            return Ok(());
        }
        for (name, v) in KINEMATIC_INPUTS.iter().zip(k) {
            check_finite(name, v)?;
        }
        for (k, f) in self.fills.iter().enumerate() {
            check_fraction(FILL_NAMES[k], *f)?;
        }
        Ok(())
    }
}

/// Interface names of the per-compartment fills.
pub const FILL_NAMES: [&str; MAX_COMPARTMENTS] = ["fill_1", "fill_2", "fill_3", "fill_4"];

/// The rigid payload the host carries for compartment k in "increment" mode (docs/model.md
/// section 10.3): the whole liquid as a point mass at the static centroid, with the pitch and yaw
/// inertia of a line mass along the compartment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Payload {
    /// Liquid mass m = m_f + m_p [kg].
    pub mass: f64,
    /// The static centroid r_G0 relative to O, in T [m].
    pub centroid: Vec3<f64>,
    /// Pitch and yaw inertia about the centroid, m L_k^2 / 12 [kg m^2].
    pub inertia: f64,
}

/// The element's outputs at its current time, state and inputs.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LoadOutputs {
    /// The wrench of the chosen [`LoadMode`] about O.
    pub wrench: Wrench,
    pub pendulum_angles: [f64; MAX_COMPARTMENTS],
    pub pendulum_rates: [f64; MAX_COMPARTMENTS],
    /// Linear slosh frequency per compartment [Hz] (0 without a slosh degree of freedom).
    pub slosh_frequencies: [f64; MAX_COMPARTMENTS],
    /// Linear surge (longitudinal slosh) frequency per compartment's bay [Hz] (0 without).
    pub surge_frequencies: [f64; MAX_COMPARTMENTS],
    /// Surge displacement u of the compartment's bays' masses, their mean [m] (forward +).
    pub surge_displacements: [f64; MAX_COMPARTMENTS],
    /// The first validity limit the state breaks (docs/limits.md): a compartment's pendulum angle
    /// past [`PENDULUM_ANGLE`], then a bay's surge pendulum angle past [`SURGE_ANGLE`]; None
    /// while the element is inside its range of validity (output `valid`).
    pub invalid: Option<Breach>,
}

impl LoadOutputs {
    /// Output `valid`: true while no validity limit is broken ([`LoadOutputs::invalid`]).
    pub fn valid(&self) -> bool {
        self.invalid.is_none()
    }

    /// The output of interface name `name`, if it is one (`valid` as 1 or 0).
    pub fn get(&self, name: &str) -> Option<f64> {
        if name == "valid" {
            return Some(f64::from(u8::from(self.valid())));
        }
        if let Some(i) = WRENCH_OUTPUTS.iter().position(|n| *n == name) {
            return Some(self.wrench.components()[i]);
        }
        let (stem, k) = name.rsplit_once('_')?;
        let k: usize = k.parse().ok()?;
        let k = k.checked_sub(1).filter(|k| *k < MAX_COMPARTMENTS)?;
        match stem {
            "pendulum_angle" => Some(self.pendulum_angles[k]),
            "pendulum_rate" => Some(self.pendulum_rates[k]),
            "slosh_frequency" => Some(self.slosh_frequencies[k]),
            "surge_frequency" => Some(self.surge_frequencies[k]),
            "surge_displacement" => Some(self.surge_displacements[k]),
            _ => None,
        }
    }
}

/// The part of an element that changes during a simulation: enough to continue bit for bit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoadSnapshot {
    pub time: f64,
    pub x: [f64; 2 * MAX_COMPARTMENTS],
    pub h_next: f64,
    pub inputs: LoadInputs,
    /// The surge states ([`SURGE_STATES`]).
    pub surge: [f64; SURGE_STATES],
}

/// The load element: configuration, inputs, time and the pendulums' state.
#[derive(Debug, Clone)]
pub struct LiquidLoad {
    config: LoadConfig,
    modal: Option<Arc<ModalTable>>,
    pendulums: [PendulumParams; MAX_COMPARTMENTS],
    bodies: [CompartmentBodies; MAX_COMPARTMENTS],
    surge: [SurgeBodies; MAX_COMPARTMENTS],
    inputs: LoadInputs,
    time: f64,
    x: LoadState,
    /// The surge states (advanced exactly, outside the integrator of the transverse ones).
    u: [f64; SURGE_STATES],
    solver: Integrator,
    /// f(time, x) with the current inputs, when known (the integrator's first stage).
    k_first: Option<LoadState>,
    /// The outputs at `time`, `x` and the inputs: finite, since every change is refused that
    /// would make one of them non-finite.
    outputs: LoadOutputs,
    /// The terms that the inputs fix for every evaluation ([`LiquidLoad::hold`]: kept with the
    /// inputs, the bodies and the configuration).
    held: Hold,
}

/// [`Equations`] of a [`LiquidLoad`], borrowing its fields one by one (so that its outputs or
/// integrator can be borrowed mutably beside them).
macro_rules! equations {
    ($e:expr) => {
        Equations::new(&$e.config, &$e.bodies, &$e.surge, &$e.pendulums, &$e.held)
    };
}

impl LiquidLoad {
    /// An element at time 0, the liquid at rest, with the given inputs.
    pub fn new(config: LoadConfig, inputs: LoadInputs) -> Result<Self, Error> {
        config.validate()?;
        inputs.validate()?;
        let modal = modal_table_for(&config, None);
        let s = &config.solver;
        let mut e = Self {
            config,
            modal,
            pendulums: [PendulumParams::new(
                config.section(),
                1.0,
                1.0,
                0.0,
                PendulumSource::Paper,
                LiquidModel::Rigid,
            )?; MAX_COMPARTMENTS],
            bodies: [CompartmentBodies {
                m_p: 0.0,
                m_f: 0.0,
                a_p: 0.0,
                b_p: 0.0,
                c_th: 0.0,
                centre: [0.0; 3],
                fixed: [0.0; 3],
                centroid: [0.0; 3],
                line_inertia: 0.0,
            }; MAX_COMPARTMENTS],
            surge: [SurgeBodies::NONE; MAX_COMPARTMENTS],
            inputs,
            time: 0.0,
            x: LoadState::zeros(),
            u: [0.0; SURGE_STATES],
            solver: Integrator::new(s.method, s.tolerance, s.tolerance * 1e-2, s.max_step),
            k_first: None,
            outputs: LoadOutputs::default(),
            held: Hold::default(),
        };
        e.apply_fills(&inputs.fills)?;
        e.refresh()?;
        Ok(e)
    }

    pub fn config(&self) -> &LoadConfig {
        &self.config
    }
    pub fn inputs(&self) -> LoadInputs {
        self.inputs
    }
    pub fn time(&self) -> f64 {
        self.time
    }
    pub fn state(&self) -> &LoadState {
        &self.x
    }
    /// The pendulum parameters of compartment `k` (0-based) at its current fill.
    pub fn pendulum(&self, k: usize) -> &PendulumParams {
        &self.pendulums[k]
    }
    /// The equations' data of compartment `k` (0-based) at its current fill.
    pub fn bodies(&self, k: usize) -> &CompartmentBodies {
        &self.bodies[k]
    }
    /// The surge (longitudinal slosh) data of compartment `k` (0-based) at its current fill.
    pub fn surge(&self, k: usize) -> &SurgeBodies {
        &self.surge[k]
    }
    /// The surge states (u, u') per bay ([`SURGE_STATES`]).
    pub fn surge_state(&self) -> &[f64; SURGE_STATES] {
        &self.u
    }
    /// The outputs at the current time, state and inputs.
    pub fn outputs(&self) -> LoadOutputs {
        self.outputs
    }

    /// The rigid payload of compartment `k` (0-based) at its current fill: what the host carries
    /// in "increment" mode (0 for a compartment beyond `compartments`).
    pub fn payload(&self, k: usize) -> Payload {
        let b = &self.bodies[k];
        Payload {
            mass: b.m_f + b.m_p,
            centroid: b.centroid,
            inertia: b.line_inertia,
        }
    }

    /// Back to time 0, the liquid at rest; keeps configuration and inputs.
    pub fn reset(&mut self) {
        self.time = 0.0;
        self.x = LoadState::zeros();
        self.u = [0.0; SURGE_STATES];
        self.solver.restart();
        self.k_first = None;
        // At rest with inputs that were accepted: the outputs were finite at them before.
        let _ = self.refresh();
    }

    /// Sets the inputs. On error (an input out of its limits, or one that would make an output
    /// non-finite) nothing changes.
    pub fn set_inputs(&mut self, inputs: LoadInputs) -> Result<(), Error> {
        inputs.validate()?;
        if inputs == self.inputs {
            return Ok(());
        }
        if inputs.fills != self.inputs.fills {
            // New pendulums (and perhaps states at rest): the rare path, with a whole copy to put
            // back.
            let before = self.clone();
            self.inputs = inputs;
            self.k_first = None;
            return self
                .apply_fills(&inputs.fills)
                .and_then(|()| self.refresh())
                .inspect_err(|_| *self = before);
        }
        // The kinematics alone: the outputs at the new inputs, written in place and checked (on
        // refusal the old inputs' outputs are written back).
        let old = self.inputs;
        self.inputs = inputs;
        self.hold();
        let xdot = equations!(self).evaluate(&self.x, &self.u, &mut self.outputs);
        if let Err(e) = check_outputs(&self.outputs) {
            self.inputs = old;
            self.hold();
            self.restore_outputs();
            return Err(e);
        }
        // The evaluation gave the integrator's first stage at the new inputs, too.
        self.k_first = Some(xdot);
        Ok(())
    }

    /// Replaces the configuration; the state is kept (a compartment that loses its slosh degree
    /// of freedom comes to rest). On error nothing changes.
    pub fn set_config(&mut self, config: LoadConfig) -> Result<(), Error> {
        config.validate()?;
        let before = self.clone();
        self.modal = modal_table_for(&config, self.modal.as_ref());
        self.config = config;
        let s = &config.solver;
        self.solver.method = s.method;
        self.solver.rtol = s.tolerance;
        self.solver.atol = s.tolerance * 1e-2;
        self.solver.max_step = s.max_step;
        self.k_first = None;
        let fills = self.inputs.fills;
        self.apply_fills(&fills)
            .and_then(|()| self.refresh())
            .inspect_err(|_| *self = before)
    }

    /// The pendulum parameters and bodies at `fills`.
    fn apply_fills(&mut self, fills: &[f64; MAX_COMPARTMENTS]) -> Result<(), Error> {
        let c = self.config;
        let section = c.section();
        let (len, xk) = c.layout();
        let o = c.origin;
        for k in 0..MAX_COMPARTMENTS {
            let used = k < c.compartments;
            let p = if !used {
                PendulumParams::new(
                    section,
                    len[0].max(1.0),
                    c.liquid_density,
                    0.0,
                    PendulumSource::Paper,
                    LiquidModel::Rigid,
                )?
            } else if let Some(t) = self.modal.as_deref() {
                PendulumParams::from_table(
                    t,
                    len[k],
                    c.liquid_density,
                    fills[k],
                    LiquidModel::Sloshing,
                )?
            } else {
                PendulumParams::new(
                    section,
                    len[k],
                    c.liquid_density,
                    fills[k],
                    c.pendulum_source,
                    LiquidModel::Sloshing,
                )?
            };
            let rel = |y: f64, z: f64| [xk[k] - o[0], y - o[1], z - o[2]];
            self.bodies[k] = CompartmentBodies {
                m_p: p.pendulum_mass,
                m_f: if used { p.fixed_mass } else { 0.0 },
                a_p: p.a_p,
                b_p: p.b_p,
                c_th: p.damping_coefficient(c.slosh_damping_ratio),
                centre: rel(0.0, section.b),
                fixed: rel(0.0, p.h_f),
                centroid: rel(0.0, p.level.h_cg0),
                line_inertia: if used {
                    p.mass * len[k] * len[k] / 12.0
                } else {
                    0.0
                },
            };
            if !p.has_slosh() {
                self.x[2 * k] = 0.0;
                self.x[2 * k + 1] = 0.0;
            }
            self.surge[k] = if used && c.longitudinal_slosh {
                surge_bodies(&c, &p, len[k], [xk[k] - o[0], -o[1], -o[2]])
            } else {
                SurgeBodies::NONE
            };
            let bays = self.surge[k].bays;
            for v in &mut self.u[2 * k * MAX_BAYS + 2 * bays..2 * (k + 1) * MAX_BAYS] {
                *v = 0.0;
            }
            if !self.surge[k].active() {
                for v in &mut self.u[2 * k * MAX_BAYS..2 * (k + 1) * MAX_BAYS] {
                    *v = 0.0;
                }
            }
            self.pendulums[k] = p;
        }
        self.hold();
        Ok(())
    }

    /// dx/dt at state `x` with the current inputs.
    pub fn rhs(&self, x: &LoadState) -> LoadState {
        let eq = equations!(self);
        rhs_of(eq.bodies, eq.held, x)
    }

    /// dx/dt at the current time, state and inputs.
    pub fn derivative(&mut self) -> LoadState {
        *self.k_first.get_or_insert_with(|| {
            let eq = equations!(self);
            rhs_of(eq.bodies, eq.held, &self.x)
        })
    }

    /// The outputs at state `x` (and the current surge states) with the current inputs (not
    /// checked).
    pub fn outputs_at(&self, x: &LoadState) -> LoadOutputs {
        self.evaluate_at(x).0
    }

    /// Computes the terms that the inputs fix for every evaluation ([`Hold`]): wherever the
    /// inputs, the bodies or the configuration change.
    fn hold(&mut self) {
        let c = &self.config;
        held_terms(
            &mut self.held,
            &self.bodies,
            c.compartments,
            c.load_mode,
            &self.inputs.motion.field(),
        );
    }

    /// The outputs and dx/dt at state `x` with the current inputs, from one evaluation of each
    /// compartment (the wrench's evaluation yields th'' too).
    fn evaluate_at(&self, x: &LoadState) -> (LoadOutputs, LoadState) {
        self.evaluate_with(x, &self.u)
    }

    fn evaluate_with(&self, x: &LoadState, u: &[f64; SURGE_STATES]) -> (LoadOutputs, LoadState) {
        let mut o = LoadOutputs::default();
        let xdot = equations!(self).evaluate(x, u, &mut o);
        (o, xdot)
    }

    /// Computes the outputs at the current state and refuses (with the first non-finite one)
    /// when any is not finite: every change goes through here.
    fn refresh(&mut self) -> Result<(), Error> {
        let (o, xdot) = self.evaluate_at(&self.x);
        check_outputs(&o)?;
        (self.outputs, self.k_first) = (o, Some(xdot));
        Ok(())
    }

    /// The outputs at the current state and inputs written again (after a refused change had
    /// written others): the same operations as when they were kept, so the same bits.
    fn restore_outputs(&mut self) {
        let eq = equations!(self);
        eq.evaluate(&self.x, &self.u, &mut self.outputs);
    }

    /// Advances the element by `dt` [s] with the inputs held. On error the state is unchanged:
    /// a step that fails, makes an output non-finite, or ends with a pendulum past its bound
    /// [`PENDULUM_BOUND`] ([`Error::PendulumBound`]) is refused.
    pub fn step(&mut self, dt: f64) -> Result<StepStats, Error> {
        if !(dt > 0.0 && dt.is_finite()) {
            return Err(ParamError::new("step size", dt, "must be finite and > 0").into());
        }
        // The surge masses first (their exact step depends on the inputs alone), so that the
        // integrator's last stage, f(t + dt, x_end) at the new surge state, gives the outputs.
        let n = self.config.compartments;
        // The surge states advance in place (a refused step puts back the kept ones).
        let kept_surge = if self.config.longitudinal_slosh {
            Some(self.u)
        } else {
            None
        };
        if kept_surge.is_some() {
            for k in (0..n).filter(|&k| self.surge[k].active()) {
                let uk = &mut self.u[2 * k * MAX_BAYS..2 * (k + 1) * MAX_BAYS];
                self.surge[k].advance(uk, &self.held.field, dt);
            }
        }
        // The last stage writes the outputs in place; a refused step writes the kept ones back.
        let advanced = if n == 1 {
            self.advance::<2>(dt)
        } else {
            self.advance::<{ 2 * MAX_COMPARTMENTS }>(dt)
        };
        let refused = match advanced {
            Ok((stats, solver, t, x, k_end)) => match check_outputs(&self.outputs) {
                Err(e) => Err(e),
                Ok(()) => match past_bound(&x, n) {
                    Some(k) => Err(Error::PendulumBound {
                        compartment: k + 1,
                        angle: x[2 * k],
                        time: self.time,
                    }),
                    None => {
                        (self.time, self.x, self.k_first) = (t, x, k_end);
                        self.solver = solver;
                        return Ok(stats);
                    }
                },
            },
            Err(e) => Err(e.into()),
        };
        if let Some(u) = kept_surge {
            self.u = u;
        }
        self.restore_outputs();
        refused
    }

    /// Integrates the first N states over `dt` (the others are 0) with the surge states at the
    /// step's end (already advanced): the stats, the new time and state and f there; the last stage's evaluation
    /// (`Integrator::advance_marked`) writes the outputs there. On success the integrator's
    /// step-size history is updated; nothing else of the element changes but the outputs.
    #[inline]
    fn advance<const N: usize>(
        &mut self,
        dt: f64,
    ) -> Result<
        (StepStats, Integrator, f64, LoadState, Option<LoadState>),
        crate::integrate::IntegrationError,
    > {
        let eq = equations!(self);
        let u = &self.u;
        let narrow = |v: &LoadState| SVector::<f64, N>::from_fn(|i, _| v[i]);
        let widen = |v: &SVector<f64, N>| LoadState::from_fn(|i, _| if i < N { v[i] } else { 0.0 });
        let (mut t, mut x) = (self.time, narrow(&self.x));
        let mut k = self.k_first.as_ref().map(narrow);
        let mut solver = self.solver;
        let outputs = &mut self.outputs;
        // A successful call's last evaluation is its last stage, f(t_end, x_end), which writes
        // the outputs there.
        let stats = solver.advance_marked(
            |_, x, last| {
                if last {
                    // Two arms, so that the other stages do not build the wrench at all.
                    narrow(&eq.evaluate(&widen(x), u, outputs))
                } else {
                    rhs_of(eq.bodies, eq.held, x)
                }
            },
            &mut t,
            &mut x,
            self.time + dt,
            &mut k,
        )?;
        Ok((stats, solver, t, widen(&x), k.as_ref().map(widen)))
    }

    /// What continues the simulation bit for bit.
    pub fn snapshot(&self) -> LoadSnapshot {
        LoadSnapshot {
            time: self.time,
            x: self.x.as_slice().try_into().expect("8 states"),
            h_next: self.solver.h_next,
            inputs: self.inputs,
            surge: self.u,
        }
    }

    /// Restores a snapshot (validated like a change of inputs and state). On error nothing
    /// changes.
    pub fn set_snapshot(&mut self, s: &LoadSnapshot) -> Result<(), Error> {
        let before = self.clone();
        let r = (|| {
            check_finite("time", s.time)?;
            for v in s.x.iter().chain(&s.surge) {
                check_finite("state", *v)?;
            }
            check_non_negative("h_next", s.h_next)?;
            self.set_inputs(s.inputs)?;
            self.time = s.time;
            self.x = LoadState::from(s.x);
            self.u = s.surge;
            self.restrict();
            self.solver.h_next = s.h_next;
            self.k_first = None;
            self.refresh()
        })();
        r.inspect_err(|_| *self = before)
    }

    /// Sets the continuous states (Model Exchange); a compartment without a slosh degree of
    /// freedom keeps 0. On error (a non-finite value or output) nothing changes.
    pub fn set_state(&mut self, x: &LoadState) -> Result<(), Error> {
        for (i, v) in x.iter().enumerate() {
            check_finite(STATE_NAMES[i], *v)?;
        }
        let before = (self.x, self.k_first, self.outputs);
        self.x = *x;
        self.restrict();
        self.k_first = None;
        self.refresh().inspect_err(|_| {
            (self.x, self.k_first, self.outputs) = before;
        })
    }

    /// Sets the time (Model Exchange).
    pub fn set_time(&mut self, t: f64) -> Result<(), Error> {
        check_finite("time", t)?;
        self.time = t;
        Ok(())
    }

    fn restrict(&mut self) {
        for k in 0..MAX_COMPARTMENTS {
            if k >= self.config.compartments || !self.pendulums[k].has_slosh() {
                self.x[2 * k] = 0.0;
                self.x[2 * k + 1] = 0.0;
            }
            let bays = if k < self.config.compartments && self.surge[k].active() {
                self.surge[k].bays
            } else {
                0
            };
            for v in &mut self.u[2 * k * MAX_BAYS + 2 * bays..2 * (k + 1) * MAX_BAYS] {
                *v = 0.0;
            }
        }
    }

    /// The first compartment (1-based) whose pendulum angle is past [`PENDULUM_BOUND`], with the
    /// angle: a state a host's integrator reached (Model Exchange; a step of the element's own
    /// never ends there).
    pub fn pendulum_past_bound(&self) -> Option<(usize, f64)> {
        past_bound(&self.x, self.config.compartments).map(|k| (k + 1, self.x[2 * k]))
    }

    /// Exact directional derivatives at state `x` with the current inputs (and surge states),
    /// along the tangent (`dx`, `dk`) with `dk` over the kinematic inputs
    /// ([`KINEMATIC_INPUTS`]): of dx/dt and of the wrench's six components ([`WRENCH_OUTPUTS`]).
    /// Forward-mode automatic differentiation ([`Dual`]) of the code that [`LiquidLoad::rhs`]
    /// and the outputs run.
    pub fn directional_derivative(
        &self,
        x: &LoadState,
        dx: &LoadState,
        dk: &[f64; 9],
    ) -> (LoadState, [f64; 6]) {
        let ud: [Dual; SURGE_STATES] = std::array::from_fn(|i| Dual::new(self.u[i], 0.0));
        self.directional_at(x, dx, &ud, dk)
    }

    /// dx/dt and the wrench along (`dx`, `dk`) at `x` and the dual surge states `ud`.
    fn directional_at(
        &self,
        x: &LoadState,
        dx: &LoadState,
        ud: &[Dual; SURGE_STATES],
        dk: &[f64; 9],
    ) -> (LoadState, [f64; 6]) {
        let field = self.dual_motion(dk).field();
        let xd: [Dual; 8] = std::array::from_fn(|i| Dual::new(x[i], dx[i]));
        let n = self.config.compartments;
        let mut held = Hold::default();
        held_terms(&mut held, &self.bodies, n, self.config.load_mode, &field);
        let (w, thdd) = wrench_of(&self.bodies, &self.surge, &held, n, &xd, ud);
        let mut xdot = LoadState::zeros();
        for c in 0..n {
            if self.bodies[c].m_p > 0.0 {
                xdot[2 * c] = dx[2 * c + 1];
                xdot[2 * c + 1] = thdd[c].d;
            }
        }
        (xdot, w.components().map(|v| v.d))
    }

    /// The surge coordinates (P, P', S, S') per compartment of the current surge states
    /// ([`SURGE_MODES`]): what a host's integrator carries (Model Exchange); 0 without surge.
    pub fn surge_modes(&self) -> SurgeModes {
        modes_of(&self.surge, self.config.compartments, &self.u)
    }

    /// Sets the continuous states of a host's integrator: the pendulums' `x` and the surge
    /// coordinates `m` (the bays' states u_j = P + eta_j S, u_j' = P' + eta_j S'); a compartment
    /// without the degree of freedom keeps 0. On error (a non-finite value or output) nothing
    /// changes.
    pub fn set_states(&mut self, x: &LoadState, m: &SurgeModes) -> Result<(), Error> {
        for (i, v) in x.iter().enumerate() {
            check_finite(STATE_NAMES[i], *v)?;
        }
        for (i, v) in m.iter().enumerate() {
            check_finite(SURGE_MODE_NAMES[i], *v)?;
        }
        let before = (self.x, self.u, self.k_first, self.outputs);
        self.x = *x;
        self.u = bays_of(&self.surge, self.config.compartments, m);
        self.restrict();
        self.k_first = None;
        self.refresh().inspect_err(|_| {
            (self.x, self.u, self.k_first, self.outputs) = before;
        })
    }

    /// The per-bay surge states ([`SURGE_STATES`]) of the surge coordinates `m`.
    pub fn surge_states_of(&self, m: &SurgeModes) -> [f64; SURGE_STATES] {
        bays_of(&self.surge, self.config.compartments, m)
    }

    /// d/dt of the surge coordinates `m` with the current inputs (0 without surge).
    pub fn surge_modes_rhs(&self, m: &SurgeModes) -> SurgeModes {
        modes_rhs_of(&self.surge, self.config.compartments, &self.held.field, m)
    }

    /// [`LiquidLoad::directional_derivative`] with the surge coordinates: at the pendulums' `x`
    /// and the surge coordinates `m`, along (`dx`, `dm`, `dk`): of dx/dt, of d`m`/dt and of the
    /// wrench. Forward-mode automatic differentiation of the code that [`LiquidLoad::rhs`],
    /// [`LiquidLoad::surge_modes_rhs`] and the outputs run.
    pub fn directional_derivative_with_surge(
        &self,
        x: &LoadState,
        dx: &LoadState,
        m: &SurgeModes,
        dm: &SurgeModes,
        dk: &[f64; 9],
    ) -> (LoadState, SurgeModes, [f64; 6]) {
        let md: [Dual; SURGE_MODES] = std::array::from_fn(|i| Dual::new(m[i], dm[i]));
        let n = self.config.compartments;
        let ud = bays_of(&self.surge, n, &md);
        let (xdot, w) = self.directional_at(x, dx, &ud, dk);
        let field = self.dual_motion(dk).field();
        let dmdot = modes_rhs_of(&self.surge, n, &field, &md).map(|v| v.d);
        (xdot, dmdot, w)
    }

    /// The kinematic inputs as dual numbers along `dk`.
    fn dual_motion(&self, dk: &[f64; 9]) -> Motion<Dual> {
        let k = self.inputs.kinematics();
        let kd: [Dual; 9] = std::array::from_fn(|i| Dual::new(k[i], dk[i]));
        Motion {
            specific_force: [kd[0], kd[1], kd[2]],
            angular_velocity: [kd[3], kd[4], kd[5]],
            angular_acceleration: [kd[6], kd[7], kd[8]],
        }
    }
}

/// Interface names of the continuous states.
pub const STATE_NAMES: [&str; 2 * MAX_COMPARTMENTS] = [
    "pendulum_angle_1",
    "pendulum_rate_1",
    "pendulum_angle_2",
    "pendulum_rate_2",
    "pendulum_angle_3",
    "pendulum_rate_3",
    "pendulum_angle_4",
    "pendulum_rate_4",
];

/// Number of the surge's continuous coordinates for a host's integrator (Model Exchange): per
/// compartment the bays' mean displacement P and rate P', and the spread S (the front bay's
/// displacement less the mean) and its rate S' (docs/model.md section 13). The bays share
/// omega_x, zeta and m_x, and the specific force's x component is affine in x along the
/// compartment (f_x(r_j) = A - (w_y^2 + w_z^2) x_j), so u_j = P + eta_j S, u_j' = P' + eta_j S'
/// (eta_j the bay's offset from the bays' mean centre over the front bay's; eta = 1 in front)
/// holds at all times once it holds at the start (at rest it does): the four coordinates carry
/// the bays exactly.
pub const SURGE_MODES: usize = 4 * MAX_COMPARTMENTS;

/// The surge coordinates ([`SURGE_MODES`]), compartment k's (P, P', S, S') at `4 k`.
pub type SurgeModes = [f64; SURGE_MODES];

/// Interface names of the surge coordinates, in the order of [`SurgeModes`].
pub const SURGE_MODE_NAMES: [&str; SURGE_MODES] = [
    "surge_displacement_1",
    "surge_rate_1",
    "surge_spread_1",
    "surge_spread_rate_1",
    "surge_displacement_2",
    "surge_rate_2",
    "surge_spread_2",
    "surge_spread_rate_2",
    "surge_displacement_3",
    "surge_rate_3",
    "surge_spread_3",
    "surge_spread_rate_3",
    "surge_displacement_4",
    "surge_rate_4",
    "surge_spread_4",
    "surge_spread_rate_4",
];

/// The bays' offsets eta_j along x from their mean centre over the front bay's (eta_0 = 1) and
/// 1 / sum eta_j^2 (all 0 for one bay).
fn bay_offsets(s: &SurgeBodies) -> ([f64; MAX_BAYS], f64) {
    let n = s.bays.max(1);
    let mean = s.centres[..n].iter().map(|c| c[0]).sum::<f64>() / n as f64;
    let mut eta = [0.0; MAX_BAYS];
    if s.bays < 2 {
        return (eta, 0.0);
    }
    let front = s.centres[0][0] - mean;
    let mut sq = 0.0;
    for j in 0..s.bays {
        eta[j] = (s.centres[j][0] - mean) / front;
        sq += eta[j] * eta[j];
    }
    (eta, 1.0 / sq)
}

/// (mean, slope) of per-bay values `v(j)` over the offsets `xi` (the slope: the least-squares
/// one, exact for values affine in the offsets).
fn mean_and_slope<T: crate::vehicle::Real>(
    bays: usize,
    xi: &[f64; MAX_BAYS],
    inv_sq: f64,
    v: impl Fn(usize) -> T,
) -> (T, T)
where
    f64: std::ops::Add<T, Output = T>
        + std::ops::Sub<T, Output = T>
        + std::ops::Mul<T, Output = T>
        + std::ops::Div<T, Output = T>,
{
    let (mut mean, mut slope) = (T::cst(0.0), T::cst(0.0));
    for j in 0..bays {
        let x = v(j);
        mean = mean + x;
        slope = slope + xi[j] * x;
    }
    let inv_n = f64::recip(bays.max(1) as f64);
    (mean * inv_n, slope * inv_sq)
}

/// The per-bay states (u_j, u_j') of compartment coordinates `m` = (P, P', S, S').
fn bays_of_modes<T: crate::vehicle::Real>(s: &SurgeBodies, m: &[T], uk: &mut [T])
where
    f64: std::ops::Add<T, Output = T>
        + std::ops::Sub<T, Output = T>
        + std::ops::Mul<T, Output = T>
        + std::ops::Div<T, Output = T>,
{
    let (xi, _) = bay_offsets(s);
    for j in 0..s.bays {
        uk[2 * j] = m[0] + xi[j] * m[2];
        uk[2 * j + 1] = m[1] + xi[j] * m[3];
    }
}

/// The per-bay surge states of the coordinates `m` (0 for a compartment without surge).
fn bays_of<T: crate::vehicle::Real>(
    surge: &[SurgeBodies; MAX_COMPARTMENTS],
    n: usize,
    m: &[T; SURGE_MODES],
) -> [T; SURGE_STATES]
where
    f64: std::ops::Add<T, Output = T>
        + std::ops::Sub<T, Output = T>
        + std::ops::Mul<T, Output = T>
        + std::ops::Div<T, Output = T>,
{
    let mut u = [T::cst(0.0); SURGE_STATES];
    for k in 0..n {
        if surge[k].active() {
            bays_of_modes(
                &surge[k],
                &m[4 * k..4 * k + 4],
                &mut u[2 * k * MAX_BAYS..2 * (k + 1) * MAX_BAYS],
            );
        }
    }
    u
}

/// The surge coordinates of the per-bay states `u` (0 for a compartment without surge; the
/// spread 0 with one bay).
fn modes_of(
    surge: &[SurgeBodies; MAX_COMPARTMENTS],
    n: usize,
    u: &[f64; SURGE_STATES],
) -> SurgeModes {
    let mut m = [0.0; SURGE_MODES];
    for k in 0..n {
        let s = &surge[k];
        if !s.active() {
            continue;
        }
        let (xi, inv_sq) = bay_offsets(s);
        let uk = &u[2 * k * MAX_BAYS..];
        let (p, q) = mean_and_slope(s.bays, &xi, inv_sq, |j| uk[2 * j]);
        let (pd, qd) = mean_and_slope(s.bays, &xi, inv_sq, |j| uk[2 * j + 1]);
        m[4 * k..4 * k + 4].copy_from_slice(&[p, pd, q, qd]);
    }
    m
}

/// d/dt of the surge coordinates `m` under `field`: (P', mean u_j'', S', spread of u_j'') per
/// compartment, u_j'' the bays' equation of motion ([`SurgeBodies::surge_ddot`]) at the bays'
/// states of `m`; 0 for a compartment without surge, and for the spread with one bay.
fn modes_rhs_of<T: crate::vehicle::Real>(
    surge: &[SurgeBodies; MAX_COMPARTMENTS],
    n: usize,
    field: &Field<T>,
    m: &[T; SURGE_MODES],
) -> [T; SURGE_MODES]
where
    f64: std::ops::Add<T, Output = T>
        + std::ops::Sub<T, Output = T>
        + std::ops::Mul<T, Output = T>
        + std::ops::Div<T, Output = T>,
{
    let mut d = [T::cst(0.0); SURGE_MODES];
    let u = bays_of(surge, n, m);
    for k in 0..n {
        let s = &surge[k];
        if !s.active() {
            continue;
        }
        let (xi, inv_sq) = bay_offsets(s);
        let uk = &u[2 * k * MAX_BAYS..];
        let (pdd, qdd) = mean_and_slope(s.bays, &xi, inv_sq, |j| {
            s.surge_ddot(j, uk[2 * j], uk[2 * j + 1], field)
        });
        d[4 * k] = m[4 * k + 1];
        d[4 * k + 1] = pdd;
        if s.bays > 1 {
            d[4 * k + 2] = m[4 * k + 3];
            d[4 * k + 3] = qdd;
        }
    }
    d
}

/// The first of the first `n` compartments (0-based) whose pendulum angle in `x` is past
/// [`PENDULUM_BOUND`].
fn past_bound(x: &LoadState, n: usize) -> Option<usize> {
    (0..n).find(|&k| x[2 * k].abs() > PENDULUM_BOUND)
}

/// What one evaluation of the element reads, borrowed apart from its state, integrator and
/// outputs.
struct Equations<'a> {
    config: &'a LoadConfig,
    bodies: &'a [CompartmentBodies; MAX_COMPARTMENTS],
    surge: &'a [SurgeBodies; MAX_COMPARTMENTS],
    pendulums: &'a [PendulumParams; MAX_COMPARTMENTS],
    /// The terms the held motion fixes ([`held_terms`]).
    held: &'a Hold,
}

impl<'a> Equations<'a> {
    #[inline(always)]
    fn new(
        config: &'a LoadConfig,
        bodies: &'a [CompartmentBodies; MAX_COMPARTMENTS],
        surge: &'a [SurgeBodies; MAX_COMPARTMENTS],
        pendulums: &'a [PendulumParams; MAX_COMPARTMENTS],
        held: &'a Hold,
    ) -> Self {
        Self {
            config,
            bodies,
            surge,
            pendulums,
            held,
        }
    }

    /// The outputs at state `x` and surge state `u`, written into `o` (not checked), and dx/dt
    /// there, from one evaluation of each compartment (the wrench's evaluation yields th'' too).
    #[inline(always)]
    fn evaluate(&self, x: &LoadState, u: &[f64; SURGE_STATES], o: &mut LoadOutputs) -> LoadState {
        let (w, thdd) = wrench_of(
            self.bodies,
            self.surge,
            self.held,
            self.config.compartments,
            &x.as_slice().try_into().expect("8 states"),
            u,
        );
        *o = LoadOutputs::default();
        o.wrench = w;
        let mut xdot = LoadState::zeros();
        let mut surge_breach = None;
        for k in 0..self.config.compartments {
            o.pendulum_angles[k] = x[2 * k];
            o.pendulum_rates[k] = x[2 * k + 1];
            o.slosh_frequencies[k] = self.pendulums[k].frequency_hz();
            o.invalid = o.invalid.or_else(|| PENDULUM_ANGLE.check(x[2 * k]));
            let sb = &self.surge[k];
            if self.config.longitudinal_slosh && sb.active() {
                o.surge_frequencies[k] = sb.omega / (2.0 * std::f64::consts::PI);
                let uk = &u[2 * k * MAX_BAYS..];
                o.surge_displacements[k] =
                    (0..sb.bays).map(|j| uk[2 * j]).sum::<f64>() / sb.bays as f64;
                // Each bay's mass as the pendulum of length g / omega_x^2 it stands for.
                let per_metre = sb.omega * sb.omega / crate::G;
                surge_breach = surge_breach.or_else(|| {
                    (0..sb.bays).find_map(|j| SURGE_ANGLE.check(uk[2 * j] * per_metre))
                });
            }
            if self.bodies[k].m_p > 0.0 {
                xdot[2 * k] = x[2 * k + 1];
                xdot[2 * k + 1] = thdd[k];
            }
        }
        o.invalid = o.invalid.or(surge_breach);
        xdot
    }
}

/// What a held motion fixes for every evaluation (docs/model.md section 10.2): the specific
/// force's [`Field`] and each compartment's [`Held`] terms.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct Hold<T = f64> {
    field: Field<T>,
    compartments: [Held<T>; MAX_COMPARTMENTS],
}

/// Writes into `held` the terms that the held motion `field` fixes for each of the first `n`
/// compartments under load mode `mode` ([`CompartmentBodies::held`]); the others' are left as
/// they were (no evaluation reads them).
fn held_terms<T: crate::vehicle::Real>(
    held: &mut Hold<T>,
    bodies: &[CompartmentBodies; MAX_COMPARTMENTS],
    n: usize,
    mode: LoadMode,
    field: &Field<T>,
) where
    f64: std::ops::Add<T, Output = T>
        + std::ops::Sub<T, Output = T>
        + std::ops::Mul<T, Output = T>
        + std::ops::Div<T, Output = T>,
{
    held.field = *field;
    for k in 0..n {
        held.compartments[k] = bodies[k].held(field, mode == LoadMode::Increment);
    }
}

/// dx/dt of the first N / 2 compartments under their held terms: a compartment without a slosh
/// degree of freedom (beyond `compartments`, empty or full: m_p = 0) has derivative 0. The step
/// integrates only the used compartments' states (N = 2 for one compartment, 8 for four).
#[inline]
fn rhs_of<const N: usize>(
    bodies: &[CompartmentBodies; MAX_COMPARTMENTS],
    held: &Hold,
    x: &SVector<f64, N>,
) -> SVector<f64, N> {
    let mut d = SVector::<f64, N>::zeros();
    for k in 0..N / 2 {
        let b = &bodies[k];
        if b.m_p > 0.0 {
            let (th, thd) = (x[2 * k], x[2 * k + 1]);
            d[2 * k] = thd;
            d[2 * k + 1] = b.theta_ddot_held(&held.field, &held.compartments[k], th, thd);
        }
    }
    d
}

/// The wrench about O (of the load mode `held` was built for) and each compartment's th'' at
/// state `x` and surge state `u` under the held terms.
fn wrench_of<T: crate::vehicle::Real>(
    bodies: &[CompartmentBodies; MAX_COMPARTMENTS],
    surge: &[SurgeBodies; MAX_COMPARTMENTS],
    held: &Hold<T>,
    n: usize,
    x: &[T; 2 * MAX_COMPARTMENTS],
    u: &[T; SURGE_STATES],
) -> (Wrench<T>, [T; MAX_COMPARTMENTS])
where
    f64: std::ops::Add<T, Output = T>
        + std::ops::Sub<T, Output = T>
        + std::ops::Mul<T, Output = T>
        + std::ops::Div<T, Output = T>,
{
    let mut w = Wrench::zero();
    let mut thdd = [T::cst(0.0); MAX_COMPARTMENTS];
    for k in 0..n {
        let (thdd_k, wk) =
            bodies[k].wrench_held(&held.field, &held.compartments[k], x[2 * k], x[2 * k + 1]);
        thdd[k] = thdd_k;
        w = w.plus(wk);
        if surge[k].bays > 0 && surge[k].active() {
            let b = &bodies[k];
            let ball_y = if b.m_p > 0.0 {
                b.a_p * x[2 * k].sin_cos().0
            } else {
                T::cst(0.0)
            };
            w = w.plus(surge[k].wrench(ball_y, &u[2 * k * MAX_BAYS..], &held.field));
        }
    }
    (w, thdd)
}

/// Refuses non-finite outputs, naming the first.
fn check_outputs(o: &LoadOutputs) -> Result<(), Error> {
    let w = o.wrench.components();
    let mut sum = 0.0;
    for k in 0..6 {
        sum += w[k];
    }
    for k in 0..MAX_COMPARTMENTS {
        sum += o.pendulum_angles[k] + o.pendulum_rates[k] + o.surge_displacements[k];
    }
    // A sum of finite values is finite unless it overflows (beyond 1e308: refused as well); a
    // NaN or an infinity makes it non-finite. Only then is the culprit looked for: the first
    // non-finite output, or the largest when each is finite.
    if sum.is_finite() {
        return Ok(());
    }
    let states = o
        .pendulum_angles
        .into_iter()
        .zip(o.pendulum_rates)
        .flat_map(|(a, r)| [a, r]);
    let all = || {
        WRENCH_OUTPUTS
            .iter()
            .chain(STATE_NAMES.iter())
            .zip(w.into_iter().chain(states.clone()))
    };
    let (output, value) = all()
        .find(|(_, v)| !v.is_finite())
        .or_else(|| all().max_by(|a, b| a.1.abs().total_cmp(&b.1.abs())))
        .expect("outputs");
    Err(Error::NonFiniteOutput { output, value })
}

/// The surge spring-masses of one compartment (docs/model.md section 13) of length `len` whose
/// centre is `centre` (relative to O, at the tank bottom's height) for pendulum parameters `p`:
/// `baffles_per_compartment + 1` equal bays, each with the first longitudinal mode of its length
/// from the modal solver (tabulated over the fill, [`SurgeTable`]). None in an empty or full
/// compartment or where the liquid is too thin to mesh.
fn surge_bodies(c: &LoadConfig, p: &PendulumParams, len: f64, centre: Vec3<f64>) -> SurgeBodies {
    let d = p.level.height_fraction;
    if !(d > 0.0 && d < 1.0) || p.mass <= 0.0 {
        return SurgeBodies::NONE;
    }
    let bays = c.baffles_per_compartment + 1;
    let bay = len / bays as f64;
    let section = c.section();
    let Some([omega, frac, hb]) = SurgeTable::shared(section, bay).at(d) else {
        return SurgeBodies::NONE;
    };
    if !(omega > 0.0 && frac > 0.0 && omega.is_finite() && frac.is_finite() && hb.is_finite()) {
        return SurgeBodies::NONE;
    }
    let mut centres = [[0.0; 3]; MAX_BAYS];
    for (j, r) in centres.iter_mut().enumerate().take(bays) {
        *r = [
            centre[0] + 0.5 * len - (j as f64 + 0.5) * bay,
            centre[1],
            centre[2] + hb * section.b,
        ];
    }
    SurgeBodies {
        bays,
        m_x: frac.min(1.0) * p.mass / bays as f64,
        omega,
        zeta: c.longitudinal_damping_ratio,
        centres,
    }
}

fn modal_table_for(config: &LoadConfig, old: Option<&Arc<ModalTable>>) -> Option<Arc<ModalTable>> {
    if config.pendulum_source != PendulumSource::Modal {
        return None;
    }
    match old {
        Some(t) if t.section == config.section() => Some(t.clone()),
        _ => Some(Arc::new(ModalTable::new(config.section()))),
    }
}
