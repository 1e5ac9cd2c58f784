//! The dynamic tractor tank-semitrailer (docs/model.md section 8): configuration, inputs, outputs,
//! stepping with the project's integrator, snapshots, the linearisation about straight running and
//! the closed-form linear steady state of the yaw plane.

use std::sync::Arc;

use nalgebra::DMatrix;

use super::equations::{
    idx, AxleTyres, Bodies, RollGeometry, Speeds, State, SteerFree, NU, NX, STATE_NAMES,
};
use super::exponential::{canonical_step, Etdrk4, MAX_STEP};
use super::params::ArticulatedParams;
use crate::integrate::StepStats;
use crate::lifecycle::{End, Finished, InputChange, Lifecycle, Vehicle};
use crate::params::{
    self as limits, check_finite, check_fraction, check_non_negative, check_positive, Breach,
    LiquidModel, Mode, ParamError, PendulumSource, SolverSettings, LATERAL_ACCELERATION,
    ROAD_WHEEL_ANGLE, SPEED_HIGH, SPEED_LOW, SPEED_MAX, TANK_WIDTH_ROAD,
};
use crate::pendulum::ModalTable;
use crate::quasi_static::N_COMPARTMENTS;
use crate::tank::{TankPreset, TankSection};
use crate::{Error, G};

pub use super::outputs::Outputs;

/// The pendulum's physical bound ([`crate::pendulum::PENDULUM_BOUND`]), checked at the end of
/// each step of every compartment.
pub use crate::pendulum::PENDULUM_BOUND;

/// What the outputs need from a state alone ([`Semitrailer::output_geometry`]): kept with the state, so
/// that a steer change at a kept state finishes the outputs from the new accelerations only.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct OutputGeometry {
    /// The load-transfer ratios, the largest in magnitude, and whether a wheel lifts.
    ltr: [f64; 3],
    largest: f64,
    lift: bool,
    /// Each compartment's fixed mass: the moment of its weight about the tank's lowest point,
    /// and the lever there of its lateral force.
    fixed: [(f64, f64); N_COMPARTMENTS],
    /// Each ball's lateral and vertical levers about the tank's lowest point (of its vertical
    /// and lateral force) and the sine and cosine of its angle (zeros for a massless ball).
    balls: [(f64, f64, f64, f64); N_COMPARTMENTS],
    /// The sine and cosine of the tank's roll that the balls' partials turn by
    /// ([`Bodies::tank_roll`]).
    roll: (f64, f64),
}

/// Everything the articulated model needs besides its inputs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArticulatedConfig {
    pub mode: Mode,
    /// Lever arms in the roll angles: exact (default) or section 3's small-angle forms.
    pub roll_geometry: RollGeometry,
    /// Tank cross-section (default T3); length, compartments and density are the vehicle's.
    pub tank: TankSection,
    pub liquid: LiquidModel,
    pub pendulum_source: PendulumSource,
    /// Slosh damping ratio zeta [-] of every compartment.
    pub slosh_damping_ratio: f64,
    /// Forward speed V [m/s] (vehicle mode).
    pub speed: f64,
    /// Road-wheel angle = steer / steering_ratio [-].
    pub steering_ratio: f64,
    pub vehicle: ArticulatedParams,
    /// The axle groups' lateral tyre model and its road (docs/model.md section 11.4): linear
    /// C_i alpha_i (default, section 8) or the Magic Formula per tyre at each side's load.
    pub tyres: AxleTyres,
    /// How a step is integrated: the exponential ETDRK4 (default) or the adaptive pair of `solver`.
    pub stepper: Stepper,
    /// The adaptive pair's settings (used with [`Stepper::Adaptive`]; `max_step` also bounds the
    /// step size of [`Model::step`] in both).
    pub solver: SolverSettings,
}

/// The integration of a step (docs/model.md section 8.8).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Stepper {
    /// ETDRK4 on the split x' = A x + N(x) (A = the Jacobian at rest), steps of at most
    /// [`super::exponential::MAX_STEP`]: the stiff unsprung roll modes integrated exactly.
    #[default]
    Exponential,
    /// The project's embedded Runge-Kutta pair with error control (`solver.method`, `tolerance`).
    Adaptive,
}

impl Stepper {
    pub const ALL: [Stepper; 2] = [Stepper::Exponential, Stepper::Adaptive];
    /// Interface name: `exponential`, `adaptive`.
    pub fn name(self) -> &'static str {
        match self {
            Stepper::Exponential => "exponential",
            Stepper::Adaptive => "adaptive",
        }
    }
}

impl Default for ArticulatedConfig {
    fn default() -> Self {
        Self {
            mode: Mode::Vehicle,
            roll_geometry: RollGeometry::Exact,
            tank: TankPreset::T3.section(),
            liquid: LiquidModel::Sloshing,
            pendulum_source: PendulumSource::Paper,
            slosh_damping_ratio: 0.0,
            speed: 20.0,
            steering_ratio: 1.0,
            vehicle: ArticulatedParams::default(),
            tyres: AxleTyres::default(),
            stepper: Stepper::Exponential,
            solver: SolverSettings::default(),
        }
    }
}

