//! The single unit through the wheel lift (docs/model.md section 11.2; MODEL.md section 11, form
//! (b), the rigid-contact hybrid), with linear or Magic Formula tyres (section 11.1).
//!
//! State [beta, r, phi, phi', theta, theta', psi, psi']: section 5's six and the unit's roll psi
//! about its outer tyre contact (the unit = the unsprung mass, the roll axis and everything on the
//! suspension; the tyres are rigid, as in section 5). While both sides carry load, psi = psi' = 0
//! and the unit moves as section 5 says. When one side's load reaches zero (LTR = +-1) the whole unit
//! pivots about the other side's contact line: psi is a new degree of freedom, exact trigonometry
//! up to the unit lying on its side, the tyre roll moment held at W T / 2 (all the normal load W on
//! the outer tyres). It ends when the lifted side lands again (psi back to 0), a plastic impact of
//! the landing tyres that keeps no bounce; its kinetic energy loss is kept (`impact_energy_loss`).
//!
//! The equations are written plainly, not fused: each body's position in the yaw frame from the
//! ground point under the roll axis, its Jacobian over (phi, theta, psi) and the velocity part of
//! its acceleration; D'Alembert's principle projected on each virtual displacement gives a 5x5 M and
//! f over [beta', r', phi'', theta'', psi''] (rows and columns of the degrees of freedom a phase or
//! mode does not have made identity), solved by LU. Before any lift it is section 5's model
//! written another way (tests/wheel_lift.rs compares it with [`super::Model`]).

use nalgebra::{SMatrix, SVector};

use super::Model;
use crate::integrate::Integrator;
use crate::params::Mode;
use crate::params::{self as limits, ModelConfig, ParamError};
use crate::tyre::{self, MagicFormula, Tyres, TyresPerSide, TRUCK_315_80_R22_5};
use crate::{Error, G};

/// How the tyres meet the road.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Contact {
    /// The ground pulls as well as pushes (section 5): the model stops being physical at the
    /// first wheel lift, where `valid` turns false.
    #[default]
    Bilateral,
    /// A side's normal force is max(0, .): the unit pivots about its outer contact once a side is
    /// unloaded (form (b) of MODEL.md section 11).
    Unilateral,
}

impl Contact {
    pub const ALL: [Contact; 2] = [Contact::Bilateral, Contact::Unilateral];
    /// Interface name: `bilateral`, `unilateral`.
    pub fn name(self) -> &'static str {
        match self {
            Contact::Bilateral => "bilateral",
            Contact::Unilateral => "unilateral",
        }
    }
}

coded_enum!(Contact);

/// The wheel-lift options of MODEL.md section 11 (defaults: section 5's model).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LiftConfig {
    pub contact: Contact,
    pub tyres: Tyres,
    /// lambda_mu of the Magic Formula, in (0, 2] (1 = the data's dry road).
    pub road_friction: f64,
    pub tyres_per_side: TyresPerSide,
}

impl Default for LiftConfig {
    fn default() -> Self {
        Self {
            contact: Contact::Bilateral,
            tyres: Tyres::Linear,
            road_friction: 1.0,
            tyres_per_side: TyresPerSide::default(),
        }
    }
}

impl LiftConfig {
    /// Refuses a friction outside (0, 2] and a tyre count outside 1..4, by name with the limit.
    pub fn validate(&self) -> Result<(), ParamError> {
        tyre::check_road_friction(self.road_friction)?;
        self.tyres_per_side.validate()
    }
}

/// State [beta, r, phi, phi', theta, theta', psi, psi'].
pub type LiftState = SVector<f64, 8>;

/// Indices into [`LiftState`] beyond section 5's (which keep theirs, [`super::idx`]).
pub mod lidx {
    pub const PSI: usize = 6;
    pub const PSI_DOT: usize = 7;
}

/// Which side carries the unit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// Both sides on the ground (psi = psi' = 0).
    Contact,
    /// Pivoting on the right wheels (sign +1: psi >= 0, the roll of positive phi) or on the left
    /// (sign -1: psi <= 0).
    Pivot(i8),
}

impl Phase {
    /// The sign of the loaded side: +1 right, -1 left, 0 both.
    pub fn sign(self) -> f64 {
        match self {
            Phase::Contact => 0.0,
            Phase::Pivot(s) => f64::from(s),
        }
    }
}

/// What drives the unit at an instant: steer input [rad] (vehicle mode), the ground's lateral
/// acceleration [m/s^2] (roll_plane mode) and the road's bank angle [rad] (the tilt table: the
/// right side lower for a positive angle; gravity then has components (g sin, g cos) in the road's
/// frame).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Drive {
    pub steer: f64,
    pub a_y: f64,
    pub tilt: f64,
}

/// One body's kinematics in the yaw frame, from the ground point under the roll axis: position
/// (Y, Z), its derivatives over (phi, theta, psi), velocity, and the velocity-product part of its
/// acceleration.
#[derive(Debug, Clone, Copy)]
struct BodyKin {
    m: f64,
    pos: [f64; 2],
    jac: [[f64; 2]; 3],
    vel: [f64; 2],
    p2: [f64; 2],
}

/// Everything one evaluation gives.
#[derive(Debug, Clone, Copy)]
pub struct LiftEval {
    pub xdot: LiftState,
    /// [beta', r', phi'', theta'', psi''].
    pub acc: [f64; 5],
    /// Normal load on the tyres W and its right-minus-left difference [N].
    pub normal_load: f64,
    pub load_difference: f64,
    /// Lateral acceleration of the ground point V (beta' + r) (or the input a_y) [m/s^2].
    pub a_y: f64,
    /// Axle lateral forces (front, rear) [N] and slip angles [rad].
    pub axle_force: [f64; 2],
    pub slip: [f64; 2],
    /// Whether each axle is past its peak slip (Magic Formula only).
    pub sliding: [bool; 2],
    /// The centre of gravity of the whole unit (Y, Z) [m].
    pub cg: [f64; 2],
}

impl LiftEval {
    /// The load-transfer ratio (F_zR - F_zL) / W, unclipped: +-1 exactly while pivoting, past
    /// +-1 only with bilateral contact.
    pub fn ltr(&self) -> f64 {
        self.load_difference / self.normal_load
    }
}

