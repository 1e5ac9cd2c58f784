//! The liquid as a load element for the host's own vehicle model (docs/model.md section 10;
//! MODEL.md section 10): the host sends the tank's motion (specific force at its point O, angular
//! velocity and acceleration, all in the tank frame T), the element returns the liquid's force and
//! moment on the tank about O. Each compartment carries section 4's trammel pendulum with its own
//! fill; one compartment (the single unit's tank) or the semitrailer's four of section 8.
//!
//! - [`equations`]: one compartment's pendulum and wrench, generic over the scalar;
//! - `config`: the configuration, the inputs and their names and limits;
//! - `outputs`: the outputs, the rigid payload, the states' names, the finite-output rule;
//! - `surge_modes`: the longitudinal slosh's bays and their coordinates for Model Exchange;
//! - this module: the element's lifecycle (state, integration, outputs checked finite at every
//!   change, rollback on refusal) and its evaluation of the equations.
//!
//! Load modes ([`LoadMode`]): `increment` (default) returns the pendulum model's wrench minus that
//! of the rigid payload the host carries (the whole liquid as a point mass at its static centroid,
//! published by [`LiquidLoad::payload`]), so the weight is never counted twice and an explicit
//! coupling stays stable at any fill; `full` returns the whole liquid's wrench (with the line
//! mass's pitch and yaw inertia), for a host that carries no liquid.

mod config;
pub mod equations;
mod outputs;
mod surge_modes;

use std::sync::Arc;

use nalgebra::SVector;

use crate::dual::Dual;
use crate::integrate::{Integrator, StepStats};
use crate::params::{
    check_finite, check_non_negative, LiquidModel, ParamError, PendulumSource, PENDULUM_ANGLE,
    SURGE_ANGLE,
};
use crate::pendulum::{ModalTable, PendulumParams, PENDULUM_BOUND};
use crate::Error;

pub use config::*;
pub use equations::{CompartmentBodies, Field, Held, Motion, SurgeBodies, Vec3, Wrench, MAX_BAYS};
use outputs::check_outputs;
pub use outputs::{LoadOutputs, Payload, STATE_NAMES};
use surge_modes::{bays_of, modes_of, modes_rhs_of, surge_bodies};
pub use surge_modes::{SurgeModes, SURGE_MODES, SURGE_MODE_NAMES};

/// Length of the surge state: (u, u') per bay of every compartment, compartment k's bay j at
/// `2 (k MAX_BAYS + j)`.
pub const SURGE_STATES: usize = 2 * MAX_COMPARTMENTS * MAX_BAYS;

/// Largest number of compartments (the semitrailer's four).
pub const MAX_COMPARTMENTS: usize = 4;

/// The element's state: [theta_1, theta_1', ..., theta_4, theta_4'] [rad, rad/s]; the unused
/// compartments' entries stay 0.
pub type LoadState = SVector<f64, { 2 * MAX_COMPARTMENTS }>;