impl ArticulatedConfig {
    /// Validates every parameter (the same rules as the single unit's [`crate::ModelConfig`]).
    pub fn validate(&self) -> Result<(), ParamError> {
        TankSection::new(self.tank.a, self.tank.b)?;
        check_non_negative("slosh_damping_ratio", self.slosh_damping_ratio)?;
        if self.mode == Mode::Vehicle {
            check_positive("speed", self.speed)?;
            if SPEED_MAX.check(self.speed).is_some() {
                return Err(SPEED_MAX.refuse("speed", self.speed, self.speed));
            }
        } else {
            check_non_negative("speed", self.speed)?;
        }
        check_positive("steering_ratio", self.steering_ratio)?;
        self.vehicle.validate()?;
        self.tyres.validate()?;
        self.vehicle
            .roll
            .check_tank(&self.tank, ("tank_half_width", "tank_half_height"))?;
        self.solver.validate()
    }

    /// The warning limits of docs/limits.md the configuration breaks, in the table's order (the
    /// single unit's rules: [`crate::ModelConfig::warnings`]).
    pub fn warnings(&self) -> Vec<Breach> {
        let mut w = self.vehicle.roll.warnings(&self.tank);
        if self.mode == Mode::Vehicle {
            let speed = [SPEED_HIGH.check(self.speed), SPEED_LOW.check(self.speed)];
            // After the tank width, before the liquid mass: the table's order.
            let at = usize::from(w.first().is_some_and(|b| b.limit == &TANK_WIDTH_ROAD));
            for b in speed.into_iter().flatten().rev() {
                w.insert(at, b);
            }
        }
        w
    }

    /// The first warning limit the inputs break with this configuration (road-wheel angle in mode
    /// vehicle, the prescribed a_y in the others).
    #[inline]
    pub fn input_warning(&self, steer: f64, a_y: f64) -> Option<Breach> {
        match self.mode {
            Mode::Vehicle => ROAD_WHEEL_ANGLE.check(steer / self.steering_ratio),
            Mode::RollPlane | Mode::Tank => LATERAL_ACCELERATION.check(a_y),
        }
    }
}

/// Inputs held constant over a step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inputs {
    /// Steer input [rad]; road-wheel angle = steer / steering_ratio (vehicle mode).
    pub steer: f64,
    /// Prescribed lateral acceleration [m/s^2] (roll_plane and tank modes).
    pub a_y: f64,
    /// Volume fraction of each compartment, front to rear [-].
    pub fills: [f64; N_COMPARTMENTS],
}

impl Default for Inputs {
    fn default() -> Self {
        Self {
            steer: 0.0,
            a_y: 0.0,
            fills: [0.6; N_COMPARTMENTS],
        }
    }
}

impl Inputs {
    /// Validates the inputs (finite; each fill in [0, 1], named `fill_1`..`fill_4`).
    #[inline]
    pub fn validate(&self) -> Result<(), ParamError> {
        check_finite("steer", self.steer)?;
        check_finite("a_y", self.a_y)?;
        for (i, f) in self.fills.iter().enumerate() {
            check_fraction(FILL_NAMES[i], *f)?;
        }
        Ok(())
    }
}

/// Names of the per-compartment fill inputs.
pub const FILL_NAMES: [&str; N_COMPARTMENTS] = ["fill_1", "fill_2", "fill_3", "fill_4"];

/// The part of a model that changes during a simulation: enough to continue bit-for-bit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModelState {
    pub time: f64,
    pub x: [f64; NX],
    pub h_next: f64,
    pub inputs: Inputs,
}

/// The tractor-semitrailer's part of its [`Model`] ([`Vehicle`]): the configuration and what is
/// derived from it and the fills (the modal table, the bodies, the exponential stepper's
/// matrices); the equations of motion ([`Bodies`]) and the outputs are written over it.
#[derive(Debug, Clone)]
pub struct Semitrailer {
    config: ArticulatedConfig,
    modal: Option<Arc<ModalTable>>,
    bodies: Bodies,
    /// The exponential stepper's matrices for the last internal step length (derived: rebuilt,
    /// in place when not shared, at the first step after the bodies or the step length change).
    etd: Option<Arc<Etdrk4>>,
    /// Whether `etd` was built for the current bodies (a fill or configuration change clears it;
    /// the next step rebuilds the matrices in place).
    etd_current: bool,
}

/// What the evaluation of the kept first stage left ([`Vehicle::Kept`]).
#[derive(Debug, Clone, Default)]
pub struct SemitrailerKept {
    /// The steer-free assembly of the first stage's forces, when known with it: a steer change
    /// then finishes the first stage without a new evaluation.
    free: Option<SteerFree>,
    /// What the outputs need from the state alone, at the kept state (kept with the outputs).
    geometry: OutputGeometry,
}

/// The bodies a change of fill replaced ([`Vehicle::Derived`]), put back on a refusal.
#[derive(Debug)]
pub struct Refilled {
    bodies: Bodies,
    etd_current: bool,
}

