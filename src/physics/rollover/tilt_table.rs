//! The tilt-table test (docs/model.md section 11.3; SAE J2180, ISO 16333, UN ECE R111): the
//! vehicle at rest on a plane tilted slowly about its x axis until all wheels of one side have
//! lifted. One implementation for every face (`tanker tilt`, the C ABI's `tanker_tilt` and
//! `tanker_semitrailer_tilt`):
//!
//! - [`tilt_table`]: the single unit in roll_plane mode with unilateral contact, the table ramped
//!   in time through the wheel-lift model (exact trigonometry of the rolled bodies);
//! - [`semitrailer_tilt_table`]: the tractor-semitrailer through section 3's quasi-static
//!   roll-plane model (linear in the roll angles). On the plane tilted by th its equations are
//!   section 3's steady turn at a_y = tan(th) with every roll stiffness divided by cos(th)
//!   ([`tilted_scenario`]; docs/model.md 11.3 derives it), so the tilt angle is the fixed point
//!   th = atan(A(th)) of section 3's threshold A of that scenario, solved to
//!   [`FIXED_POINT_TOL`].

use crate::params::{Breach, ParamError};
use crate::quasi_static::{Method, PathEnd, Scenario, Threshold};
use crate::vehicle::lift::{Contact, Drive, LiftConfig, LiftModel};
use crate::{Error, Mode, ModelConfig};

/// Largest tilt the table reaches [rad] (80 deg): no lift by then is an error.
pub const MAX_TILT: f64 = 80.0 * std::f64::consts::PI / 180.0;

/// Largest tilt rate [rad/s] (5 deg/s: the test is quasi-static).
pub const MAX_RATE: f64 = 5.0 * std::f64::consts::PI / 180.0;

/// Output step of the tilt ramp [s] (the lift is found at the first step that ends lifted).
pub const TILT_STEP: f64 = 0.01;

/// The tilt-table result.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TiltTable {
    /// The table's angle at the end of the first step with all wheels of one side lifted [rad].
    pub angle: f64,
    /// The suspension roll there [rad].
    pub roll_angle: f64,
    /// The height of the whole vehicle's centre of gravity at rest above the road [m].
    pub cg_height: f64,
    /// The rigid vehicle's T / (2 h) at rest (h: `cg_height`), for comparison [-].
    pub rigid_t_over_2h: f64,
    /// Where the ramp first left the wheel-lift model's range of validity, if it did before the
    /// lift: the table's angle then [rad] and why (the model's `invalid`, e.g. the pendulum or the
    /// suspension roll past its limit).
    pub left_validity: Option<(f64, &'static str)>,
}

impl TiltTable {
    /// tan(angle): the lateral acceleration in g that the table stands for quasi-statically.
    pub fn tan_tilt(&self) -> f64 {
        self.angle.tan()
    }
}

/// The tilt-table test of the single unit `config` (its mode is set to roll_plane; its truck,
/// tank, liquid and slosh damping are used) at volume fill `fill`, the table tilted at `rate`
/// [rad/s] from level: the angle where all wheels of one side have lifted (the single unit lifts
/// both axles together). Refuses a rate outside (0, [`MAX_RATE`]] and a table that reaches
/// [`MAX_TILT`] without a lift.
pub fn tilt_table(config: ModelConfig, fill: f64, rate: f64) -> Result<TiltTable, Error> {
    if !(rate > 0.0 && rate <= MAX_RATE) {
        return Err(ParamError::new(
            "tilt rate",
            rate,
            format!("must lie in (0, {MAX_RATE}] rad/s (5 deg/s: the test is quasi-static)"),
        )
        .into());
    }
    let config = ModelConfig {
        mode: Mode::RollPlane,
        ..config
    };
    let lift = LiftConfig {
        contact: Contact::Unilateral,
        ..LiftConfig::default()
    };
    let mut m = LiftModel::new(config, lift, fill)?;
    let (h, _, _) = m.rest_properties();
    let limit = MAX_TILT / rate;
    let mut left_validity = None;
    while m.lifts() == 0 {
        if m.time() > limit {
            return Err(ParamError::new(
                "tilt angle",
                MAX_TILT,
                "reached without a lift (the vehicle does not lift on the table)",
            )
            .into());
        }
        m.step_driven(TILT_STEP, |t| Drive {
            tilt: rate * t,
            ..Drive::default()
        })?;
        if left_validity.is_none() && m.lifts() == 0 {
            left_validity = m.outputs().invalid.map(|why| (m.drive().tilt, why));
        }
    }
    Ok(TiltTable {
        angle: m.drive().tilt,
        roll_angle: m.state()[crate::vehicle::idx::PHI],
        cg_height: h,
        rigid_t_over_2h: config.truck.track_width / (2.0 * h),
        left_validity,
    })
}

