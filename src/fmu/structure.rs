//! The Model Exchange structure of the FMU: the continuous states, their `der(...)` variables, the
//! event indicators of wheel lift and the dependencies that `ModelStructure` declares for outputs,
//! derivatives and initial unknowns.
//!
//! One fixed set of 24 continuous states serves both vehicles. The first six are the single unit's
//! (docs/model.md section 5: beta, r, phi, phi', theta, theta'); for the tractor-semitrailer
//! (docs/model.md section 8.3) they hold its states of the same meaning (the tractor's sideslip
//! v_1 / V, its yaw rate r_1, the semitrailer's sprung roll th_s3 and th_s3', compartment 1's
//! pendulum theta_1 and theta_1'), which are what these outputs read in Co-Simulation. The other 18
//! are the rest of the articulated state [u, q] in its order ([`ARTICULATED_STATE`]); the single
//! unit does not use them (derivative 0, never touched). States a mode does not have are zero for
//! it and get derivative 0.
//!
//! Event indicators: one pair 1 - LTR_i, 1 + LTR_i per axle group, i = 1..3 (docs/model.md
//! sections 5 and 8.3: wheel lift is abs(LTR_i) = 1): the single unit's one LTR in the first pair
//! and the constant 1 in the others; the tractor-semitrailer's three axle groups (the ratio without
//! its +-1 limit, [`crate::articulated::Model::lift_ratios`]). Then one per compartment c = 1..4,
//! (pi/2)^2 - theta_c^2, whose zero is the tractor-semitrailer's pendulum bound (docs/limits.md;
//! [`crate::articulated::Model::pendulum_bound_margins`]); the constant 1 for the single unit.
//!
//! The dependencies are read off the equations of motion, not measured, as the union over both
//! vehicles, all modes and both `compartment_fills`: the coordinates' derivatives are their rates;
//! the accelerations solve M(fill) a = f(x, steer, a_y, fill) with M dense (the single unit's
//! over its six states, the articulated one over all 24 in mode vehicle), so they depend on every
//! state and input, but the yaw-plane ones (sideslip, yaw rate, articulation rate, which move in
//! mode vehicle only) not on a_y. Outputs that are states (or copies of one) depend on that state,
//! the per-axle LTR on its unsprung roll and the fills (through the axle load), the trailer yaw
//! rate on r_1 and Gamma', the slosh frequency on the fills; forces (the vertical slosh force
//! too: the balls' vertical accelerations), moments and accelerations on everything; the largest
//! LTR on what the single unit's depends on and what the tractor-semitrailer's axles' do.
//! tests/fmi2_structure.rs compares these lists with the sparsity of a numerical Jacobian of both
//! models.

use super::variables::{by_name, Causality, Slot, Variable, VARIABLES};
use crate::articulated::equations::{idx as aidx, NX as ART_NX};

/// Number of continuous states (fixed: the ones a vehicle or mode does not use keep derivative 0).
pub const N_STATES: usize = 24;
/// Number of event indicators: 1 - LTR_i and 1 + LTR_i for three axle groups, then the pendulum
/// bound of four compartments.
pub const N_EVENT_INDICATORS: usize = 6 + N_BOUND_INDICATORS;
/// Number of the pendulum-bound indicators (one per compartment), after the wheel-lift ones.
pub const N_BOUND_INDICATORS: usize = crate::quasi_static::N_COMPARTMENTS;
/// Number of the single unit's states (the first of [`STATE_NAMES`]).
pub const N_UNIT_STATES: usize = crate::vehicle::STATE_NAMES.len();

/// The variable of each continuous state, in the order of the host's state vector: the single
/// unit's six under its names, then the tractor-semitrailer's other states under the core's names
/// ([`ARTICULATED_STATE`] maps the first six onto the tractor-semitrailer's too).
pub const STATE_NAMES: [&str; N_STATES] = {
    let mut names = [""; N_STATES];
    let mut i = 0;
    while i < N_STATES {
        names[i] = if i < N_UNIT_STATES {
            crate::vehicle::STATE_NAMES[i]
        } else {
            crate::articulated::equations::STATE_NAMES[ARTICULATED_STATE[i]]
        };
        i += 1;
    }
    names
};

