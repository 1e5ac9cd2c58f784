//! What the load element returns (docs/model.md sections 10.3 and 10.4): its outputs, the rigid
//! payload the host carries in "increment" mode, the interface names of its states, and the rule
//! that refuses a non-finite output.

use super::{Vec3, Wrench, MAX_COMPARTMENTS, SURGE_MODE_NAMES, WRENCH_OUTPUTS};
use crate::params::Breach;
use crate::Error;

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

/// Refuses non-finite outputs of the first `n` compartments (the others have no states: their
/// outputs are 0), naming the first.
#[inline]
pub(super) fn check_outputs(o: &LoadOutputs, n: usize) -> Result<(), Error> {
    let w = o.wrench.components();
    let mut sum = 0.0;
    for v in w {
        sum += v;
    }
    for k in 0..n.min(MAX_COMPARTMENTS) {
        sum += o.pendulum_angles[k] + o.pendulum_rates[k] + o.surge_displacements[k];
    }
    // A sum of finite values is finite unless it overflows (beyond 1e308: refused as well); a
    // NaN or an infinity makes it non-finite. Only then is the culprit looked for.
    if sum.is_finite() {
        Ok(())
    } else {
        Err(culprit(o))
    }
}

/// The refusal of outputs whose sum is not finite: the first non-finite output, or the largest
/// when each is finite.
#[cold]
#[inline(never)]
fn culprit(o: &LoadOutputs) -> Error {
    let w = o.wrench.components();
    let states = o
        .pendulum_angles
        .into_iter()
        .zip(o.pendulum_rates)
        .flat_map(|(a, r)| [a, r]);
    let surge = (0..MAX_COMPARTMENTS).map(|k| (&SURGE_MODE_NAMES[4 * k], o.surge_displacements[k]));
    let all = || {
        WRENCH_OUTPUTS
            .iter()
            .chain(STATE_NAMES.iter())
            .zip(w.into_iter().chain(states.clone()))
            .chain(surge.clone())
    };
    let (output, value) = all()
        .find(|(_, v)| !v.is_finite())
        .or_else(|| all().max_by(|a, b| a.1.abs().total_cmp(&b.1.abs())))
        .expect("outputs");
    Error::NonFiniteOutput { output, value }
}