/// The articulated tank-vehicle model: configuration, inputs, time and state; the one
/// [`Lifecycle`] over the tractor-semitrailer's equations ([`Semitrailer`]), its outputs kept
/// with the state.
pub type Model = Lifecycle<Semitrailer>;

impl Vehicle for Semitrailer {
    type Config = ArticulatedConfig;
    type Inputs = Inputs;
    type State = State;
    type Kept = SemitrailerKept;
    type Outputs = Outputs;
    type Derived = Refilled;
    /// The steer-free assembly of the step's last evaluation and the outputs' geometry there.
    type Pending = SemitrailerKept;
    type Snapshot = ModelState;
    const STATE_NAMES: &'static [&'static str] = &STATE_NAMES;
    const INTERNAL_STEP: Option<&'static str> = None;

    fn validate_config(config: &ArticulatedConfig) -> Result<(), ParamError> {
        config.validate()
    }

    fn new(config: ArticulatedConfig, inputs: &Inputs) -> Result<Self, Error> {
        let modal = modal_table_for(&config, None);
        let bodies = bodies_for(&config, modal.as_deref(), &inputs.fills)?;
        Ok(Self {
            config,
            modal,
            bodies,
            etd: None,
            etd_current: false,
        })
    }

    fn configure(&mut self, config: ArticulatedConfig, inputs: &Inputs) -> Result<(), Error> {
        let modal = modal_table_for(&config, self.modal.as_ref());
        let bodies = bodies_for(&config, modal.as_deref(), &inputs.fills)?;
        self.modal = modal;
        self.bodies = bodies;
        self.etd_current = false;
        self.config = config;
        Ok(())
    }

    fn config(&self) -> &ArticulatedConfig {
        &self.config
    }

    fn solver_settings(config: &ArticulatedConfig) -> &SolverSettings {
        &config.solver
    }

    #[inline(always)]
    fn internal_step(&self) -> f64 {
        match self.config.stepper {
            Stepper::Exponential => MAX_STEP.min(self.config.solver.max_step),
            Stepper::Adaptive => self.config.solver.max_step,
        }
    }

    #[inline(always)]
    fn validate_inputs(inputs: &Inputs) -> Result<(), ParamError> {
        inputs.validate()
    }

    #[inline(always)]
    fn input_change(old: &Inputs, new: &Inputs) -> InputChange {
        let bits = |u: &Inputs| {
            let mut b = [u.steer.to_bits(), u.a_y.to_bits(), 0, 0, 0, 0];
            for (c, f) in u.fills.iter().enumerate() {
                b[2 + c] = f.to_bits();
            }
            b
        };
        if bits(new) == bits(old) {
            InputChange::Same
        } else if bits(&Inputs {
            steer: old.steer,
            ..*new
        }) == bits(old)
        {
            InputChange::Finish
        } else {
            InputChange::Evaluate
        }
    }

    fn refill(&mut self, old: &Inputs, new: &Inputs) -> Result<Option<Refilled>, Error> {
        if new.fills == old.fills {
            return Ok(None);
        }
        let bodies = bodies_for(&self.config, self.modal.as_deref(), &new.fills)?;
        Ok(Some(Refilled {
            bodies: std::mem::replace(&mut self.bodies, bodies),
            etd_current: std::mem::replace(&mut self.etd_current, false),
        }))
    }

    fn unfill(&mut self, saved: Refilled) {
        (self.bodies, self.etd_current) = (saved.bodies, saved.etd_current);
    }

    /// Zeroes in `x` the states the mode does not have (a rigid compartment keeps its pendulum
    /// state).
    #[inline]
    fn restrict(&self, x: &mut State) {
        let mode = self.config.mode;
        if mode != Mode::Vehicle {
            for j in [idx::V1, idx::R1, idx::GAMMA_DOT, idx::GAMMA] {
                x[j] = 0.0;
            }
        }
        if mode == Mode::Tank {
            for j in 0..6 {
                x[idx::S_DOT + j] = 0.0;
                x[idx::S + j] = 0.0;
            }
        }
    }

    fn first_stage(&self, x: &State, inputs: &Inputs, kept: &mut SemitrailerKept) -> State {
        let free = self.bodies.assemble(x, inputs.a_y);
        let (k, _) = self.bodies.finish(&free, x, self.road_wheel_angle(inputs));
        kept.free = Some(free);
        k
    }

    #[inline(always)]
    fn forget(kept: &mut SemitrailerKept) {
        kept.free = None;
    }

    fn outputs(
        &self,
        x: &State,
        inputs: &Inputs,
        k: &State,
        kept: &mut SemitrailerKept,
    ) -> Result<Outputs, Error> {
        let geometry = self.output_geometry(x);
        let o = self.outputs_from(x, inputs, &geometry, k);
        if let Some((output, value)) = o.first_non_finite() {
            return Err(Error::NonFiniteOutput { output, value });
        }
        kept.geometry = geometry;
        Ok(o)
    }

    /// Only the steer changed at a known first stage and assembly: the same state and assembly,
    /// the forces finished with the new steer (the bits a fresh evaluation gives), and the
    /// outputs from the kept geometry and the new accelerations, checked finite.
    #[inline(always)]
    fn finish(
        &self,
        x: &State,
        inputs: &Inputs,
        kept: &SemitrailerKept,
    ) -> Option<Finished<Semitrailer>> {
        let free = kept.free.as_ref()?;
        let (k, _) = self.bodies.finish(free, x, self.road_wheel_angle(inputs));
        let outputs = self.outputs_from(x, inputs, &kept.geometry, &k);
        Some(match outputs.first_non_finite() {
            Some((output, value)) => Err(Error::NonFiniteOutput { output, value }),
            None => Ok((k, outputs)),
        })
    }

    #[inline(always)]
    fn keep(kept: &mut SemitrailerKept, _: &mut Inputs, pending: SemitrailerKept) {
        *kept = pending;
    }

    fn snapshot(time: f64, x: &State, h_next: f64, inputs: &Inputs) -> ModelState {
        let mut xs = [0.0; NX];
        xs.copy_from_slice(x.as_slice());
        ModelState {
            time,
            x: xs,
            h_next,
            inputs: *inputs,
        }
    }

    fn unpack(s: &ModelState) -> (f64, &[f64], f64, Inputs) {
        (s.time, &s.x, s.h_next, s.inputs)
    }
}