/// The host's state index of the sideslip (for the tractor-semitrailer v_1 / V, the one state
/// the FMU converts).
pub const SIDESLIP: usize = 0;

/// The row of the sideslip in [`super::plant::OUTPUTS`]: in Model Exchange that output reads the
/// host's state [`SIDESLIP`] itself.
pub const SIDESLIP_OUTPUT: usize = {
    let want = STATE_NAMES[SIDESLIP].as_bytes();
    let rows = super::plant::OUTPUTS;
    let mut i = 0;
    loop {
        assert!(i < rows.len(), "the sideslip state is an output");
        let name = rows[i].name.as_bytes();
        let mut same = name.len() == want.len();
        let mut k = 0;
        while same && k < name.len() {
            same = name[k] == want[k];
            k += 1;
        }
        if same {
            break i;
        }
        i += 1;
    }
};

/// The index in the articulated model's state ([`crate::articulated::equations::STATE_NAMES`]) of
/// each continuous state; state 0 is v_1 / V (the sideslip), the others are the same value.
pub const ARTICULATED_STATE: [usize; N_STATES] = [
    aidx::V1,
    aidx::R1,
    aidx::S + 2,
    aidx::S_DOT + 2,
    aidx::TH,
    aidx::TH_DOT,
    aidx::GAMMA_DOT,
    aidx::S_DOT,
    aidx::S_DOT + 1,
    aidx::U_DOT,
    aidx::U_DOT + 1,
    aidx::U_DOT + 2,
    aidx::TH_DOT + 1,
    aidx::TH_DOT + 2,
    aidx::TH_DOT + 3,
    aidx::GAMMA,
    aidx::S,
    aidx::S + 1,
    aidx::U,
    aidx::U + 1,
    aidx::U + 2,
    aidx::TH + 1,
    aidx::TH + 2,
    aidx::TH + 3,
];

// Every articulated state appears once.
const _: () = {
    assert!(ART_NX == N_STATES);
    let mut seen = [false; ART_NX];
    let mut i = 0;
    while i < N_STATES {
        assert!(!seen[ARTICULATED_STATE[i]]);
        seen[ARTICULATED_STATE[i]] = true;
        i += 1;
    }
};

/// The state (index into [`STATE_NAMES`]) whose derivative is continuous state `i`, if state `i`
/// is a coordinate (its derivative is then that rate).
pub fn rate_of(i: usize) -> Option<usize> {
    let j = ARTICULATED_STATE[i];
    if j < aidx::GAMMA {
        return None;
    }
    let rate = j - aidx::Q_OFFSET;
    ARTICULATED_STATE.iter().position(|k| *k == rate)
}

/// A known of the continuous-time mode: an input or a continuous state.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Known {
    /// The Real input with this name.
    Input(&'static str),
    /// Continuous state `i` (index into [`STATE_NAMES`]).
    State(usize),
}

/// The Real inputs of the table (`fill_1`..`fill_4` are read by the tractor-semitrailer only).
pub fn inputs() -> impl Iterator<Item = &'static Variable> {
    VARIABLES.iter().filter(|v| v.causality == Causality::Input)
}

/// The variable that holds continuous state `i` (an output or a local of the same name).
pub fn state_variable(i: usize) -> &'static Variable {
    by_name(STATE_NAMES[i]).expect("every state is a variable")
}

/// The `der(...)` variable of continuous state `i`.
pub fn derivative_variable(i: usize) -> &'static Variable {
    VARIABLES
        .iter()
        .find(|v| matches!(v.slot, Slot::Derivative(j) if j == i))
        .expect("every state has a der(...) row")
}

/// The continuous state a variable holds, if it holds one.
pub fn state_of(v: &Variable) -> Option<usize> {
    STATE_NAMES.iter().position(|n| *n == v.name)
}