coded_enum!(LoadMode);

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
    pub fn outputs(&self) -> &LoadOutputs {
        &self.outputs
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
        if inputs.motion == self.inputs.motion {
            return Ok(());
        }
        // The kinematics alone: the outputs at the new inputs, written in place and checked (on
        // refusal the kept inputs' terms and outputs are written back).
        self.hold_motion(&inputs.motion);
        let xdot = equations!(self).evaluate(&self.x, &self.u, &mut self.outputs);
        if let Err(e) = check_outputs(&self.outputs, self.config.compartments) {
            self.hold();
            self.restore_outputs();
            return Err(e);
        }
        self.inputs = inputs;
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
        self.outputs = equations!(self).fixed_outputs();
        self.hold();
        Ok(())
    }

    /// dx/dt at state `x` with the current inputs.
    pub fn rhs(&self, x: &LoadState) -> LoadState {
        rhs_of(&self.bodies, &self.held, x)
    }

    /// dx/dt at the current time, state and inputs.
    pub fn derivative(&mut self) -> LoadState {
        *self
            .k_first
            .get_or_insert_with(|| rhs_of(&self.bodies, &self.held, &self.x))
    }

    /// The outputs at state `x` (and the current surge states) with the current inputs (not
    /// checked).
    pub fn outputs_at(&self, x: &LoadState) -> LoadOutputs {
        self.evaluate_at(x).0
    }

    /// Computes the terms that the inputs fix for every evaluation ([`Hold`]): wherever the
    /// inputs, the bodies or the configuration change.
    fn hold(&mut self) {
        let motion = self.inputs.motion;
        self.hold_motion(&motion);
    }

    /// [`LiquidLoad::hold`] for the motion `motion` (that of inputs not yet kept).
    fn hold_motion(&mut self, motion: &Motion) {
        let c = &self.config;
        let field = motion.field();
        // One compartment gets a loop that the compiler sees end at one (as in `evaluate`).
        if c.compartments == 1 {
            held_terms::<1, f64>(&mut self.held, &self.bodies, 1, c.load_mode, field);
        } else {
            held_terms::<MAX_COMPARTMENTS, f64>(
                &mut self.held,
                &self.bodies,
                c.compartments,
                c.load_mode,
                field,
            );
        }
    }

    /// The outputs and dx/dt at state `x` with the current inputs, from one evaluation of each
    /// compartment (the wrench's evaluation yields th'' too).
    fn evaluate_at(&self, x: &LoadState) -> (LoadOutputs, LoadState) {
        self.evaluate_with(x, &self.u)
    }

    fn evaluate_with(&self, x: &LoadState, u: &[f64; SURGE_STATES]) -> (LoadOutputs, LoadState) {
        let mut o = self.outputs;
        let xdot = equations!(self).evaluate(x, u, &mut o);
        (o, xdot)
    }

    /// Computes the outputs at the current state and refuses (with the first non-finite one)
    /// when any is not finite: every change goes through here.
    fn refresh(&mut self) -> Result<(), Error> {
        let (o, xdot) = self.evaluate_at(&self.x);
        check_outputs(&o, self.config.compartments)?;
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
            Ok((stats, solver, t, x, k_end)) => {
                match check_outputs(&self.outputs, self.config.compartments) {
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
                }
            }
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
        let outputs = &mut self.outputs;
        // A successful call's last evaluation is its last stage, f(t_end, x_end), which writes
        // the outputs there.
        let mut solver = self.solver;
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
        held_terms::<MAX_COMPARTMENTS, _>(&mut held, &self.bodies, n, self.config.load_mode, field);
        let (w, thdd) =
            wrench_of::<MAX_COMPARTMENTS, _>(&self.bodies, &self.surge, &held, n, &xd, ud);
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

    /// The outputs that depend on the state at state `x` and surge state `u`, written into `o`
    /// (not checked), and dx/dt there, from one evaluation of each compartment (the wrench's
    /// evaluation yields th'' too).
    #[inline(always)]
    fn evaluate(&self, x: &LoadState, u: &[f64; SURGE_STATES], o: &mut LoadOutputs) -> LoadState {
        // One compartment (the single unit's tank) gets loops that the compiler sees end at one.
        if self.config.compartments == 1 {
            self.evaluate_up_to::<1>(x, u, o)
        } else {
            self.evaluate_up_to::<MAX_COMPARTMENTS>(x, u, o)
        }
    }

    /// [`Equations::evaluate`] for at most C compartments.
    #[inline(never)]
    fn evaluate_up_to<const C: usize>(
        &self,
        x: &LoadState,
        u: &[f64; SURGE_STATES],
        o: &mut LoadOutputs,
    ) -> LoadState {
        let n = self.config.compartments.min(C);
        let (w, thdd) = wrench_of::<C, f64>(
            self.bodies,
            self.surge,
            self.held,
            n,
            &x.as_slice().try_into().expect("8 states"),
            u,
        );
        // The outputs the parameters fix are written with them ([`Equations::fixed_outputs`]).
        o.wrench = w;
        o.invalid = None;
        let mut xdot = LoadState::zeros();
        let mut surge_breach = None;
        for k in 0..n {
            o.pendulum_angles[k] = x[2 * k];
            o.pendulum_rates[k] = x[2 * k + 1];
            o.invalid = o.invalid.or_else(|| PENDULUM_ANGLE.check(x[2 * k]));
            let sb = &self.surge[k];
            if self.config.longitudinal_slosh && sb.active() {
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

    /// The outputs that the parameters and fills alone fix (the slosh and surge frequencies), the
    /// others 0: what [`Equations::evaluate`] writes the state's outputs over.
    fn fixed_outputs(&self) -> LoadOutputs {
        let mut o = LoadOutputs::default();
        for k in 0..self.config.compartments {
            o.slosh_frequencies[k] = self.pendulums[k].frequency_hz();
            let sb = &self.surge[k];
            if self.config.longitudinal_slosh && sb.active() {
                o.surge_frequencies[k] = sb.omega / (2.0 * std::f64::consts::PI);
            }
        }
        o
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
/// compartments (at most C) under load mode `mode` ([`CompartmentBodies::held`]); the others' are
/// left as they were (no evaluation reads them).
fn held_terms<const C: usize, T: crate::vehicle::Real>(
    held: &mut Hold<T>,
    bodies: &[CompartmentBodies; MAX_COMPARTMENTS],
    n: usize,
    mode: LoadMode,
    field: Field<T>,
) where
    f64: std::ops::Add<T, Output = T>
        + std::ops::Sub<T, Output = T>
        + std::ops::Mul<T, Output = T>
        + std::ops::Div<T, Output = T>,
{
    held.field = field;
    for k in 0..n.min(C) {
        held.compartments[k] = bodies[k].held(&held.field, mode == LoadMode::Increment);
    }
}

/// dx/dt of the first N / 2 compartments under their held terms: a compartment without a slosh
/// degree of freedom (beyond `compartments`, empty or full: m_p = 0) has derivative 0. The step
/// integrates only the used compartments' states (N = 2 for one compartment, 8 for four).
#[inline(always)]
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
/// state `x` and surge state `u` under the held terms, for the first `n` compartments (at most C).
fn wrench_of<const C: usize, T: crate::vehicle::Real>(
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
    for k in 0..n.min(C) {
        let (thdd_k, wk, ball_y) =
            bodies[k].wrench_held(&held.field, &held.compartments[k], x[2 * k], x[2 * k + 1]);
        thdd[k] = thdd_k;
        w = w.plus(wk);
        if surge[k].active() {
            w = w.plus(surge[k].wrench(ball_y, &u[2 * k * MAX_BAYS..], &held.field));
        }
    }
    (w, thdd)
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