impl Model {
    pub fn bodies(&self) -> &Bodies {
        &self.eq.bodies
    }

    /// Whether some axle group is at its friction limit now (Magic Formula tyres past the peak
    /// slip of the more loaded side, docs/model.md section 11.4; never with linear tyres).
    pub fn sliding(&self) -> bool {
        let bd = self.bodies();
        if !bd.tyres_can_slide() {
            return false;
        }
        let x = self.state();
        let alpha = bd.slip_angles(x, self.road_wheel_angle());
        (0..3).any(|i| bd.axle_sliding(i, alpha[i], x[idx::U + i]))
    }

    /// Sets the inputs (steer, a_y and every compartment's fill); rebuilds the bodies only when a
    /// fill changed. On error (an input out of its limits, or one that would make an output
    /// non-finite) nothing changes.
    pub fn set_inputs(&mut self, inputs: Inputs) -> Result<(), Error> {
        self.change_inputs(inputs)
    }

    /// Sets one compartment's fill (0-based `compartment`), the other inputs kept; as
    /// [`Model::set_inputs`].
    pub fn set_fill(&mut self, compartment: usize, fill: f64) -> Result<(), Error> {
        let mut u = self.inputs;
        let slot = u
            .fills
            .get_mut(compartment)
            .ok_or_else(|| ParamError::new("compartment", compartment as f64, "must be 0..=3"))?;
        *slot = fill;
        self.set_inputs(u)
    }

    /// The state vector (for a host's save and restore; [`STATE_NAMES`] names its entries).
    pub fn state_vector(&self) -> [f64; NX] {
        let mut x = [0.0; NX];
        x.copy_from_slice(self.x.as_slice());
        x
    }

    /// Sets the state vector at the current time and inputs (the states a mode does not have are
    /// zeroed). On error (a non-finite entry, or one that would make an output non-finite) nothing
    /// changes.
    pub fn set_state_vector(&mut self, x: &[f64; NX]) -> Result<(), Error> {
        self.set_state(&ModelState {
            x: *x,
            ..self.snapshot()
        })
    }

    /// Zeroes in `x` the states the mode does not have (what setting a state does): with them
    /// zero, the right-hand side gives them derivative 0, so they stay zero.
    #[inline]
    pub fn restrict(&self, x: &mut State) {
        self.eq.restrict(x)
    }

    /// k_ti th_ui / (W_i T_i / 2) of each axle group at the current state, without the limit of
    /// the load-transfer ratio: abs >= 1 is wheel lift on that axle (docs/model.md section 8.3).
    /// Unlike the limited ratio it passes through +-1, so 1 -+ it changes sign at the lift.
    pub fn lift_ratios(&self) -> [f64; 3] {
        let bd = &self.eq.bodies;
        std::array::from_fn(|i| bd.k_t[i] * self.x[idx::U + i] / bd.lim[i])
    }

    /// PENDULUM_BOUND^2 - theta_c^2 of each compartment at the current state: positive inside the
    /// pendulum's bound, zero on it, negative past it (smooth, unlike PENDULUM_BOUND - abs(theta_c),
    /// so that a host's zero-crossing search sees it as an ordinary function of the state).
    pub fn pendulum_bound_margins(&self) -> [f64; N_COMPARTMENTS] {
        std::array::from_fn(|c| {
            let th = self.x[idx::TH + c];
            PENDULUM_BOUND * PENDULUM_BOUND - th * th
        })
    }

    /// Road-wheel angle [rad].
    pub fn road_wheel_angle(&self) -> f64 {
        self.inputs.steer / self.eq.config.steering_ratio
    }

    /// dx/dt at `x` with the current inputs.
    #[inline]
    pub fn rhs(&self, x: &State) -> State {
        self.eq
            .bodies
            .rhs(x, self.road_wheel_angle(), self.inputs.a_y)
            .0
    }