/// Tolerance of the tractor-semitrailer's fixed points th = atan(A(th)) [rad].
pub const FIXED_POINT_TOL: f64 = 1e-10;

/// Largest number of evaluations of section 3's threshold in one fixed-point solve.
pub const FIXED_POINT_ITERATIONS: usize = 60;

/// Section 3's scenario whose steady turn at a_y = tan(`angle`) is `scenario`'s equilibrium at
/// rest on a plane tilted by `angle` [rad] (docs/model.md 11.3): every weight term of (9)-(11),
/// the lift-off limits W_k T_k / 2 and the liquid's moment take the plane-normal component
/// g cos(angle) and the lateral one g sin(angle) = g cos(angle) tan(angle), so dividing each
/// equation by cos(angle) leaves section 3's equations at a_y = tan(angle) with every roll
/// stiffness (k_f*, k_t*, k_tr, k_c) divided by cos(angle). The liquid's free surface lies at
/// theta_s = angle + th_s3 = atan(a_y) + th_s3 to the tank, as in the turn.
pub fn tilted_scenario(scenario: &Scenario, angle: f64) -> Scenario {
    Scenario {
        vehicle: scenario.vehicle.with_stiffness_scaled(1.0 / angle.cos()),
        ..*scenario
    }
}

/// The tractor-semitrailer's tilt-table result (section 3's quasi-static model on the tilted
/// plane; roll angles relative to the table, linear in them).
#[derive(Debug, Clone, PartialEq)]
pub struct SemitrailerTilt {
    /// The table's angle where the vehicle tips: the fixed point th = atan(A(th)) of section 3's
    /// threshold A (axles 2 and 3 both lifted, or an earlier peak) of [`tilted_scenario`] [rad].
    pub angle: f64,
    /// Section 3's threshold of [`tilted_scenario`] at `angle` (its `a_y` is tan(angle) to the
    /// tolerance; `at` is the equilibrium on the table there, `lift_sequence` in a_y = tan(th)).
    pub threshold: Threshold,
    /// The axle whose wheels lift first on the table and the table's angle then [rad] (its own
    /// fixed point), if a wheel lifts before the vehicle tips.
    pub first_lift: Option<(usize, f64)>,
    /// Section 3's steady-turn threshold of the same scenario (level road) [g], for comparison.
    pub steady_turn: f64,
    /// The height of the whole vehicle's centre of gravity at rest above the road [m].
    pub cg_height: f64,
    /// The rigid vehicle's T / (2 h) of the same loads, for comparison [-].
    pub rigid_t_over_2h: f64,
    /// The warning limits of docs/limits.md the vehicle and tank break.
    pub parameter_warnings: Vec<Breach>,
}

impl SemitrailerTilt {
    /// tan(angle): the lateral acceleration in g that the table stands for quasi-statically.
    pub fn tan_tilt(&self) -> f64 {
        self.angle.tan()
    }