/// The outputs of the wheel-lift model at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LiftOutputs {
    pub time: f64,
    pub roll_angle: f64,
    pub roll_rate: f64,
    /// The unit's roll about its outer contact psi [rad] (0 in contact).
    pub unit_roll: f64,
    pub pendulum_angle: f64,
    pub yaw_rate: f64,
    pub sideslip: f64,
    pub lateral_acceleration: f64,
    /// Unclipped.
    pub load_transfer_ratio: f64,
    /// Height of the lifted side's tyre contact above the road, per axle [m] (0 in contact; the
    /// single unit lifts both axles together: T sin |psi|).
    pub lift_height: [f64; 2],
    pub rolled_over: bool,
    /// An axle at its friction limit (past its peak slip; Magic Formula only).
    pub sliding: bool,
    pub axle_force: [f64; 2],
    pub normal_load: f64,
    pub valid: bool,
    /// Why `valid` is false.
    pub invalid: Option<&'static str>,
}

/// One column of the wheel-lift model's outputs (the CSV of `tanker simulate --contact
/// unilateral` and every face that shows them): name, unit, description and accessor.
pub struct LiftOutputSpec {
    pub name: &'static str,
    pub unit: &'static str,
    pub description: &'static str,
    pub value: fn(&LiftOutputs) -> f64,
}

/// A flag as 0 or 1.
fn flag(b: bool) -> f64 {
    f64::from(u8::from(b))
}

/// The wheel-lift model's outputs, in order.
pub const LIFT_OUTPUTS: [LiftOutputSpec; 17] = [
    LiftOutputSpec {
        name: "roll_angle",
        unit: "rad",
        description: "suspension roll phi of the sprung body relative to the axles",
        value: |o| o.roll_angle,
    },
    LiftOutputSpec {
        name: "roll_rate",
        unit: "rad/s",
        description: "phi'",
        value: |o| o.roll_rate,
    },
    LiftOutputSpec {
        name: "unit_roll",
        unit: "rad",
        description: "roll psi of the whole unit about its outer tyre contact (0 in contact)",
        value: |o| o.unit_roll,
    },
    LiftOutputSpec {
        name: "total_roll",
        unit: "rad",
        description: "phi + psi: the sprung body's roll against the road",
        value: |o| o.roll_angle + o.unit_roll,
    },
    LiftOutputSpec {
        name: "pendulum_angle",
        unit: "rad",
        description: "trammel-pendulum angle theta",
        value: |o| o.pendulum_angle,
    },
    LiftOutputSpec {
        name: "yaw_rate",
        unit: "rad/s",
        description: "r",
        value: |o| o.yaw_rate,
    },
    LiftOutputSpec {
        name: "sideslip",
        unit: "rad",
        description: "beta",
        value: |o| o.sideslip,
    },
    LiftOutputSpec {
        name: "lateral_acceleration",
        unit: "m/s^2",
        description: "V (beta' + r) of the ground point under the roll axis (or the input a_y)",
        value: |o| o.lateral_acceleration,
    },
    LiftOutputSpec {
        name: "load_transfer_ratio",
        unit: "1",
        description: "(F_zR - F_zL) / sum F_z, unclipped (+-1 while pivoting)",
        value: |o| o.load_transfer_ratio,
    },
    LiftOutputSpec {
        name: "lift_height_1",
        unit: "m",
        description: "height of axle 1's lifted tyres above the road (0 in contact)",
        value: |o| o.lift_height[0],
    },
    LiftOutputSpec {
        name: "lift_height_2",
        unit: "m",
        description: "height of axle 2's lifted tyres above the road (0 in contact)",
        value: |o| o.lift_height[1],
    },
    LiftOutputSpec {
        name: "rolled_over",
        unit: "1",
        description: "1 once the unit's centre of gravity has passed its outer contact line",
        value: |o| flag(o.rolled_over),
    },
    LiftOutputSpec {
        name: "sliding",
        unit: "1",
        description: "1 while an axle is at its friction limit (Magic Formula tyres)",
        value: |o| flag(o.sliding),
    },
    LiftOutputSpec {
        name: "axle_force_1",
        unit: "N",
        description: "lateral tyre force of axle 1",
        value: |o| o.axle_force[0],
    },
    LiftOutputSpec {
        name: "axle_force_2",
        unit: "N",
        description: "lateral tyre force of axle 2",
        value: |o| o.axle_force[1],
    },
    LiftOutputSpec {
        name: "normal_load",
        unit: "N",
        description: "sum of the tyres' normal loads W",
        value: |o| o.normal_load,
    },
    LiftOutputSpec {
        name: "valid",
        unit: "1",
        description: "1 inside the model's validity (a lift with unilateral contact keeps it)",
        value: |o| flag(o.valid),
    },
];

/// The single unit with the wheel-lift options: a [`Model`] for its configuration and bodies, and
/// the eight states of this module.
#[derive(Debug, Clone)]
pub struct LiftModel {
    model: Model,
    lift: LiftConfig,
    tyre: MagicFormula,
    x: LiftState,
    phase: Phase,
    time: f64,
    drive: Drive,
    solver: Integrator,
    rolled_over: bool,
    lifts: u32,
    landings: u32,
    impact_energy_loss: f64,
    eval: LiftEval,
}

/// What [`LiftModel::snapshot`] keeps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LiftSnapshot {
    pub time: f64,
    pub x: [f64; 8],
    pub phase: Phase,
    pub drive: Drive,
    /// The integrator's proposed next step [s] (0: choose one).
    pub h_next: f64,
    pub rolled_over: bool,
    pub lifts: u32,
    pub landings: u32,
    pub impact_energy_loss: f64,
}

/// Largest |psi| the model integrates to [rad]: the unit on its side.
const PSI_MAX: f64 = std::f64::consts::FRAC_PI_2;

