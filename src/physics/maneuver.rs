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
/// outputs at every output point, the initial one included; the last point is at `duration` (a
/// shorter last interval when `dt` does not divide it).
pub fn run(
    model: &mut Model,
    maneuver: &Maneuver,
    duration: f64,
    dt: f64,
    sink: impl FnMut(f64, &Outputs),
) -> Result<(), Error> {
    maneuver.check_mode(model.config().mode)?;
    let mode = model.config().mode;
    drive(
        model,
        duration,
        dt,
        |t| {
            let v = maneuver.value(t);
            match mode {
                Mode::Vehicle => (Some(v), None),
                Mode::RollPlane | Mode::Tank => (None, Some(v)),
            }
        },
        sink,
    )
}

/// The number of output intervals of a run of `duration` with interval `dt`, and whether `dt`
/// divides `duration` (within 1e-9 relative); otherwise the last interval is shorter.
pub fn intervals(duration: f64, dt: f64) -> (usize, bool) {
    let ratio = duration / dt;
    let nearest = ratio.round();
    if (ratio - nearest).abs() <= 1e-9 * ratio.max(1.0) && nearest >= 1.0 {
        (nearest as usize, true)
    } else {
        (ratio.ceil().max(1.0) as usize, false)
    }
}

/// Runs `model` as [`run`] does, with the inputs from `signal(t)` (steer, a_y; None keeps the
/// input as it is), sampled at the start of each interval and held over it.
pub fn drive(
    model: &mut Model,
    duration: f64,
    dt: f64,
    mut signal: impl FnMut(f64) -> (Option<f64>, Option<f64>),
    mut sink: impl FnMut(f64, &Outputs),
) -> Result<(), Error> {
    check_positive("dt", dt)?;
    check_positive("duration", duration)?;
    let (n, exact) = intervals(duration, dt);
    let t0 = model.time();
    let t_end = t0 + duration;
    for k in 0..=n {
        let t = model.time();
        let mut u = model.inputs();
        let (steer, a_y) = signal(t - t0);
        if let Some(s) = steer {
            u.steer = s;
        }
        if let Some(a) = a_y {
            u.a_y = a;
        }
        model.set_inputs(u)?;
        sink(t, &model.outputs());
        if k < n {
            // Every interval is dt (as an FMU master steps) but a shorter last one.
            let h = if exact || k + 1 < n { dt } else { t_end - t };
            model.step(h)?;
        }
    }
    Ok(())
}

/// A measured or designed input signal: samples of steer and/or a_y over time, linearly
/// interpolated between the samples and held at the first and last value outside them.
#[derive(Debug, Clone, PartialEq)]
pub struct InputTable {
    /// Sample times [s], strictly increasing.
    pub time: Vec<f64>,
    /// Steer samples [rad], if the table has them.
    pub steer: Option<Vec<f64>>,
    /// Lateral-acceleration samples [m/s^2], if the table has them.
    pub a_y: Option<Vec<f64>>,
}

impl InputTable {
    /// Checks the table: at least two samples, finite values, strictly increasing time, at least
    /// one signal, every column as long as the time column. The error names the row (1-based).
    pub fn new(
        time: Vec<f64>,
        steer: Option<Vec<f64>>,
        a_y: Option<Vec<f64>>,
    ) -> Result<Self, ParamError> {
        if time.len() < 2 {
            return Err(ParamError::new(
                "input rows",
                time.len() as f64,
                "must be at least 2",
            ));
        }
        if steer.is_none() && a_y.is_none() {
            return Err(ParamError::new(
                "input columns",
                0.0,
                "must include steer and/or a_y besides time",
            ));
        }
        for (i, t) in time.iter().enumerate() {
            check_finite(&format!("time (row {})", i + 1), *t)?;
            if i > 0 && *t <= time[i - 1] {
                return Err(ParamError::new(
                    &format!("time (row {})", i + 1),
                    *t,
                    format!("must be greater than the previous time {}", time[i - 1]),
                ));
            }
        }
        for (name, col) in [("steer", &steer), ("a_y", &a_y)] {
            if let Some(c) = col {
                if c.len() != time.len() {
                    return Err(ParamError::new(
                        name,
                        c.len() as f64,
                        "column length must equal the time column's",
                    ));
                }
                for (i, v) in c.iter().enumerate() {
                    check_finite(&format!("{name} (row {})", i + 1), *v)?;
                }
            }
        }
        Ok(Self { time, steer, a_y })
    }

    /// The last sample time [s].
    pub fn end(&self) -> f64 {
        *self.time.last().expect("at least two samples")
    }

    /// (steer, a_y) at time `t`, linearly interpolated (held outside the samples).
    pub fn at(&self, t: f64) -> (Option<f64>, Option<f64>) {
        let n = self.time.len();
        let j = self.time.partition_point(|x| *x <= t);
        let interp = |c: &Vec<f64>| {
            if j == 0 {
                c[0]
            } else if j >= n {
                c[n - 1]
            } else {
                let (t0, t1) = (self.time[j - 1], self.time[j]);
                let w = (t - t0) / (t1 - t0);
                c[j - 1] + w * (c[j] - c[j - 1])
            }
        };
        (
            self.steer.as_ref().map(interp),
            self.a_y.as_ref().map(interp),
        )
    }
}