    /// The axles lifted at `angle`, in the order they lifted.
    pub fn lifted_axles(&self) -> Vec<usize> {
        let at = &self.threshold.at;
        let p = at.roll[2];
        let last_lift = |axle: usize| {
            let seq = &self.threshold.lift_sequence;
            seq.iter()
                .rposition(|e| e.axle == axle && e.lift && e.th_s3 <= p * (1.0 + 1e-12))
                .or_else(|| seq.iter().rposition(|e| e.axle == axle && e.lift))
                .unwrap_or(usize::MAX)
        };
        let mut axles: Vec<usize> = (1..=3).filter(|&i| at.lifted[i - 1]).collect();
        axles.sort_by_key(|&i| last_lift(i));
        axles
    }

    /// The axle whose lift-off completed axles 2 and 3 both lifted at `angle`, when the vehicle
    /// tips there (not at an earlier peak of a_y, and the path reached that point).
    pub fn last_lift_axle(&self) -> Option<usize> {
        let t = &self.threshold;
        if t.end == PathEnd::BothLifted && !t.peaked {
            self.lifted_axles().last().copied()
        } else {
            None
        }
    }

    /// What limits the answer, in words (empty when nothing does): section 3's warnings at the
    /// tilt angle, a path that never had axles 2 and 3 both lifted, and the broken parameter
    /// limits.
    pub fn validity(&self) -> Vec<String> {
        let t = &self.threshold;
        let mut m: Vec<String> = t
            .warnings
            .messages()
            .into_iter()
            .map(String::from)
            .collect();
        if t.end != PathEnd::BothLifted {
            m.push(format!(
                "axles 2 and 3 never both lifted on section 3's path ({}): the angle is that of the largest a_y on it",
                match t.end {
                    PathEnd::BothLifted => "both lifted",
                    PathEnd::RollLimit => "the trailer roll reached 1.5 rad",
                    PathEnd::AccelerationVanished => "a_y fell back to 0",
                    PathEnd::RollReturned => "the trailer roll returned to 0",
                    PathEnd::SolveFailed => "the equilibrium solve failed",
                }
            ));
        }
        m.extend(self.parameter_warnings.iter().map(|b| b.to_string()));
        m
    }
}

/// Solves th = f(th) from `start` to [`FIXED_POINT_TOL`] (secant steps on f(th) - th, a plain
/// step where the secant leaves [0, [`MAX_TILT`]] or has no slope); refuses non-convergence and a
/// fixed point past [`MAX_TILT`] by `name`. Returns th and the data of its last evaluation.
fn fixed_point<T>(
    name: &str,
    start: f64,
    mut f: impl FnMut(f64) -> Result<(f64, T), Error>,
) -> Result<(f64, T), Error> {
    let (mut x0, mut g0) = (start, f(start)?.0 - start);
    let mut x1 = start + g0;
    for _ in 1..FIXED_POINT_ITERATIONS {
        if !(x1.is_finite() && x1 > 0.0 && x1 <= MAX_TILT) {
            return Err(ParamError::new(
                name,
                x1,
                format!(
                    "must lie in (0, {MAX_TILT}] rad (80 deg): the vehicle does not stand on the table up to a lift"
                ),
            )
            .into());
        }
        let (y1, data) = f(x1)?;
        let g1 = y1 - x1;
        if g1.abs() <= FIXED_POINT_TOL {
            return Ok((x1, data));
        }
        let secant = x1 - g1 * (x1 - x0) / (g1 - g0);
        let next = if g1 != g0 && secant.is_finite() && secant > 0.0 && secant <= MAX_TILT {
            secant
        } else {
            y1
        };
        (x0, g0, x1) = (x1, g1, next);
    }
    Err(ParamError::new(
        name,
        x1,
        format!(
            "the fixed point th = atan(A(th)) did not converge to {FIXED_POINT_TOL} rad in {FIXED_POINT_ITERATIONS} evaluations of section 3's threshold"
        ),
    )
    .into())
}