impl LiftModel {
    /// The unit at rest on level ground (fill `fill`, volume fraction), in contact. Refuses the
    /// `tank` mode (no roll) and bad wheel-lift parameters by name.
    pub fn new(config: ModelConfig, lift: LiftConfig, fill: f64) -> Result<Self, Error> {
        lift.validate()?;
        if config.mode == Mode::Tank {
            return Err(ParamError::new(
                "mode",
                f64::from(config.mode.code()),
                "the wheel-lift model needs mode vehicle or roll_plane (tank does not roll)",
            )
            .into());
        }
        let model = Model::with_inputs(
            config,
            super::Inputs {
                fill,
                ..super::Inputs::default()
            },
        )?;
        let s = &config.solver;
        let solver = Integrator::new(s.method, s.tolerance, s.tolerance * 1e-2, s.max_step);
        let mut m = Self {
            model,
            lift,
            tyre: TRUCK_315_80_R22_5,
            x: LiftState::zeros(),
            phase: Phase::Contact,
            time: 0.0,
            drive: Drive::default(),
            solver,
            rolled_over: false,
            lifts: 0,
            landings: 0,
            impact_energy_loss: 0.0,
            eval: Self::empty_eval(),
        };
        m.eval = m.evaluate(&m.x, m.phase, &m.drive);
        Ok(m)
    }

    fn empty_eval() -> LiftEval {
        LiftEval {
            xdot: LiftState::zeros(),
            acc: [0.0; 5],
            normal_load: 1.0,
            load_difference: 0.0,
            a_y: 0.0,
            axle_force: [0.0; 2],
            slip: [0.0; 2],
            sliding: [false; 2],
            cg: [0.0; 2],
        }
    }

    pub fn model(&self) -> &Model {
        &self.model
    }
    pub fn lift_config(&self) -> &LiftConfig {
        &self.lift
    }
    pub fn state(&self) -> &LiftState {
        &self.x
    }
    pub fn phase(&self) -> Phase {
        self.phase
    }
    pub fn time(&self) -> f64 {
        self.time
    }
    pub fn drive(&self) -> Drive {
        self.drive
    }
    /// Number of lifts and landings so far, and the kinetic energy the landings' impacts took [J].
    pub fn lifts(&self) -> u32 {
        self.lifts
    }
    pub fn landings(&self) -> u32 {
        self.landings
    }
    pub fn impact_energy_loss(&self) -> f64 {
        self.impact_energy_loss
    }
    /// The evaluation at the current time and state.
    pub fn evaluation(&self) -> &LiftEval {
        &self.eval
    }

    /// Sets time, state, phase and drive (initial conditions); the states the phase or mode does
    /// not have are zeroed. Refuses non-finite values.
    pub fn set_state(
        &mut self,
        time: f64,
        x: [f64; 8],
        phase: Phase,
        drive: Drive,
    ) -> Result<(), Error> {
        crate::params::check_finite("time", time)?;
        for (i, v) in x.iter().enumerate() {
            crate::params::check_finite("state", *v)
                .map_err(|_| ParamError::new(&format!("state[{i}]"), *v, "must be finite"))?;
        }
        if let Phase::Pivot(side) = phase {
            if side != 1 && side != -1 {
                return Err(ParamError::new(
                    "phase",
                    f64::from(side),
                    "a pivot is on side 1 (right) or -1 (left)",
                )
                .into());
            }
        }
        for (name, v) in [
            ("steer", drive.steer),
            ("a_y", drive.a_y),
            ("tilt", drive.tilt),
        ] {
            crate::params::check_finite(name, v)?;
        }
        let before = self.clone();
        self.time = time;
        self.x = LiftState::from(x);
        self.phase = phase;
        self.drive = drive;
        self.restrict();
        self.solver.restart();
        self.eval = self.evaluate(&self.x, self.phase, &self.drive);
        self.check_outputs().inspect_err(|_| *self = before)
    }

    /// Sets the drive (what an FMU's or C host's input change is) at the current time and state,
    /// keeping the integrator's step-size history; refuses non-finite values.
    pub fn set_drive(&mut self, drive: Drive) -> Result<(), Error> {
        for (name, v) in [
            ("steer", drive.steer),
            ("a_y", drive.a_y),
            ("tilt", drive.tilt),
        ] {
            crate::params::check_finite(name, v)?;
        }
        if drive != self.drive {
            let (kept, eval) = (self.drive, self.eval);
            self.drive = drive;
            self.eval = self.evaluate(&self.x, self.phase, &self.drive);
            if let Err(e) = self.check_outputs() {
                (self.drive, self.eval) = (kept, eval);
                return Err(e);
            }
        }
        Ok(())
    }

    /// The fill (volume fraction) of the tank, and changes it at the current time and state
    /// (the liquid's bodies of section 5 at the new fill, as [`super::Model::set_inputs`] does).
    pub fn fill(&self) -> f64 {
        self.model.inputs().fill
    }
    pub fn set_fill(&mut self, fill: f64) -> Result<(), Error> {
        if fill.to_bits() == self.fill().to_bits() {
            return Ok(());
        }
        let inputs = super::Inputs {
            fill,
            ..self.model.inputs()
        };
        let before = self.clone();
        self.model.set_inputs(inputs)?;
        self.restrict();
        self.eval = self.evaluate(&self.x, self.phase, &self.drive);
        self.check_outputs().inspect_err(|_| *self = before)
    }

    /// Everything that continues a run bit for bit (an FMU state): time, state, phase, drive,
    /// the integrator's proposed step and the event record.
    pub fn snapshot(&self) -> LiftSnapshot {
        LiftSnapshot {
            time: self.time,
            x: self.x.into(),
            phase: self.phase,
            drive: self.drive,
            h_next: self.solver.h_next,
            rolled_over: self.rolled_over,
            lifts: self.lifts,
            landings: self.landings,
            impact_energy_loss: self.impact_energy_loss,
        }
    }

    /// Restores a [`LiftModel::snapshot`] (of a model of the same configuration and fill): the
    /// run then continues bit for bit. Refuses non-finite values and a negative step; on error
    /// nothing changes.
    pub fn restore(&mut self, s: &LiftSnapshot) -> Result<(), Error> {
        if !(s.h_next.is_finite() && s.h_next >= 0.0) {
            return Err(
                ParamError::new("solver.h_next", s.h_next, "must be finite and >= 0").into(),
            );
        }
        crate::params::check_finite("impact_energy_loss", s.impact_energy_loss)?;
        let before = self.clone();
        self.set_state(s.time, s.x, s.phase, s.drive)
            .inspect_err(|_| *self = before)?;
        self.solver.h_next = s.h_next;
        self.rolled_over = s.rolled_over;
        self.lifts = s.lifts;
        self.landings = s.landings;
        self.impact_energy_loss = s.impact_energy_loss;
        Ok(())
    }