/// Everything: all states, all inputs.
fn everything() -> Vec<Known> {
    let mut k: Vec<Known> = (0..N_STATES).map(Known::State).collect();
    k.extend(inputs().map(|v| Known::Input(v.name)));
    k
}

/// The single unit's everything: its six states and the inputs it reads (not `fill_1`..`fill_4`).
fn single_unit_everything() -> Vec<Known> {
    let mut k: Vec<Known> = (0..N_UNIT_STATES).map(Known::State).collect();
    k.extend(["a_y", "steer", "fill"].into_iter().map(Known::Input));
    k
}

/// The fills: `fill` and `fill_1`..`fill_4`.
fn fills() -> Vec<Known> {
    inputs()
        .filter(|v| v.name.starts_with("fill"))
        .map(|v| Known::Input(v.name))
        .collect()
}

/// The states called `names` and the fills.
fn with_fills(names: &[&str]) -> Vec<Known> {
    let mut k: Vec<Known> = names.iter().map(|n| state(n)).collect();
    k.extend(fills());
    k
}

/// `a` and the knowns of `b` not in it.
fn union(mut a: Vec<Known>, b: Vec<Known>) -> Vec<Known> {
    for k in b {
        if !a.contains(&k) {
            a.push(k);
        }
    }
    a
}

/// The state called `name`.
fn state(name: &str) -> Known {
    Known::State(
        STATE_NAMES
            .iter()
            .position(|n| *n == name)
            .expect("a state name"),
    )
}

/// What the derivative of state `i` depends on in continuous-time mode (both vehicles, all modes).
pub fn derivative_dependencies(i: usize) -> Vec<Known> {
    if let Some(r) = rate_of(i) {
        return vec![Known::State(r)];
    }
    match STATE_NAMES[i] {
        // The yaw plane moves in mode vehicle only, which ignores a_y.
        "sideslip" | "yaw_rate" | "articulation_rate" => everything()
            .into_iter()
            .filter(|k| *k != Known::Input("a_y"))
            .collect(),
        _ => everything(),
    }
}

/// What an output depends on in continuous-time mode; `None` for a variable this module does not
/// know (the `dependencies` attribute is then left out: it depends on everything).
pub fn output_dependencies(v: &Variable) -> Option<Vec<Known>> {
    if let Some(i) = state_of(v) {
        return Some(vec![Known::State(i)]);
    }
    match v.slot {
        Slot::Output(_) => Some(match v.name {
            // Copies of a state (the tractor-semitrailer's; 0 for the single unit).
            "roll_angle_3" => vec![state("roll_angle")],
            "pendulum_angle_1" => vec![state("pendulum_angle")],
            // k_ti th_ui / (W_i T_i / 2): the axle load W_i carries the liquid.
            "load_transfer_ratio_1" => with_fills(&["unsprung_roll_angle_1"]),
            "load_transfer_ratio_2" => with_fills(&["unsprung_roll_angle_2"]),
            "load_transfer_ratio_3" => with_fills(&["unsprung_roll_angle_3"]),
            "trailer_yaw_rate" => vec![state("yaw_rate"), state("articulation_rate")],
            // The single unit's tank, the tractor-semitrailer's front compartment.
            "slosh_frequency" => vec![Known::Input("fill"), Known::Input("fill_1")],
            // The single unit's: everything it reads; the tractor-semitrailer's: its balls'
            // vertical accelerations, which solve the whole system.
            "slosh_force_vertical" => everything(),
            // The single unit's: everything it reads; the tractor-semitrailer's: the axle group of
            // largest magnitude.
            "load_transfer_ratio" => union(
                single_unit_everything(),
                with_fills(&[
                    "unsprung_roll_angle_1",
                    "unsprung_roll_angle_2",
                    "unsprung_roll_angle_3",
                ]),
            ),
            "slosh_force"
            | "slosh_moment"
            | "lateral_acceleration"
            | "trailer_lateral_acceleration" => everything(),
            // The wheel-lift model's T sin|psi| of its own roll about the outer contact (0 in
            // Model Exchange, which takes bilateral contact only), no input reaches it directly.
            "lift_height_1" | "lift_height_2" | "lift_height_3" => vec![],
            _ => return None,
        }),
        // Changes only at events (Model Exchange) and at the end of a step (Co-Simulation);
        // rolled_over is the wheel-lift model's record (false in Model Exchange: bilateral
        // contact never pivots).
        Slot::BoolOutput(_) if v.name == "wheel_lift" || v.name == "rolled_over" => Some(vec![]),
        _ => None,
    }
}