    /// Advances by `dt` [s] with the inputs held constant (to a communication point). The outputs at
    /// the new state are computed from the integrator's last stage and checked before the step is
    /// committed: on error (a step size out of range, an integrator failure, a non-finite output)
    /// nothing changes.
    pub fn step(&mut self, dt: f64) -> Result<StepStats, Error> {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx") {
            // SAFETY: the CPU has AVX, checked just now.
            return unsafe { self.step_avx(dt) };
        }
        self.step_with(dt, Bodies::evaluate)
    }

    /// [`Model::step`] compiled for AVX: the same operations in the same order (no fused
    /// multiply-add: Rust never contracts), so the same bits, with the stepper's 24 x 24
    /// matrix-vector products four lanes wide instead of two. The right-hand side is a closure of
    /// this function so that it is compiled for AVX too (a closure takes its enclosing function's
    /// target features).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx")]
    fn step_avx(&mut self, dt: f64) -> Result<StepStats, Error> {
        self.step_with(
            dt,
            |b: &Bodies, y: &State, a_y, delta, last: &mut SteerFree| {
                b.evaluate(y, a_y, delta, last)
            },
        )
    }

    /// [`Model::step`] with the right-hand side `eval` (f at y for a_y and the road-wheel angle,
    /// leaving the steer-free assembly of that evaluation in `last`).
    #[inline(always)]
    fn step_with(
        &mut self,
        dt: f64,
        eval: impl Fn(&Bodies, &State, f64, f64, &mut SteerFree) -> State,
    ) -> Result<StepStats, Error> {
        let t_end = self.step_end(dt)?;
        self.advance(dt, t_end, &eval)
    }

    /// The integration of [`Model::step_with`] over `dt` to `t_end` (checked by
    /// [`Lifecycle::step_end`]), with the outputs at the end computed and checked, and the
    /// pendulums' bound. Changes nothing of the model but the stepper's matrices before the end
    /// is accepted ([`Lifecycle::accept`]).
    #[inline(always)]
    fn advance(
        &mut self,
        dt: f64,
        t_end: f64,
        eval: &impl Fn(&Bodies, &State, f64, f64, &mut SteerFree) -> State,
    ) -> Result<StepStats, Error> {
        let mut solver = self.solver;
        let (t, x, k, free, stats) = match self.eq.config.stepper {
            Stepper::Exponential => {
                let (x, k, free, stats) = self.advance_exponential(dt, eval)?;
                (t_end, x, Some(k), Some(free), stats)
            }
            Stepper::Adaptive => {
                let mut t = self.time;
                let mut x = self.x;
                let mut k = self.k_first;
                let (delta, a_y) = (self.road_wheel_angle(), self.inputs.a_y);
                let bodies = &self.eq.bodies;
                let stats = solver.advance(
                    |_, x: &State| bodies.rhs(x, delta, a_y).0,
                    &mut t,
                    &mut x,
                    t_end,
                    &mut k,
                )?;
                (t, x, k, None, stats)
            }
        };
        // The integrator leaves f(t_end, x_end) in k on success.
        let k_end = match k {
            Some(k) => k,
            None => self.rhs(&x),
        };
        let geometry = self.eq.output_geometry(&x);
        let outputs = self.eq.outputs_from(&x, &self.inputs, &geometry, &k_end);
        if let Some((output, value)) = outputs.first_non_finite() {
            return Err(Error::NonFiniteOutput { output, value });
        }
        if let Some(c) = (0..N_COMPARTMENTS).find(|&c| x[idx::TH + c].abs() > PENDULUM_BOUND) {
            return Err(Error::PendulumBound {
                compartment: c + 1,
                angle: x[idx::TH + c],
                time: self.time,
            });
        }
        let end = End {
            solver,
            time: t,
            x,
            k_first: Some(k_end),
            outputs,
            pending: SemitrailerKept { free, geometry },
        };
        self.accept(end);
        Ok(stats)
    }

    /// ETDRK4 over `dt` in equal steps of at most [`super::exponential::MAX_STEP`] (and of at most
    /// `solver.max_step`): the new state, f there, the steer-free assembly of f there and the work.
    /// The model is not changed (but for the stepper's matrices, which depend only on the bodies
    /// and the step length).
    #[inline(always)]
    fn advance_exponential(
        &mut self,
        dt: f64,
        eval: &impl Fn(&Bodies, &State, f64, f64, &mut SteerFree) -> State,
    ) -> Result<(State, State, SteerFree, StepStats), Error> {
        let cap = MAX_STEP.min(self.eq.config.solver.max_step);
        let n = ((dt / cap) * (1.0 - 1e-12)).ceil().max(1.0);
        // The matrices are computed once per step length: the internal step is rounded to 9
        // significant digits (a host's 1 ms steps that come out of time differences as
        // 0.0009999999999998899 s share those of 1 ms), and the rest of dt, a few 1e-16 of it, is
        // an explicit Euler step at the end, so that the time advances by dt exactly.
        let h = canonical_step(dt / n);
        let rest = dt - n * h;
        let etd = match &mut self.eq.etd {
            Some(e) if self.eq.etd_current && e.h.to_bits() == h.to_bits() => e.clone(),
            slot => {
                self.eq.etd_current = true;
                // In place when no clone of the model shares the matrices, else in a new Arc.
                match slot.as_mut().and_then(Arc::get_mut) {
                    Some(e) => e.rebuild(&self.eq.bodies, h),
                    None => *slot = Some(Arc::new(Etdrk4::new(&self.eq.bodies, h))),
                }
                slot.clone().expect("set above")
            }
        };
        let (delta, a_y) = (self.road_wheel_angle(), self.inputs.a_y);
        let bodies = &self.eq.bodies;
        let mut x = self.x;
        // f and its assembly at the current state, then at each evaluation (ETDRK4's last one is
        // at the new state).
        let mut last = match self.kept.free {
            Some(free) if self.k_first.is_some() => free,
            _ => bodies.assemble(&x, a_y),
        };
        let mut f = match self.k_first {
            Some(k) => k,
            None => bodies.finish(&last, &x, delta).0,
        };
        let mut rhs = |y: &State| eval(bodies, y, a_y, delta, &mut last);
        let steps = n as u32;
        for i in 0..steps {
            match etd.step(&x, &f, &mut rhs) {
                Some((xn, fn_)) => (x, f) = (xn, fn_),
                None => {
                    return Err(crate::integrate::IntegrationError::NonFinite {
                        t: self.time + i as f64 * h,
                    }
                    .into())
                }
            }
        }
        let mut evaluations = 4 * steps;
        if rest != 0.0 {
            x += rest * f;
            f = rhs(&x);
            evaluations += 1;
        }
        Ok((
            x,
            f,
            last,
            StepStats {
                accepted: steps,
                rejected: 0,
                evaluations,
            },
        ))
    }

    /// The outputs at the current time and state (kept with the state: no computation here).
    #[inline]
    pub fn outputs(&self) -> Outputs {
        self.outputs
    }

    /// The output called `name` (the names of [`super::outputs::OUTPUTS`]), None for an unknown
    /// name.
    pub fn output(&self, name: &str) -> Option<f64> {
        super::outputs::output(name).map(|s| s.value(&self.outputs()))
    }

    /// Indices of the states that are degrees of freedom in this mode and loading.
    pub fn active_states(&self) -> Vec<usize> {
        let act = &self.eq.bodies.active;
        let mut v: Vec<usize> = (0..NU).filter(|&j| act[j]).collect();
        v.extend((2..NU).filter(|&j| act[j]).map(|j| j + idx::Q_OFFSET));
        v
    }

    /// Jacobian of the right-hand side at `x` over the active states (central differences), the
    /// linearisation of docs/model.md section 8.5.
    pub fn jacobian(&self, x: &State) -> DMatrix<f64> {
        let act = self.active_states();
        let n = act.len();
        let mut j = DMatrix::zeros(n, n);
        for (c, &k) in act.iter().enumerate() {
            let h = 1e-7 * (1.0 + x[k].abs());
            let (mut xp, mut xm) = (*x, *x);
            xp[k] += h;
            xm[k] -= h;
            let (fp, fm) = (self.rhs(&xp), self.rhs(&xm));
            for (r, &i) in act.iter().enumerate() {
                j[(r, c)] = (fp[i] - fm[i]) / (2.0 * h);
            }
        }
        j
    }

    /// Eigenvalues of the linearisation about straight running at rest (zero steer), sorted by
    /// decreasing real part.
    pub fn eigenvalues(&self) -> Vec<nalgebra::Complex<f64>> {
        let mut m = self.clone();
        m.inputs.steer = 0.0;
        m.inputs.a_y = 0.0;
        let j = m.jacobian(&State::zeros());
        let mut ev: Vec<_> = j.complex_eigenvalues().iter().copied().collect();
        ev.sort_by(|a, b| b.re.partial_cmp(&a.re).unwrap_or(std::cmp::Ordering::Equal));
        ev
    }
}