    /// The liquid's force on the tank (F_Y, F_Z) [N] in the yaw frame and its roll moment about
    /// the tank's lowest point [N m] (positive as phi) at the current state: section 5's outputs
    /// `slosh_force`, `slosh_force_vertical` and `slosh_moment` (docs/model.md 5), here of the
    /// fixed and sloshing masses f, p with this model's accelerations: F_i = -m_i (a_i + g), g the
    /// gravity in the road's frame (0, G) (or (G sin, G cos) on a tilt table), the moment about
    /// the sprung body's reference point (its CG, at the tank bottom).
    pub fn liquid_wrench(&self) -> [f64; 3] {
        let bodies = self.bodies(&self.x, self.phase.sign());
        let bottom = bodies[0].pos;
        let (mut fy, mut fz, mut mom) = (0.0, 0.0, 0.0);
        for b in &bodies[1..3] {
            let [a_y, a_z] = self.specific_force(b, &self.x, &self.eval.acc, &self.drive);
            let (fyi, fzi) = (-b.m * a_y, -b.m * a_z);
            fy += fyi;
            fz += fzi;
            mom += (b.pos[0] - bottom[0]) * fzi - (b.pos[1] - bottom[1]) * fyi;
        }
        [fy, fz, mom]
    }

    /// Zeroes the states the phase and mode do not have.
    fn restrict(&mut self) {
        let mut x = self.x;
        self.restrict_state(&mut x, self.phase);
        self.x = x;
    }

    /// Zeroes in `x` the states the mode and `phase` do not have (what setting them does): a
    /// host's states before [`LiftModel::evaluate`].
    pub fn restrict_state(&self, x: &mut LiftState, phase: Phase) {
        if self.model.config().mode != Mode::Vehicle {
            x[0] = 0.0;
            x[1] = 0.0;
        }
        if !self.model.pendulum().has_slosh() {
            x[4] = 0.0;
            x[5] = 0.0;
        }
        if phase == Phase::Contact {
            x[lidx::PSI] = 0.0;
            x[lidx::PSI_DOT] = 0.0;
        }
    }

    /// The kinematics of the bodies s, f, p (sprung: they roll by phi + psi) and u (unsprung: by
    /// psi only) at `x` pivoting on side `sigma` (its value is immaterial in contact, psi = 0).
    fn bodies(&self, x: &LiftState, sigma: f64) -> [BodyKin; 4] {
        let bd = &self.model.eq.bodies;
        let tr = &self.model.config().truck;
        let (phi, phid, th, thd) = (x[2], x[3], x[4], x[5]);
        let (psi, psid) = (x[lidx::PSI], x[lidx::PSI_DOT]);
        let rot = |a: f64, v: [f64; 2]| {
            let (s, c) = a.sin_cos();
            [v[0] * c - v[1] * s, v[0] * s + v[1] * c]
        };
        let jv = |v: [f64; 2]| [-v[1], v[0]];
        let half = 0.5 * tr.track_width;
        let pivot = [-sigma * half, 0.0];
        let (alpha, alphad) = (psi + phi, psid + phid);
        // The roll axis (or the unsprung CG) from the pivot, rotated by psi.
        let arm = |h: f64| {
            let d = [sigma * half, h];
            let rd = rot(psi, d);
            let jd = rot(psi, jv(d));
            (rd, jd)
        };
        let (rd, jd) = arm(tr.roll_axis_height);
        let sprung = |m: f64, p: [f64; 2], pt: [f64; 2], ptt: [f64; 2]| {
            let rp = rot(alpha, p);
            let jp = rot(alpha, jv(p));
            let rpt = rot(alpha, pt);
            let inner = [
                -p[0] * alphad * alphad + 2.0 * jv(pt)[0] * alphad * thd + ptt[0] * thd * thd,
                -p[1] * alphad * alphad + 2.0 * jv(pt)[1] * alphad * thd + ptt[1] * thd * thd,
            ];
            let ri = rot(alpha, inner);
            let jac = [jp, rpt, [jd[0] + jp[0], jd[1] + jp[1]]];
            BodyKin {
                m,
                pos: [pivot[0] + rd[0] + rp[0], pivot[1] + rd[1] + rp[1]],
                jac,
                vel: std::array::from_fn(|k| jac[0][k] * phid + jac[1][k] * thd + jac[2][k] * psid),
                p2: std::array::from_fn(|k| -rd[k] * psid * psid + ri[k]),
            }
        };
        let (st, ct) = th.sin_cos();
        let (ru, ju) = arm(tr.unsprung_cg_height);
        [
            sprung(bd.m_s, [0.0, bd.h_s], [0.0; 2], [0.0; 2]),
            sprung(bd.m_f, [0.0, bd.h1], [0.0; 2], [0.0; 2]),
            sprung(
                bd.m_p,
                [bd.a_p * st, bd.bc - bd.b_p * ct],
                [bd.a_p * ct, bd.b_p * st],
                [-bd.a_p * st, bd.b_p * ct],
            ),
            BodyKin {
                m: tr.unsprung_mass,
                pos: [pivot[0] + ru[0], pivot[1] + ru[1]],
                jac: [[0.0; 2], [0.0; 2], ju],
                vel: [ju[0] * psid, ju[1] * psid],
                p2: [-ru[0] * psid * psid, -ru[1] * psid * psid],
            },
        ]
    }