/// What an unknown depends on in initialization mode, where the knowns are the inputs (the states
/// start at rest and are calculated, so their own dependencies drop out). At rest the vertical
/// accelerations of the bodies vanish (they are products of rates, or of accelerations with the
/// sines of the angles), so the vertical slosh force is the liquid's weight: the fills only.
pub fn initial_dependencies(v: &Variable) -> Option<Vec<Known>> {
    if v.name == "slosh_force_vertical" {
        return Some(fills());
    }
    // At rest the tractor-semitrailer's unsprung roll, and so its axles' LTR, is 0 whatever the
    // inputs (the single unit's LTR is not: its lateral load moves at once).
    let deps = match v.slot {
        _ if v.name.starts_with("load_transfer_ratio_") => Some(vec![]),
        _ if v.name == "load_transfer_ratio" => Some(single_unit_everything()),
        Slot::Derivative(i) => Some(derivative_dependencies(i)),
        _ if v.name == "rolled_over" => Some(vec![]),
        // Decided at the initial states from the LTR (wheel_lift) and the limits (valid).
        Slot::BoolOutput(_) => Some(everything()),
        Slot::State(i) => Some(vec![Known::State(i)]),
        _ => output_dependencies(v),
    }?;
    Some(
        deps.into_iter()
            .filter(|k| matches!(k, Known::Input(_)))
            .collect(),
    )
}

/// The value references of a dependency list, ascending (FMI 3.0 `dependencies`).
pub fn value_references(deps: &[Known]) -> Vec<u32> {
    let mut vrs: Vec<u32> = deps
        .iter()
        .map(|k| match k {
            Known::Input(n) => by_name(n).expect("an input of the table").vr,
            Known::State(i) => state_variable(*i).vr,
        })
        .collect();
    vrs.sort_unstable();
    vrs.dedup();
    vrs
}

/// The 1-based indices in `ModelVariables` of a dependency list, ascending (FMI 2.0
/// `dependencies`: the value reference of a row is its position).
pub fn indices(deps: &[Known]) -> Vec<u32> {
    value_references(deps)
        .into_iter()
        .map(|vr| vr + 1)
        .collect()
}

/// What event indicator `k` depends on: the first pair is the single unit's LTR (everything it
/// reads) and the tractor-semitrailer's steer axle; the others an axle group's (constant for the
/// single unit). An axle's k_ti th_ui / (W_i T_i / 2) depends on its unsprung roll and, through the
/// axle load, the fills. A pendulum-bound indicator depends on its compartment's angle only.
pub fn event_indicator_dependencies(k: usize) -> Vec<Known> {
    if k >= N_EVENT_INDICATORS - N_BOUND_INDICATORS {
        let c = k - (N_EVENT_INDICATORS - N_BOUND_INDICATORS);
        let theta = ARTICULATED_STATE
            .iter()
            .position(|j| *j == aidx::TH + c)
            .expect("every pendulum angle is a state");
        return vec![Known::State(theta)];
    }
    let axle = with_fills(&[[
        "unsprung_roll_angle_1",
        "unsprung_roll_angle_2",
        "unsprung_roll_angle_3",
    ][k / 2]]);
    if k < 2 {
        union(single_unit_everything(), axle)
    } else {
        axle
    }
}

/// The initial unknowns: outputs and the continuous states (calculated) and the derivatives,
/// ascending by index.
pub fn initial_unknowns() -> impl Iterator<Item = &'static Variable> {
    VARIABLES.iter().filter(|v| {
        v.causality == Causality::Output || matches!(v.slot, Slot::Derivative(_) | Slot::State(_))
    })
}