/// The tilt-table test of the tractor-semitrailer `scenario` (its vehicle, tank, compartment fills,
/// centroid formula; method ordinary for a rigid liquid or quasi-static for a sloshing one)
/// through section 3's quasi-static model: the table's angle where the vehicle tips (axles 2 and 3
/// both lifted, or an earlier peak of a_y), the fixed point th = atan(A(th)) of section 3's
/// threshold A of [`tilted_scenario`]; the first axle to lift and its angle, likewise. Section 3's
/// model is linear in the roll angles, so this is its quasi-static answer, not the exact
/// trigonometry of the single unit's [`tilt_table`]. Refuses the improved method (its
/// amplification coefficients are fitted peaks of sloshing in a turn, which a table at rest does
/// not excite), a vehicle with no positive threshold, and a fixed point that does not converge.
pub fn semitrailer_tilt_table(scenario: &Scenario) -> Result<SemitrailerTilt, Error> {
    if scenario.method == Method::Improved {
        return Err(ParamError::new(
            "method",
            f64::from(scenario.method.code()),
            "must be ordinary or quasi-static: the improved method's amplification coefficients (eqs 16-22) are fitted peaks of sloshing in a turn, which a table at rest does not excite",
        )
        .into());
    }
    let steady = scenario.threshold()?;
    if !(steady.a_y > 0.0) {
        return Err(ParamError::new(
            "section 3 threshold",
            steady.a_y,
            "must be > 0 g: the vehicle does not stand on a level table",
        )
        .into());
    }
    let (angle, threshold) = fixed_point("tilt angle", steady.a_y.atan(), |th| {
        let t = tilted_scenario(scenario, th).threshold()?;
        Ok((t.a_y.atan(), t))
    })?;
    // The first lift-off on the path up to the tip (none when a_y peaks before any lift).
    let first = |t: &Threshold| {
        t.lift_sequence
            .first()
            .filter(|e| e.lift && e.th_s3 <= t.at.roll[2] * (1.0 + 1e-12))
            .copied()
    };
    let first_lift = match first(&threshold) {
        None => None,
        Some(e) => {
            let (th, axle) = fixed_point("first-lift tilt angle", e.a_y.atan(), |th| {
                let t = tilted_scenario(scenario, th).threshold()?;
                let e = first(&t).ok_or_else(|| {
                    ParamError::new(
                        "first-lift tilt angle",
                        th,
                        "has no lift-off before the tip there (the first lift's fixed point left the path)",
                    )
                })?;
                Ok((e.a_y.atan(), e.axle))
            })?;
            Some((axle, th))
        }
    };
    let (_, cg_height) = scenario.rigid_track_and_cg_height()?;
    Ok(SemitrailerTilt {
        angle,
        threshold,
        first_lift,
        steady_turn: steady.a_y,
        cg_height,
        rigid_t_over_2h: scenario.rigid_threshold()?,
        parameter_warnings: scenario.vehicle.warnings(&scenario.tank.section()),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A smooth contraction converges to its fixed point within the tolerance; a map whose
    /// f(th) - th jumps over zero (no fixed point) is refused by name after the evaluations allowed.
    #[test]
    fn fixed_point_converges_or_is_refused_by_name() {
        let (x, n) = fixed_point("tilt angle", 0.3, |x| Ok((0.4 + 0.1 * x.sin(), 1))).unwrap();
        assert!((0.4 + 0.1 * x.sin() - x).abs() <= FIXED_POINT_TOL && n == 1);
        let jump = |x: f64| Ok((if x < 0.5 { 0.7 } else { 0.3 }, ()));
        let e = fixed_point("tilt angle", 0.4, jump)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("tilt angle") && e.contains("did not converge"),
            "{e}"
        );
        let beyond = |x: f64| Ok((x + 0.5, ()));
        let e = fixed_point("first-lift tilt angle", 0.4, beyond)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("first-lift tilt angle") && e.contains("80 deg"),
            "{e}"
        );
    }
}