    /// The 5x5 system M u = f0 + b_f F_f + b_r F_r over u = [beta', r', phi'', theta'', psi''] at
    /// `x` in `phase` with the drive `d`, and the bodies; F_f, F_r are the axle forces.
    fn system(
        &self,
        x: &LiftState,
        phase: Phase,
        d: &Drive,
    ) -> (SMatrix<f64, 5, 5>, SVector<f64, 5>, [BodyKin; 4]) {
        let cfg = self.model.config();
        let bd = &self.model.eq.bodies;
        let tr = &cfg.truck;
        let vehicle = cfg.mode == Mode::Vehicle;
        let v = if vehicle { cfg.speed } else { 0.0 };
        let (beta, r, phi, phid, thd) = (x[0], x[1], x[2], x[3], x[5]);
        let base = if vehicle { v * r } else { d.a_y };
        let (gy, gz) = (G * d.tilt.sin(), G * d.tilt.cos());
        let bodies = self.bodies(x, phase.sign());
        let mut m = SMatrix::<f64, 5, 5>::zeros();
        let mut f = SVector::<f64, 5>::zeros();
        for b in &bodies {
            let y = b.pos[0];
            // a_Y = A_Y u + a_Y0, a_Z = A_Z u + a_Z0, a_X = A_X u + a_X0.
            let a_y_row = [v, 0.0, b.jac[0][0], b.jac[1][0], b.jac[2][0]];
            let a_z_row = [0.0, 0.0, b.jac[0][1], b.jac[1][1], b.jac[2][1]];
            let a_x_row = [0.0, -y, 0.0, 0.0, 0.0];
            let a_y0 = base + b.p2[0] - r * r * y + gy;
            let a_z0 = b.p2[1] + gz;
            let a_x0 = -2.0 * r * b.vel[0] - r * v * beta;
            // Virtual displacements (dY, dZ, dX) of the lateral, yaw, phi, theta and psi
            // coordinates.
            let virt = [
                [1.0, 0.0, 0.0],
                [0.0, 0.0, -y],
                [b.jac[0][0], b.jac[0][1], 0.0],
                [b.jac[1][0], b.jac[1][1], 0.0],
                [b.jac[2][0], b.jac[2][1], 0.0],
            ];
            for j in 0..5 {
                let [dy, dz, dx] = virt[j];
                for k in 0..5 {
                    m[(j, k)] += b.m * (dy * a_y_row[k] + dz * a_z_row[k] + dx * a_x_row[k]);
                }
                f[j] -= b.m * (dy * a_y0 + dz * a_z0 + dx * a_x0);
            }
        }
        // The sprung body's own roll inertia (angular velocity phi' + psi') and yaw inertia.
        let (ix, ixz) = (tr.roll_inertia, tr.roll_yaw_inertia);
        for j in [2, 4] {
            m[(j, 2)] += ix;
            m[(j, 4)] += ix;
            m[(j, 1)] -= ixz;
        }
        m[(1, 1)] += bd.iz;
        m[(1, 2)] -= ixz;
        m[(1, 4)] -= ixz;
        // Suspension and slosh damping.
        f[2] += -tr.roll_stiffness * phi - tr.roll_damping * phid;
        f[3] += -bd.c_th * thd;
        let active = [
            vehicle,
            vehicle,
            true,
            self.model.pendulum().has_slosh(),
            phase != Phase::Contact,
        ];
        for i in 0..5 {
            if !active[i] {
                for j in 0..5 {
                    m[(i, j)] = 0.0;
                    m[(j, i)] = 0.0;
                }
                m[(i, i)] = 1.0;
                f[i] = 0.0;
            }
        }
        (m, f, bodies)
    }

    /// A body's acceleration less gravity (a_Y - g_Y, a_Z - g_Z) in the yaw frame [m/s^2] for the
    /// accelerations `u` = [beta', r', phi'', theta'', psi''] (gravity (0, -G) on level ground,
    /// tilted with the road on a tilt table): what its mass times it is on the tyres.
    fn specific_force(&self, b: &BodyKin, x: &LiftState, u: &[f64], d: &Drive) -> [f64; 2] {
        let cfg = self.model.config();
        let vehicle = cfg.mode == Mode::Vehicle;
        let v = if vehicle { cfg.speed } else { 0.0 };
        let r = x[1];
        let base = if vehicle { v * r } else { d.a_y };
        let (gy, gz) = (G * d.tilt.sin(), G * d.tilt.cos());
        let a_y = v * u[0]
            + base
            + b.jac[0][0] * u[2]
            + b.jac[1][0] * u[3]
            + b.jac[2][0] * u[4]
            + b.p2[0]
            - r * r * b.pos[0];
        let a_z = b.jac[0][1] * u[2] + b.jac[1][1] * u[3] + b.jac[2][1] * u[4] + b.p2[1];
        [a_y + gy, a_z + gz]
    }

    /// The normal load W and the right-minus-left difference of the tyre loads (the roll moment
    /// balance of the whole unit about the ground point) for accelerations `u`.
    fn loads(
        &self,
        bodies: &[BodyKin; 4],
        x: &LiftState,
        u: &SVector<f64, 5>,
        d: &Drive,
    ) -> (f64, f64) {
        let tr = &self.model.config().truck;
        let (mut w, mut mom) = (0.0, 0.0);
        for b in bodies {
            let [a_y, a_z] = self.specific_force(b, x, u.as_slice(), d);
            w += b.m * a_z;
            mom += b.m * (b.pos[1] * a_y - b.pos[0] * a_z);
        }
        mom -= tr.roll_inertia * (u[2] + u[4]) - tr.roll_yaw_inertia * u[1];
        (w, 2.0 / tr.track_width * mom)
    }

    /// The axle forces (front, rear) [N] at slip angles `slip` with the normal load `w` and
    /// right-minus-left difference `dw`: linear C alpha per axle, or the Magic Formula per tyre at
    /// each side's share of its axle's static part of W.
    fn axle_forces(&self, slip: [f64; 2], w: f64, dw: f64) -> [f64; 2] {
        let tr = &self.model.config().truck;
        match self.lift.tyres {
            Tyres::Linear => [
                tr.front_cornering_stiffness * slip[0],
                tr.rear_cornering_stiffness * slip[1],
            ],
            Tyres::MagicFormula => {
                let (share, n) = self.axle_shares();
                let (right, left) = (0.5 * (w + dw), 0.5 * (w - dw));
                std::array::from_fn(|a| {
                    let nf = f64::from(n[a]);
                    self.tyre.axle_force(
                        slip[a],
                        [share[a] * right / nf, share[a] * left / nf],
                        nf,
                        self.lift.road_friction,
                    )
                })
            }
        }
    }

