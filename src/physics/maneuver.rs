//! Input signals of the paper's tests (MODEL.md section 5, "Maneuvers"; eqs 40 and 46) and a driver
//! that runs a [`Model`] through one with a zero-order hold per output interval, as an FMU master does.

use crate::params::{check_finite, check_positive, Mode, ParamError};
use crate::vehicle::{Model, Outputs};
use crate::{Error, G};

/// Angular frequency of the serpentine and forced-slosh signals [rad/s] (eqs 40, 46).
pub const PAPER_OMEGA: f64 = 0.4;
/// Amplitude of the forced-slosh lateral acceleration, 0.2 g [m/s^2] (eq 40).
pub const FORCED_AMPLITUDE: f64 = 0.2 * G;

/// The shape of the driving signal.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ManeuverKind {
    /// Constant signal from t = 0 (steady-state circular test).
    Circle,
    /// amplitude * sin(0.4 t) (eq 46).
    Serpentine,
    /// 0 before `step_time`, amplitude after.
    Step,
    /// Forced tank slosh: a_y = 0.2 g sin(0.4 t) (eq 40); drives a_y, never steer.
    Forced,
}

impl ManeuverKind {
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "circle" => Some(Self::Circle),
            "serpentine" => Some(Self::Serpentine),
            "step" => Some(Self::Step),
            "forced" => Some(Self::Forced),
            _ => None,
        }
    }
}

/// A maneuver: its kind and the amplitude of its signal (steer in rad for vehicle mode, a_y in m/s^2
/// for the roll_plane and tank modes).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Maneuver {
    pub kind: ManeuverKind,
    pub amplitude: f64,
    /// Angular frequency of the serpentine [rad/s].
    pub omega: f64,
    /// Time of the step [s].
    pub step_time: f64,
}

impl Maneuver {
    pub fn new(kind: ManeuverKind, amplitude: f64) -> Self {
        let amplitude = if kind == ManeuverKind::Forced {
            FORCED_AMPLITUDE
        } else {
            amplitude
        };
        Self {
            kind,
            amplitude,
            omega: PAPER_OMEGA,
            step_time: 1.0,
        }
    }

    /// The signal at time `t` [s].
    pub fn value(&self, t: f64) -> f64 {
        match self.kind {
            ManeuverKind::Circle => self.amplitude,
            ManeuverKind::Serpentine | ManeuverKind::Forced => {
                self.amplitude * (self.omega * t).sin()
            }
            ManeuverKind::Step => {
                if t >= self.step_time {
                    self.amplitude
                } else {
                    0.0
                }
            }
        }
    }

    /// Checks that the maneuver can drive a model in `mode`.
    pub fn check_mode(&self, mode: Mode) -> Result<(), ParamError> {
        check_finite("amplitude", self.amplitude)?;
        if self.kind == ManeuverKind::Forced && mode == Mode::Vehicle {
            return Err(ParamError::new(
                "mode",
                0.0,
                "the forced maneuver prescribes a_y: use mode tank or roll_plane",
            ));
        }
        Ok(())
    }
}

/// Runs `model` from its current state for `duration` [s] with output interval `dt` [s], holding the
/// maneuver's input constant over each interval (sampled at its start). `sink` receives the time and
/// outputs at every output point, the initial one included.
pub fn run(
    model: &mut Model,
    maneuver: &Maneuver,
    duration: f64,
    dt: f64,
    mut sink: impl FnMut(f64, &Outputs),
) -> Result<(), Error> {
    check_positive("dt", dt)?;
    check_positive("duration", duration)?;
    maneuver.check_mode(model.config().mode)?;
    let n = (duration / dt).round() as usize;
    let t0 = model.time();
    for k in 0..=n {
        let t = model.time();
        let mut u = model.inputs();
        let v = maneuver.value(t - t0);
        match model.config().mode {
            Mode::Vehicle => u.steer = v,
            Mode::RollPlane | Mode::Tank => u.a_y = v,
        }
        model.set_inputs(u)?;
        sink(t, &model.outputs());
        if k < n {
            model.step(dt)?;
        }
    }
    Ok(())
}
