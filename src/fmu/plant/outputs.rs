//! The FMU's outputs: the table [`OUTPUTS`], the single unit's rows in their order (docs/model.md
//! section 5, `crate::outputs::OUTPUTS`), then the tractor-semitrailer's per-body, per-axle and
//! per-compartment ones (docs/model.md section 8.9) and the wheel-lift model's (section 11), each
//! reading one value from the model in use and saying in its description what it reads for the
//! other; and the outputs of either model ([`PlantOutputs`]) that the rows read.

use crate::articulated::{self, equations::idx as aidx};
use crate::outputs::{flag, OutputType};
use crate::vehicle;
use crate::vehicle::lift::{LiftModel, LiftOutputs, LIFT_OUTPUTS};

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
    /// Some axle group at its friction limit (Magic Formula tyres, docs/model.md 11.4).
    pub sliding: bool,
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
            sliding: m.sliding(),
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

    /// The Boolean output `sliding` ([`SLIDING`]).
    #[inline]
    pub fn sliding(&self) -> bool {
        self.value(SLIDING) != 0.0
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
    OutputRow {
        name: "sliding",
        unit: None,
        ty: OutputType::Boolean,
        description: concat_str!(
            LIFT_OUTPUTS[12].description,
            " (tyres = magic_formula, docs/model.md 11.1 and 11.4: the single unit's axles, or the tractor_semitrailer's axle groups; false with linear tyres)"
        ),
        single_unit: |_| 0.0,
        tractor_semitrailer: |v| flag(v.sliding),
        single_unit_lift: |v| (LIFT_OUTPUTS[12].value)(&v.lift),
    },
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