impl Semitrailer {
    /// Road-wheel angle [rad] of `inputs`.
    #[inline(always)]
    fn road_wheel_angle(&self, inputs: &Inputs) -> f64 {
        inputs.steer / self.config.steering_ratio
    }

    /// What the outputs need from the state `x` alone (no accelerations, no inputs).
    fn output_geometry(&self, x: &State) -> OutputGeometry {
        let bd = &self.bodies;
        let mut ltr = [0.0; 3];
        let mut lift = false;
        for (i, l) in ltr.iter_mut().enumerate() {
            let u = x[idx::U + i];
            lift |= (bd.k_t[i] * u).abs() >= bd.lim[i];
            *l = bd.tyre_moment(i, u) / bd.lim[i];
        }
        let largest = ltr
            .iter()
            .copied()
            .fold(0.0_f64, |m, v| if v.abs() > m.abs() { v } else { m });
        // The liquid's particles (fixed masses and balls) in the road frame; their weights'
        // moments and their lateral forces' levers about the tank's lowest point.
        let (s3, u3) = (x[idx::S + 2], x[idx::U + 2]);
        let ((ss, cs), (su, cu)) = crate::trig::sin_cos2(s3, u3);
        let zu3 = bd.z_u[2];
        let pos = |y: f64, z: f64| (-zu3 * su + y * cs - z * ss, zu3 * cu + y * ss + z * cs);
        let bottom = pos(0.0, bd.z_bottom);
        let mut fixed = [(0.0, 0.0); N_COMPARTMENTS];
        let mut balls = [(0.0, 0.0, 0.0, 0.0); N_COMPARTMENTS];
        for (c, cp) in bd.compartments.iter().enumerate() {
            let p = &cp.pendulum;
            let (yf, zf) = pos(0.0, cp.z_fixed);
            fixed[c] = ((yf - bottom.0) * (-p.fixed_mass * G), zf - bottom.1);
            if p.pendulum_mass > 0.0 {
                let th = x[idx::TH + c];
                let (st, ct) = crate::trig::sin_cos(th);
                let (yb, zb) = (p.a_p * st, cp.b_centre - p.b_p * ct);
                let (yp, zp) = pos(yb, zb);
                balls[c] = (yp - bottom.0, zp - bottom.1, st, ct);
            }
        }
        let roll = match bd.roll_geometry {
            RollGeometry::Exact => (ss, cs),
            RollGeometry::SmallAngle => (s3, 1.0),
        };
        OutputGeometry {
            ltr,
            largest,
            lift,
            fixed,
            balls,
            roll,
        }
    }