    /// Each axle's static share of the normal load (front l_r / L, rear l_f / L) and its tyres
    /// per side.
    fn axle_shares(&self) -> ([f64; 2], [u32; 2]) {
        let tr = &self.model.config().truck;
        let l = tr.front_axle_distance + tr.rear_axle_distance;
        (
            [tr.rear_axle_distance / l, tr.front_axle_distance / l],
            [
                self.lift.tyres_per_side.front,
                self.lift.tyres_per_side.rear,
            ],
        )
    }

    /// The evaluation at `x` in `phase` with the drive `d`: the system solved with the axle forces
    /// and tyre loads that agree (linear tyres: no dependence; Magic Formula: Newton's method on
    /// the two axle forces, to 1e-9 N).
    pub fn evaluate(&self, x: &LiftState, phase: Phase, d: &Drive) -> LiftEval {
        let cfg = self.model.config();
        let tr = &cfg.truck;
        let vehicle = cfg.mode == Mode::Vehicle;
        let (m, f0, bodies) = self.system(x, phase, d);
        let lu = m.lu();
        let solve =
            |rhs: &SVector<f64, 5>| lu.solve(rhs).unwrap_or_else(|| SVector::repeat(f64::NAN));
        let (slip, u0, uf, ur) = if vehicle {
            let (beta, r, v) = (x[0], x[1], cfg.speed);
            let delta = d.steer / cfg.steering_ratio;
            let slip = [
                delta - beta - tr.front_axle_distance * r / v,
                -beta + tr.rear_axle_distance * r / v,
            ];
            let bf = SVector::<f64, 5>::from([1.0, tr.front_axle_distance, 0.0, 0.0, 0.0]);
            let br = SVector::<f64, 5>::from([1.0, -tr.rear_axle_distance, 0.0, 0.0, 0.0]);
            (slip, solve(&f0), solve(&bf), solve(&br))
        } else {
            let z = SVector::<f64, 5>::zeros();
            ([0.0; 2], solve(&f0), z, z)
        };
        let u_of = |fa: [f64; 2]| u0 + uf * fa[0] + ur * fa[1];
        let forces_at = |fa: [f64; 2]| {
            let u = u_of(fa);
            let (w, dw) = self.loads(&bodies, x, &u, d);
            self.axle_forces(slip, w, dw)
        };
        let forces = if !vehicle {
            [0.0; 2]
        } else if self.lift.tyres == Tyres::Linear {
            self.axle_forces(slip, 0.0, 0.0)
        } else {
            // Newton's method on g(F) = F - H(F), H the axle forces at the loads F gives, with
            // a forward-difference Jacobian.
            let mut fa = forces_at([0.0; 2]);
            let scale = (cfg.truck.sprung_mass + cfg.truck.unsprung_mass) * G;
            for _ in 0..30 {
                let h0 = forces_at(fa);
                let g = [fa[0] - h0[0], fa[1] - h0[1]];
                if g[0].abs().max(g[1].abs()) <= 1e-12 * scale {
                    break;
                }
                let eps = 1e-7 * scale;
                let mut jac = [[0.0; 2]; 2];
                for k in 0..2 {
                    let mut fk = fa;
                    fk[k] += eps;
                    let hk = forces_at(fk);
                    for i in 0..2 {
                        let gi = fk[i] - hk[i];
                        jac[i][k] = (gi - g[i]) / eps;
                    }
                }
                let det = jac[0][0] * jac[1][1] - jac[0][1] * jac[1][0];
                let step = [
                    (jac[1][1] * g[0] - jac[0][1] * g[1]) / det,
                    (jac[0][0] * g[1] - jac[1][0] * g[0]) / det,
                ];
                fa = [fa[0] - step[0], fa[1] - step[1]];
            }
            fa
        };
        let u = u_of(forces);
        let (w, dw) = self.loads(&bodies, x, &u, d);
        let sliding = if self.lift.tyres == Tyres::MagicFormula && vehicle {
            let (share, n) = self.axle_shares();
            let most = 0.5 * (w + dw.abs());
            std::array::from_fn(|a| {
                let fz = share[a] * most / f64::from(n[a]);
                self.tyre.past_peak(slip[a], fz, self.lift.road_friction)
            })
        } else {
            [false; 2]
        };
        let mass: f64 = bodies.iter().map(|b| b.m).sum();
        let cg = [
            bodies.iter().map(|b| b.m * b.pos[0]).sum::<f64>() / mass,
            bodies.iter().map(|b| b.m * b.pos[1]).sum::<f64>() / mass,
        ];
        let v = if vehicle { cfg.speed } else { 0.0 };
        LiftEval {
            xdot: LiftState::from([u[0], u[1], x[3], u[2], x[5], u[3], x[7], u[4]]),
            acc: [u[0], u[1], u[2], u[3], u[4]],
            normal_load: w,
            load_difference: dw,
            a_y: if vehicle { v * (u[0] + x[1]) } else { d.a_y },
            axle_force: forces,
            slip,
            sliding,
            cg,
        }
    }

    /// Whether the event of `phase` has happened at an evaluation: a side's load has reached zero
    /// (contact, unilateral: |LTR| >= 1) or the lifted side has come down through the road (pivot:
    /// psi past 0 towards the other side).
    fn crossed(&self, phase: Phase, x: &LiftState, e: &LiftEval) -> bool {
        match phase {
            Phase::Contact => self.lift.contact == Contact::Unilateral && e.ltr().abs() >= 1.0,
            Phase::Pivot(s) => f64::from(s) * x[lidx::PSI] < 0.0,
        }
    }

    /// Integrates from the current time and state to `t_end` in the current phase (no event
    /// handling), with the drive `drive(t)`.
    fn integrate_to(
        &self,
        t_end: f64,
        drive: &impl Fn(f64) -> Drive,
    ) -> Result<(f64, LiftState, Integrator), Error> {
        let mut solver = self.solver;
        let (mut t, mut x) = (self.time, self.x);
        let phase = self.phase;
        let rhs = |ts: f64, xs: &LiftState| self.evaluate(xs, phase, &drive(ts)).xdot;
        solver.advance(rhs, &mut t, &mut x, t_end, &mut None)?;
        Ok((t, x, solver))
    }

