//! Model Exchange's view of the plant (docs/model_exchange.md, section "Continuous states"): the
//! host's continuous states (`crate::fmu::structure::STATE_NAMES`) onto the single unit's six
//! (docs/model.md section 5; the wheel-lift model with bilateral contact, section 11) or the
//! tractor-semitrailer's state vector (section 8.3), their derivatives from the core's right-hand
//! side, the event indicators, the pendulum bound, and the single unit's directional derivatives.

use super::{FmuInputs, Inner, LiftRecord, Plant, PlantState, NX, N_OUTPUTS};
use crate::articulated::{self, equations::idx as aidx};
use crate::params::ParamError;
use crate::vehicle::lift::Contact;
use crate::vehicle::{self, State};
use crate::Error;

use crate::fmu::structure::{
    ARTICULATED_STATE, N_BOUND_INDICATORS, N_EVENT_INDICATORS, N_STATES, N_UNIT_STATES,
};

const NO_DIRECTIONAL: &str = "the automatic differentiation is the single unit's";

/// Why Model Exchange does not take `contact = unilateral` (it takes `tyres = magic_formula` with
/// bilateral contact: the wheel-lift model then stays in its contact phase, a continuous model on
/// section 5's six states).
pub const NO_ME_LIFT: &str = "unilateral contact makes the single unit a hybrid: at a lift it enters a phase of its own with a new degree of freedom (the unit's roll psi about its outer contact, and its rate), which it leaves at a landing with an impact that changes the rates; the 24 continuous states and the event indicators of Model Exchange carry neither, so it runs in Co-Simulation (tyres = magic_formula with contact = bilateral is continuous and runs in Model Exchange; docs/model_exchange.md)";

/// The host's continuous states of Model Exchange, in the order of
/// `crate::fmu::structure::STATE_NAMES`.
pub type MeState = [f64; N_STATES];

impl Plant {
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

    /// Model Exchange: sets time and continuous states (`crate::fmu::structure::STATE_NAMES`);
    /// the states the vehicle or mode does not have are not used (zero for the model). The
    /// wheel-lift model takes them with bilateral contact only (`tyres = magic_formula`): it is
    /// then in its contact phase, psi = psi' = 0, and the host's six states are all it has;
    /// unilateral contact is refused ([`NO_ME_LIFT`]).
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