    /// The outputs at state `x` with `inputs`, from its [`Semitrailer::output_geometry`] and
    /// `k` = f(x) the right-hand side there.
    fn outputs_from(
        &self,
        x: &State,
        inputs: &Inputs,
        geometry: &OutputGeometry,
        k: &State,
    ) -> Outputs {
        let bd = &self.bodies;
        let a_in = inputs.a_y;
        let ud = Speeds::from_fn(|j, _| k[j]);
        let a = bd.base_acceleration(x, a_in);
        let g = &bd.geometry;
        let vehicle = bd.mode == Mode::Vehicle;
        let base = |w: [f64; 3]| {
            if vehicle {
                w[0] * ud[0] + w[1] * ud[1] + w[2] * ud[2]
            } else {
                0.0
            }
        };
        // Liquid forces on the tank (fixed masses and balls) from the particles' accelerations
        // (the partial velocities of section 8.2, the balls' exact in theta), the fixed masses'
        // vertical force their weight; moment about the tank's lowest point.
        let zu3 = bd.z_u[2];
        let (mut fy, mut fz, mut mom) = (0.0, 0.0, 0.0);
        for (c, cp) in bd.compartments.iter().enumerate() {
            let p = &cp.pendulum;
            let b = trailer_base(g, cp.xi);
            let a_rel_f = -cp.z_fixed * ud[idx::S_DOT + 2] - zu3 * ud[idx::U_DOT + 2];
            let fyf = -p.fixed_mass * (a + base(b) + a_rel_f);
            let mut fyc = fyf;
            fz -= p.fixed_mass * G;
            let (weight, lever) = geometry.fixed[c];
            mom += weight - lever * fyf;
            if p.pendulum_mass > 0.0 {
                let (dy, dz, st, ct) = geometry.balls[c];
                let (a_rel, a_vert) = bd.ball_acceleration(c, x, &ud, (st, ct), geometry.roll);
                let fyp = -p.pendulum_mass * (a + base(b) + a_rel);
                let fzp = -p.pendulum_mass * (G + a_vert);
                mom += dy * fzp - dz * fyp;
                fyc += fyp;
                fz += fzp;
            }
            fy += fyc;
        }
        let tractor_ay = if vehicle { ud[idx::V1] + a } else { a_in };
        let trailer_ay = if vehicle {
            tractor_ay + base(trailer_base(g, bd.trailer_xi)) - ud[idx::V1]
        } else {
            a_in
        };
        let v = if vehicle { self.config.speed } else { 0.0 };
        let invalid = self.validity(x, inputs, geometry);
        Outputs {
            roll_angle: x[idx::S + 2],
            roll_angles: std::array::from_fn(|i| x[idx::S + i]),
            unsprung_roll_angles: std::array::from_fn(|i| x[idx::U + i]),
            load_transfer_ratios: geometry.ltr,
            load_transfer_ratio: geometry.largest,
            articulation_angle: x[idx::GAMMA],
            trailer_lateral_acceleration: trailer_ay,
            trailer_yaw_rate: x[idx::R1] - x[idx::GAMMA_DOT],
            lateral_acceleration: tractor_ay,
            yaw_rate: x[idx::R1],
            sideslip: if v > 0.0 { x[idx::V1] / v } else { 0.0 },
            roll_rate: x[idx::S_DOT + 2],
            pendulum_angles: std::array::from_fn(|c| x[idx::TH + c]),
            slosh_force: fy,
            slosh_moment: mom,
            slosh_force_vertical: fz,
            wheel_lift: geometry.lift,
            valid: invalid.is_none(),
            invalid,
        }
    }