    /// Advances by `dt` [s] with the drive held.
    pub fn step(&mut self, dt: f64) -> Result<(), Error> {
        let d = self.drive;
        self.step_driven(dt, move |_| d)
    }

    /// Advances by `dt` [s] with the drive a function of the absolute time, locating each lift and
    /// landing (bisection of the step to 1e-9 s) and switching the phase there; a landing's impact
    /// is applied then. Stops with an error at |psi| = pi/2 (the unit on its side). On error the
    /// state is unchanged.
    pub fn step_driven(&mut self, dt: f64, drive: impl Fn(f64) -> Drive) -> Result<(), Error> {
        crate::params::check_positive("step size", dt)?;
        let before = self.clone();
        self.advance(self.time + dt, &drive)
            .and_then(|()| self.check_outputs())
            .inspect_err(|_| *self = before)
    }

    /// The finite-output rule (docs/model.md appendix, "the finite-output invariant"): refuses,
    /// naming the first, outputs that are not finite at the current state; every change of state
    /// goes through here (a step, `set_state`, `restore`).
    fn check_outputs(&self) -> Result<(), Error> {
        let o = self.outputs();
        let named = [
            ("roll_angle", o.roll_angle),
            ("roll_rate", o.roll_rate),
            ("unit_roll", o.unit_roll),
            ("pendulum_angle", o.pendulum_angle),
            ("yaw_rate", o.yaw_rate),
            ("sideslip", o.sideslip),
            ("lateral_acceleration", o.lateral_acceleration),
            ("load_transfer_ratio", o.load_transfer_ratio),
            ("lift_height_1", o.lift_height[0]),
            ("lift_height_2", o.lift_height[1]),
            ("axle_force_front", o.axle_force[0]),
            ("axle_force_rear", o.axle_force[1]),
            ("normal_load", o.normal_load),
        ];
        // Then section 5's outputs as this model gives them (the slosh forces and moment among
        // them).
        match named
            .into_iter()
            .find(|(_, v)| !v.is_finite())
            .or_else(|| self.unit_outputs().first_non_finite())
        {
            Some((output, value)) => Err(Error::NonFiniteOutput { output, value }),
            None => Ok(()),
        }
    }

    fn advance(&mut self, t_end: f64, drive: &impl Fn(f64) -> Drive) -> Result<(), Error> {
        let mut guard = 0;
        while self.time < t_end {
            guard += 1;
            if guard > 1000 {
                return Err(ParamError::new(
                    "step size",
                    t_end - self.time,
                    "too many lifts and landings in one step",
                )
                .into());
            }
            // A transition due at the current state (a landing with the side still unloaded).
            if self.crossed(self.phase, &self.x, &self.eval) {
                self.transition();
                continue;
            }
            let (t1, x1, s1) = self.integrate_to(t_end, drive)?;
            let e1 = self.evaluate(&x1, self.phase, &drive(t1));
            if !self.crossed(self.phase, &x1, &e1) {
                self.accept(t1, x1, s1, drive(t1), e1);
                break;
            }
            // Bisection on the end time: lo never crosses, hi does.
            let (mut lo, mut hi) = (self.time, t1);
            let mut found = (t1, x1, s1, e1);
            while hi - lo > 1e-9 {
                let mid = 0.5 * (lo + hi);
                let (tm, xm, sm) = self.integrate_to(mid, drive)?;
                let em = self.evaluate(&xm, self.phase, &drive(tm));
                if self.crossed(self.phase, &xm, &em) {
                    hi = mid;
                    found = (tm, xm, sm, em);
                } else {
                    lo = mid;
                }
            }
            let (tf, xf, sf, ef) = found;
            self.accept(tf, xf, sf, drive(tf), ef);
            self.transition();
        }
        if self.x[lidx::PSI].abs() >= PSI_MAX {
            return Err(ParamError::new(
                "unit_roll",
                self.x[lidx::PSI],
                "the unit lies on its side (|psi| = pi/2): the model ends there",
            )
            .into());
        }
        Ok(())
    }

    fn accept(&mut self, t: f64, x: LiftState, solver: Integrator, drive: Drive, e: LiftEval) {
        (self.time, self.x, self.solver, self.drive, self.eval) = (t, x, solver, drive, e);
        let sigma = self.phase.sign();
        if sigma != 0.0 && -sigma * self.eval.cg[0] >= 0.5 * self.model.config().truck.track_width {
            self.rolled_over = true;
        }
    }

    /// The phase change at the current state: a lift (contact to pivot on the loaded side, psi
    /// and psi' 0) or a landing (pivot to contact: psi to 0 and the plastic impact).
    fn transition(&mut self) {
        match self.phase {
            Phase::Contact => {
                self.phase = Phase::Pivot(if self.eval.ltr() > 0.0 { 1 } else { -1 });
                self.lifts += 1;
            }
            Phase::Pivot(_) => {
                self.impact();
                self.phase = Phase::Contact;
                self.landings += 1;
            }
        }
        self.restrict();
        self.eval = self.evaluate(&self.x, self.phase, &self.drive);
    }

    /// The landing impact: the landing tyres' vertical impulse (a generalised impulse in the psi
    /// row only, as their height is a function of psi alone) stops psi' and changes the other
    /// rates by M^-1 e_psi Lambda; the kinetic energy lost is psi'^2 / (2 (M^-1)_psi,psi).
    fn impact(&mut self) {
        let (m, _, _) = self.system(&self.x, self.phase, &self.drive);
        let e_psi = SVector::<f64, 5>::from([0.0, 0.0, 0.0, 0.0, 1.0]);
        let Some(z) = m.lu().solve(&e_psi) else {
            return;
        };
        let psid = self.x[lidx::PSI_DOT];
        let lambda = -psid / z[4];
        for (i, k) in [(0, 0), (1, 1), (3, 2), (5, 3)] {
            self.x[i] += z[k] * lambda;
        }
        self.x[lidx::PSI] = 0.0;
        self.x[lidx::PSI_DOT] = 0.0;
        self.impact_energy_loss += 0.5 * psid * psid / z[4];
    }

    /// The outputs at the current time and state.
    pub fn outputs(&self) -> LiftOutputs {
        let e = &self.eval;
        let x = &self.x;
        let tr = &self.model.config().truck;
        let psi = x[lidx::PSI];
        let lift = tr.track_width * psi.abs().sin();
        let ltr = e.ltr();
        let invalid = self.invalid(ltr);
        LiftOutputs {
            time: self.time,
            roll_angle: x[2],
            roll_rate: x[3],
            unit_roll: psi,
            pendulum_angle: x[4],
            yaw_rate: x[1],
            sideslip: x[0],
            lateral_acceleration: e.a_y,
            load_transfer_ratio: ltr,
            lift_height: [lift; 2],
            rolled_over: self.rolled_over,
            sliding: e.sliding[0] || e.sliding[1],
            axle_force: e.axle_force,
            normal_load: e.normal_load,
            valid: invalid.is_none(),
            invalid,
        }
    }

    /// Section 5's outputs ([`super::Outputs`], docs/model.md 5) as this model gives them at the
    /// current state, for the faces that show both models in one set of outputs: the roll angle
    /// is the suspension roll phi (the unit's roll psi about its outer contact adds to it), the
    /// load-transfer ratio unclipped (+-1 while pivoting), `wheel_lift` while a side is lifted
    /// or (bilateral contact) abs(LTR) >= 1, the liquid's wrench of [`LiftModel::liquid_wrench`],
    /// `valid` as [`LiftOutputs::valid`] (`invalid` None: the reason is
    /// [`LiftOutputs::invalid`], not a row of docs/limits.md).
    pub fn unit_outputs(&self) -> super::Outputs {
        let o = self.outputs();
        let [fy, fz, mom] = self.liquid_wrench();
        super::Outputs {
            roll_angle: o.roll_angle,
            pendulum_angle: o.pendulum_angle,
            slosh_force: fy,
            slosh_force_vertical: fz,
            slosh_moment: mom,
            lateral_acceleration: o.lateral_acceleration,
            yaw_rate: o.yaw_rate,
            sideslip: o.sideslip,
            roll_rate: o.roll_rate,
            pendulum_rate: self.x[5],
            load_transfer_ratio: o.load_transfer_ratio,
            wheel_lift: self.phase != Phase::Contact || super::wheel_lifts(o.load_transfer_ratio),
            slosh_frequency: self.model.pendulum().frequency_hz(),
            valid: o.valid,
            invalid: None,
        }
    }

    /// Why the model is outside its validity at the current state, if it is.
    fn invalid(&self, ltr: f64) -> Option<&'static str> {
        if self.rolled_over {
            return Some(
                "the unit has rolled over: its centre of gravity has passed its outer contact line",
            );
        }
        if self.eval.normal_load <= 0.0 {
            return Some("the tyres carry no load: the unit has left the ground");
        }
        if self.lift.contact == Contact::Bilateral && limits::WHEEL_LIFT.check(ltr).is_some() {
            return Some("a wheel lifts (|LTR| >= 1) and the contact is bilateral: the ground pulls on the lifted tyres");
        }
        if limits::ROLL_ANGLE.check(self.x[2]).is_some() {
            return Some("the suspension roll angle |phi| is past 0.15 rad");
        }
        if limits::PENDULUM_ANGLE.check(self.x[4]).is_some() {
            return Some("the pendulum angle |theta| is past 0.5 rad");
        }
        if self.lift.tyres == Tyres::Linear
            && self.model.config().mode == Mode::Vehicle
            && self
                .eval
                .slip
                .iter()
                .any(|a| limits::TYRE_SLIP.check(*a).is_some())
        {
            return Some(
                "an axle's slip angle is past 0.07 rad, where a linear tyre no longer holds",
            );
        }
        None
    }

    /// The mechanical energy [J] at the current state in `roll_plane` mode with the ground at rest
    /// (a_y = 0 and no tilt: the yaw frame is then inertial): kinetic (the bodies' point masses and
    /// the sprung body's I_x at phi' + psi'), gravity (m g Z) and the suspension spring
    /// (k_phi phi^2 / 2). Without damping it changes only at a landing, by the impact's loss.
    /// None in vehicle mode or with a drive.
    pub fn mechanical_energy(&self) -> Option<f64> {
        let d = &self.drive;
        if self.model.config().mode != Mode::RollPlane || d.a_y != 0.0 || d.tilt != 0.0 {
            return None;
        }
        let tr = &self.model.config().truck;
        let bodies = self.bodies(&self.x, self.phase.sign());
        let omega = self.x[3] + self.x[lidx::PSI_DOT];
        let mut e =
            0.5 * tr.roll_inertia * omega * omega + 0.5 * tr.roll_stiffness * self.x[2].powi(2);
        for b in &bodies {
            e += 0.5 * b.m * (b.vel[0].powi(2) + b.vel[1].powi(2)) + b.m * G * b.pos[1];
        }
        Some(e)
    }

    /// The whole unit's centre-of-gravity height above the road at rest on level ground [m],
    /// its mass [kg] and its roll inertia about a tyre contact line I_o [kg m^2] (the sprung
    /// body's own I_x and the point masses).
    pub fn rest_properties(&self) -> (f64, f64, f64) {
        let bodies = self.bodies(&LiftState::zeros(), 1.0);
        let mass: f64 = bodies.iter().map(|b| b.m).sum();
        let h = bodies.iter().map(|b| b.m * b.pos[1]).sum::<f64>() / mass;
        let half = 0.5 * self.model.config().truck.track_width;
        let io = self.model.config().truck.roll_inertia
            + bodies
                .iter()
                .map(|b| b.m * ((b.pos[0] + half).powi(2) + b.pos[1].powi(2)))
                .sum::<f64>();
        (h, mass, io)
    }

    /// The implied linear cornering stiffness of the front and rear axles [N/rad] of the Magic
    /// Formula tyres at the static axle loads (docs/model.md section 11.1).
    pub fn implied_cornering_stiffness(&self) -> [f64; 2] {
        let (_, mass, _) = self.rest_properties();
        let (share, n) = self.axle_shares();
        std::array::from_fn(|a| {
            tyre::axle_cornering_stiffness(&self.tyre, share[a] * mass * G, n[a])
        })
    }
}