    /// The first validity limit of docs/limits.md the state `x` breaks with the current inputs,
    /// None inside the range of validity: the single unit's rules applied to every body and
    /// compartment. In this order: wheel lift on any axle group (the largest unlimited ratio
    /// `lift`), the sprung roll th_s1..th_s3, the pendulum angle of every compartment that has a
    /// ball, then (mode `vehicle`, linear tyres) the slip angle of each axle group.
    #[inline]
    fn validity(&self, x: &State, inputs: &Inputs, geometry: &OutputGeometry) -> Option<Breach> {
        let bd = &self.bodies;
        if geometry.lift {
            let ratio = (0..3)
                .map(|i| bd.k_t[i] * x[idx::U + i] / bd.lim[i])
                .fold(0.0_f64, |m, v| if v.abs() > m.abs() { v } else { m });
            return Some(Breach {
                limit: &limits::WHEEL_LIFT,
                value: ratio,
            });
        }
        for i in 0..3 {
            if let Some(b) = limits::ROLL_ANGLE.check(x[idx::S + i]) {
                return Some(b);
            }
        }
        for (c, cp) in bd.compartments.iter().enumerate() {
            if cp.pendulum.pendulum_mass > 0.0 {
                if let Some(b) = limits::PENDULUM_ANGLE.check(x[idx::TH + c]) {
                    return Some(b);
                }
            }
        }
        // The slip-angle limit is that of linear tyres; the Magic Formula holds past it.
        if bd.tyres.tyres != crate::tyre::Tyres::Linear {
            return None;
        }
        bd.slip_angles(x, self.road_wheel_angle(inputs))
            .into_iter()
            .find_map(|a| limits::TYRE_SLIP.check(a))
    }
}

use super::equations::trailer_base;

fn modal_table_for(
    config: &ArticulatedConfig,
    old: Option<&Arc<ModalTable>>,
) -> Option<Arc<ModalTable>> {
    if config.pendulum_source != PendulumSource::Modal || config.liquid == LiquidModel::Rigid {
        return None;
    }
    match old {
        Some(t) if t.section == config.tank => Some(t.clone()),
        _ => Some(Arc::new(ModalTable::new(config.tank))),
    }
}

fn bodies_for(
    config: &ArticulatedConfig,
    modal: Option<&ModalTable>,
    fills: &[f64; N_COMPARTMENTS],
) -> Result<Bodies, ParamError> {
    let mut b = Bodies::new(
        &config.vehicle,
        config.tank,
        config.mode,
        config.roll_geometry,
        config.speed,
        config.liquid,
        config.pendulum_source,
        modal,
        config.slosh_damping_ratio,
        fills,
    )?;
    b.tyres = config.tyres;
    Ok(b)
}

/// The closed-form linear steady state of the yaw plane (docs/model.md section 8.4): yaw rate
/// [rad/s], tractor lateral velocity [m/s] and articulation angle [rad] at road-wheel angle `delta`
/// and speed `v`, with M_i = W_i / g the axle loads (as masses) and the stations of `geometry`.
pub fn linear_steady_state(
    geometry: &super::params::Geometry,
    m_axle: [f64; 3],
    cornering: [f64; 3],
    kappa_fr: f64,
    v: f64,
    delta: f64,
) -> (f64, f64, f64) {
    let g = geometry;
    let k = m_axle[0] / cornering[0] - m_axle[1] / cornering[1];
    let r = v * delta / (g.l1 + k * v * v);
    let v1 = g.b * r - v * v * r * m_axle[1] / cornering[1];
    let gamma = r
        * ((g.l2 - kappa_fr * g.l1) / v
            + v * (m_axle[1] / cornering[1] - m_axle[2] / cornering[2]));
    (r, v1, gamma)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The step compiled for AVX (what [`Model::step`] takes on this machine when it has AVX) and
    /// the same step compiled for the baseline give the same bits: a serpentine with a fill
    /// drained on the way (new bodies and stepper matrices), 3,000 steps of 1 ms, every state,
    /// derivative and output compared.
    #[test]
    fn avx_step_equals_the_baseline_step() {
        let mut fast = Model::new(ArticulatedConfig::default()).unwrap();
        let mut base = fast.clone();
        for i in 0..3000 {
            let t = i as f64 * 1e-3;
            let mut u = Inputs {
                steer: 0.1 * (0.4 * t).sin(),
                ..Inputs::default()
            };
            u.fills[1] = 0.6 - 1e-4 * (i / 100) as f64;
            fast.set_inputs(u).unwrap();
            base.set_inputs(u).unwrap();
            fast.step(1e-3).unwrap();
            base.step_with(1e-3, Bodies::evaluate).unwrap();
            let bits = |m: &Model| {
                let o = m.outputs();
                let mut v: Vec<u64> =
                    m.x.iter()
                        .chain(m.k_first.unwrap().iter())
                        .map(|v| v.to_bits())
                        .collect();
                v.extend(
                    [o.roll_angle, o.load_transfer_ratio, o.lateral_acceleration].map(f64::to_bits),
                );
                v
            };
            assert_eq!(bits(&fast), bits(&base), "step {i}");
        }
        #[cfg(target_arch = "x86_64")]
        if !std::arch::is_x86_feature_detected!("avx") {
            eprintln!("avx_step_equals_the_baseline_step: no AVX here: both ran the baseline step");
        }
    }
}
