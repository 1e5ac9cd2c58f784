//! The C face of the single unit through the wheel lift (docs/model.md section 11;
//! [`crate::vehicle::lift::LiftModel`], form (b): the rigid-contact hybrid) with its options
//! `contact`, `tyres`, `road_friction` and the tyres per side, and its outputs (section 5's, then
//! `lift_height_1`..`_3`, `rolled_over`, `sliding`). A handle of its own, as the articulated model
//! has: the single unit's `TankerParams` and `TankerInputs` are kept as they are. The
//! tractor-semitrailer has no wheel-lift model yet (its handle keeps section 8's bilateral
//! contact and takes the Magic Formula tyres in its own parameters, docs/model.md 11.4). The
//! conventions are the module's; the helpers are the parent's.

use std::ffi::{c_char, CString};

use super::{
    code_error, guard, inputs_of, null, outputs_of, set_thread_error, status_of, write_result,
    TankerInputs, TankerOutputs, TankerParams, TankerStatus,
};
use crate::tyre::{Tyres, TyresPerSide};
use crate::vehicle::lift::{Contact, Drive, LiftConfig, LiftModel, Phase};
use crate::vehicle::Inputs;

/// How the tyres meet the road (the FMU's `contact` items).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TankerContact {
    /// The ground pulls as well as pushes (section 5's model): not physical past the first lift.
    TankerContactBilateral = 1,
    /// Tyres that cannot pull: once a side is unloaded the unit pivots about its outer contact.
    TankerContactUnilateral = 2,
}

/// The lateral tyre model (the FMU's `tyres` items).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TankerTyres {
    /// C alpha per axle (the truck's cornering stiffnesses).
    TankerTyresLinear = 1,
    /// The 315/80 R22.5 truck tyre's pure-slip Magic Formula with load sensitivity and the
    /// friction `road_friction`, per tyre at each side's load.
    TankerTyresMagicFormula = 2,
}

/// The wheel-lift options. Fill with tanker_lift_config_default().
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TankerLiftConfig {
    /// Contact.
    pub contact: TankerContact,
    /// Tyre model.
    pub tyres: TankerTyres,
    /// Road friction lambda_mu of the Magic Formula, in (0, 2] (1: the tyre data's dry road).
    pub road_friction: f64,
    /// Tyres per side of the front axle, 1 to 4.
    pub tyres_per_side_front: u32,
    /// Tyres per side of the rear axle, 1 to 4 (2: duals).
    pub tyres_per_side_rear: u32,
}

/// Outputs of the wheel-lift model at its current time.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TankerLiftOutputs {
    /// Section 5's outputs as the wheel-lift model gives them: roll_angle is the suspension roll
    /// phi, load_transfer_ratio unclipped (+-1 while pivoting), wheel_lift 1 while a side is
    /// lifted, valid as the wheel-lift model says (the reason in tanker_lift_last_warning()).
    pub unit: TankerOutputs,
    /// Roll psi of the whole unit about its outer tyre contact [rad] (0 in contact).
    pub unit_roll: f64,
    /// Height of each axle's lifted tyres above the road [m] (0 in contact; the single unit
    /// has two axles: lift_height[2] is 0).
    pub lift_height: [f64; 3],
    /// 1 once the unit's centre of gravity has passed its outer contact line, else 0.
    pub rolled_over: i32,
    /// 1 while an axle is at its friction limit (Magic Formula tyres), else 0.
    pub sliding: i32,
    /// Lifts and landings so far.
    pub lifts: u32,
    pub landings: u32,
    /// Kinetic energy the landings' impacts took so far [J].
    pub impact_energy_loss: f64,
}

/// An opaque wheel-lift model.
pub struct TankerLiftModel {
    model: LiftModel,
    error: CString,
    warning: CString,
}

impl TankerLiftModel {
    /// Keeps the first loss of validity as the last warning.
    fn warn_validity(&mut self) {
        if !self.warning.as_bytes().is_empty() {
            return;
        }
        if let Some(why) = self.model.outputs().invalid {
            let msg = format!(
                "t = {} s: the model leaves its range of validity: {why}",
                crate::Num(self.model.time())
            );
            self.warning = CString::new(msg).unwrap_or_default();
        }
    }
}

fn lift_config_of(c: *const TankerLiftConfig) -> Result<LiftConfig, crate::Error> {
    // SAFETY: the caller checked `c` for NULL; the enums are read as their underlying ints.
    let raw_contact = unsafe {
        std::ptr::addr_of!((*c).contact)
            .cast::<i32>()
            .read_unaligned()
    };
    let contact = Contact::from_code(raw_contact)
        .ok_or_else(|| code_error("contact", raw_contact, &Contact::codes_text()))?;
    // SAFETY: as above.
    let raw_tyres = unsafe {
        std::ptr::addr_of!((*c).tyres)
            .cast::<i32>()
            .read_unaligned()
    };
    let tyres = Tyres::from_code(raw_tyres)
        .ok_or_else(|| code_error("tyres", raw_tyres, &Tyres::codes_text()))?;
    // SAFETY: non-NULL; the other fields are plain data valid for any bit pattern.
    let c = unsafe { &*c };
    let lift = LiftConfig {
        contact,
        tyres,
        road_friction: c.road_friction,
        tyres_per_side: TyresPerSide {
            front: c.tyres_per_side_front,
            rear: c.tyres_per_side_rear,
        },
    };
    lift.validate()?;
    Ok(lift)
}

fn lift_outputs_of(m: &LiftModel) -> TankerLiftOutputs {
    let o = m.outputs();
    TankerLiftOutputs {
        unit: outputs_of(m.time(), &m.unit_outputs()),
        unit_roll: o.unit_roll,
        lift_height: [o.lift_height[0], o.lift_height[1], 0.0],
        rolled_over: o.rolled_over as i32,
        sliding: o.sliding as i32,
        lifts: m.lifts(),
        landings: m.landings(),
        impact_energy_loss: m.impact_energy_loss(),
    }
}

fn drive_of(u: &Inputs) -> Drive {
    Drive {
        steer: u.steer,
        a_y: u.a_y,
        tilt: 0.0,
    }
}

/// Fills `out` with the default wheel-lift options: section 5's model (bilateral contact, linear
/// tyres), road friction 1, single front and dual rear tyres.
#[no_mangle]
pub extern "C" fn tanker_lift_config_default(out: *mut TankerLiftConfig) -> TankerStatus {
    guard(|| {
        if out.is_null() {
            return null("out");
        }
        let d = LiftConfig::default();
        // SAFETY: checked non-NULL.
        unsafe {
            out.write(TankerLiftConfig {
                contact: TankerContact::TankerContactBilateral,
                tyres: TankerTyres::TankerTyresLinear,
                road_friction: d.road_friction,
                tyres_per_side_front: d.tyres_per_side.front,
                tyres_per_side_rear: d.tyres_per_side.rear,
            })
        };
        TankerStatus::TankerOk
    })
}

/// Creates the single unit's wheel-lift model at time 0, at rest on level ground with both sides
/// in contact, with `params` (mode vehicle or roll-plane), initial `inputs` (NULL: the defaults)
/// and the options `lift`. A bad value is refused by name with its limit (road_friction outside
/// (0, 2], a tyre count outside 1..4, an unknown contact or tyres code, mode tank). On success
/// `*out` holds a handle to free with tanker_lift_free(); on error `*out` is NULL and
/// tanker_last_error() says why.
#[no_mangle]
pub extern "C" fn tanker_lift_new(
    params: *const TankerParams,
    inputs: *const TankerInputs,
    lift: *const TankerLiftConfig,
    out: *mut *mut TankerLiftModel,
) -> TankerStatus {
    guard(|| {
        if out.is_null() {
            return null("out");
        }
        // SAFETY: checked non-NULL.
        unsafe { out.write(std::ptr::null_mut()) };
        if params.is_null() {
            return null("params");
        }
        if lift.is_null() {
            return null("lift");
        }
        let u = if inputs.is_null() {
            Inputs::default()
        } else {
            // SAFETY: non-NULL; plain data.
            inputs_of(unsafe { &*inputs })
        };
        let built = TankerParams::to_config(params).and_then(|config| {
            let l = lift_config_of(lift)?;
            u.validate()?;
            let mut m = LiftModel::new(config, l, u.fill)?;
            m.set_state(0.0, [0.0; 8], Phase::Contact, drive_of(&u))?;
            Ok(m)
        });
        match built {
            Ok(model) => {
                let mut h = Box::new(TankerLiftModel {
                    model,
                    error: CString::default(),
                    warning: CString::default(),
                });
                h.warn_validity();
                // SAFETY: checked non-NULL.
                unsafe { out.write(Box::into_raw(h)) };
                TankerStatus::TankerOk
            }
            Err(e) => {
                set_thread_error(&e.to_string());
                status_of(&e)
            }
        }
    })
}

/// Sets `inputs` (held over the step; a new fill changes the liquid's bodies at the current
/// state), advances the model by `dt` [s], locating each lift and landing inside the step, and
/// writes the outputs at the new time to `out` (may be NULL). A step that would take the unit
/// past lying on its side (|psi| = pi/2) fails with TankerInvalidArgument naming `unit_roll`. On
/// error the model keeps its last good state and inputs.
#[no_mangle]
pub extern "C" fn tanker_lift_step(
    model: *mut TankerLiftModel,
    dt: f64,
    inputs: *const TankerInputs,
    out: *mut TankerLiftOutputs,
) -> TankerStatus {
    guard(|| {
        if model.is_null() {
            return null("model");
        }
        if inputs.is_null() {
            return null("inputs");
        }
        // SAFETY: non-NULL handle from tanker_lift_new, not yet freed (caller's contract).
        let h = unsafe { &mut *model };
        // SAFETY: non-NULL; plain data.
        let u = inputs_of(unsafe { &*inputs });
        let before = h.model.clone();
        let result = u
            .validate()
            .map_err(crate::Error::from)
            .and_then(|()| h.model.set_fill(u.fill))
            .and_then(|()| h.model.set_drive(drive_of(&u)))
            .and_then(|()| h.model.step(dt));
        match result {
            Ok(()) => {
                h.warn_validity();
                if !out.is_null() {
                    // SAFETY: non-NULL.
                    unsafe { out.write(lift_outputs_of(&h.model)) };
                }
                TankerStatus::TankerOk
            }
            Err(e) => {
                h.model = before;
                let msg = e.to_string();
                set_thread_error(&msg);
                h.error = CString::new(msg).unwrap_or_default();
                status_of(&e)
            }
        }
    })
}

/// Writes the wheel-lift model's outputs at its current time to `out`.
#[no_mangle]
pub extern "C" fn tanker_lift_outputs(
    model: *const TankerLiftModel,
    out: *mut TankerLiftOutputs,
) -> TankerStatus {
    guard(|| {
        if model.is_null() {
            return null("model");
        }
        if out.is_null() {
            return null("out");
        }
        // SAFETY: non-NULL handle, non-NULL output.
        let m = unsafe { &(*model).model };
        unsafe { out.write(lift_outputs_of(m)) };
        TankerStatus::TankerOk
    })
}

/// Frees a wheel-lift model; NULL is ignored.
#[no_mangle]
pub extern "C" fn tanker_lift_free(model: *mut TankerLiftModel) {
    super::free_handle(model)
}

/// The message of the wheel-lift model's last error ("" if none). NULL model: the thread's last
/// error.
#[no_mangle]
pub extern "C" fn tanker_lift_last_error(model: *const TankerLiftModel) -> *const c_char {
    if model.is_null() {
        return super::tanker_last_error();
    }
    // SAFETY: non-NULL handle.
    unsafe { (*model).error.as_ptr() }
}

/// The wheel-lift model's last warning ("" if none): the moment it left its range of validity
/// (output valid = 0) and why (rolled over, the suspension or pendulum past its limit, a linear
/// tyre's slip past 0.07 rad, a lift with bilateral contact); reported once per model. NULL
/// model: "".
#[no_mangle]
pub extern "C" fn tanker_lift_last_warning(model: *const TankerLiftModel) -> *const c_char {
    if model.is_null() {
        return c"".as_ptr();
    }
    // SAFETY: non-NULL handle from tanker_lift_new, not yet freed (caller's contract).
    unsafe { (*model).warning.as_ptr() }
}

/// The tilt-table result (tanker_tilt; docs/model.md section 11.3).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TankerTilt {
    /// The table's angle where all wheels of one side have lifted [rad] (both axles together).
    pub angle: f64,
    /// tan(angle) [-]: the lateral acceleration in g that the table stands for quasi-statically.
    pub tan_tilt: f64,
    /// The suspension roll there [rad].
    pub roll_angle: f64,
    /// Height of the whole vehicle's centre of gravity at rest above the road [m].
    pub cg_height: f64,
    /// The rigid vehicle's T / (2 h) at rest, for comparison [-].
    pub rigid_t_over_2h: f64,
    /// 1 when the ramp stayed inside the wheel-lift model's range of validity up to the lift, else
    /// 0 (then the angle is an estimate).
    pub valid: i32,
    /// The table's angle where the ramp left the range of validity [rad] (NaN when valid).
    pub invalid_angle: f64,
    /// Why it left it, NUL-terminated ("" when valid).
    pub invalid_reason: [c_char; TANKER_REASON_LEN],
}

/// Size of a reason buffer (with its NUL).
pub const TANKER_REASON_LEN: usize = 96;

/// `text` as a NUL-terminated C buffer, cut to fit.
pub(super) fn reason_buffer(text: &str) -> [c_char; TANKER_REASON_LEN] {
    let mut b = [0 as c_char; TANKER_REASON_LEN];
    for (d, s) in b.iter_mut().zip(text.bytes().take(TANKER_REASON_LEN - 1)) {
        *d = s as c_char;
    }
    b
}

/// The tilt-table test (SAE J2180, ISO 16333, UN ECE R111) of the single unit `params` (its
/// truck, tank, liquid and slosh damping; the mode is set to roll-plane) at volume fill `fill`:
/// the vehicle at rest on a plane tilted at `rate` [rad/s] (in (0, 5 deg/s]; the `tanker tilt`
/// default is 0.25 deg/s) with unilateral contact until all wheels of one side have lifted. A rate
/// outside its range, or a table that reaches 80 deg without a lift, is refused by name.
#[no_mangle]
pub extern "C" fn tanker_tilt(
    params: *const TankerParams,
    fill: f64,
    rate: f64,
    out: *mut TankerTilt,
) -> TankerStatus {
    guard(|| {
        if params.is_null() {
            return null("params");
        }
        if out.is_null() {
            return null("out");
        }
        let r = TankerParams::to_config(params)
            .and_then(|config| crate::rollover::tilt_table::tilt_table(config, fill, rate))
            .map(|t| TankerTilt {
                angle: t.angle,
                tan_tilt: t.tan_tilt(),
                roll_angle: t.roll_angle,
                cg_height: t.cg_height,
                rigid_t_over_2h: t.rigid_t_over_2h,
                valid: i32::from(t.left_validity.is_none()),
                invalid_angle: t.left_validity.map_or(f64::NAN, |(a, _)| a),
                invalid_reason: reason_buffer(t.left_validity.map_or("", |(_, w)| w)),
            });
        write_result(out, r)
    })
}

/// The criterion of a threshold through the wheel lift (the CLI's `--criterion`).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TankerCriterion {
    /// The first wheel lift (|LTR| >= 1 with bilateral contact).
    TankerCriterionFirstLift = 1,
    /// All wheels of one side 50.8 mm off the road (NHTSA's fishhook rule; unilateral contact).
    TankerCriterionTwoInch = 2,
    /// The roll-over (unilateral contact).
    TankerCriterionTip = 3,
}

/// How a run through the wheel lift ends.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TankerEndState {
    /// Rolled over.
    TankerEndStateTipped = 1,
    /// Did not roll over; an axle reached its friction limit at some time.
    TankerEndStateSlid = 2,
    /// Neither.
    TankerEndStateRecovered = 3,
}

/// A threshold through the wheel lift (tanker_lift_threshold; docs/model.md section 11.3).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TankerLiftThreshold {
    /// 1 when an amplitude up to 20 times the guess met the criterion, else 0.
    pub found: i32,
    /// The smallest steer amplitude that meets the criterion [rad] (NaN when not found).
    pub critical_steer: f64,
    /// The largest amplitude found not to meet it [rad].
    pub safe_steer: f64,
    /// The largest amplitude run [rad].
    pub largest_steer: f64,
    /// The peak |a_y| of the critical run up to the criterion [g] (NaN when not found).
    pub threshold_g: f64,
    /// When the critical run met the criterion [s] (NaN when not found).
    pub time: f64,
    /// The end state of the critical run (when not found: of the largest amplitude's run), a
    /// TankerEndState value.
    pub end_state: i32,
    /// That run's largest lift height [m], lifts, landings and the kinetic energy its landings'
    /// impacts took [J].
    pub max_lift_height: f64,
    pub lifts: u32,
    pub landings: u32,
    pub impact_energy_loss: f64,
    /// Runs made.
    pub runs: u32,
}

/// The threshold through the wheel lift of the model `model` (its parameters, fill and options;
/// each run starts at rest): the smallest steer amplitude of the manoeuvre `maneuver` (the codes
/// of tanker_maneuver(); its `frequency` [Hz] and `ramp_time` [s]) that meets `criterion` (a
/// TankerCriterion value; two-inch and tip need unilateral contact), searched from the amplitude
/// `guess` [rad] (grown by 1.25 up to 20 times, or shrunk, then bisected to the relative
/// tolerance `rel_tol` in [1e-4, 0.5)), with runs sampled every `output_step` [s] (the CLI's
/// 0.01). The model's own state is not changed.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub extern "C" fn tanker_lift_threshold(
    model: *const TankerLiftModel,
    maneuver: i32,
    guess: f64,
    frequency: f64,
    ramp_time: f64,
    criterion: i32,
    output_step: f64,
    rel_tol: f64,
    out: *mut TankerLiftThreshold,
) -> TankerStatus {
    use crate::maneuver::{Maneuver, ManeuverKind};
    use crate::rollover::through_lift::{critical_steer, Criterion, EndState};
    guard(|| {
        if model.is_null() {
            return null("model");
        }
        if out.is_null() {
            return null("out");
        }
        // SAFETY: non-NULL handle from tanker_lift_new, not yet freed (caller's contract).
        let m = unsafe { &(*model).model };
        let r = (|| -> Result<TankerLiftThreshold, crate::Error> {
            let kind = ManeuverKind::from_code(maneuver)
                .ok_or_else(|| code_error("maneuver", maneuver, &ManeuverKind::codes_text()))?;
            let criterion = Criterion::from_code(criterion)
                .ok_or_else(|| code_error("criterion", criterion, &Criterion::codes_text()))?;
            if !(1e-4..0.5).contains(&rel_tol) {
                return Err(crate::params::ParamError::new(
                    "rel_tol",
                    rel_tol,
                    "must lie in [1e-4, 0.5)",
                )
                .into());
            }
            let man = Maneuver {
                frequency,
                ramp_time,
                ..Maneuver::new(kind, guess)
            };
            man.check_mode(m.model().config().mode)?;
            let th = critical_steer(m, &man, criterion, output_step, rel_tol, 20.0)?;
            let run = &th.run;
            let found = th.critical_steer.is_some();
            Ok(TankerLiftThreshold {
                found: found as i32,
                critical_steer: th.critical_steer.unwrap_or(f64::NAN),
                safe_steer: th.safe_steer,
                largest_steer: th.largest_steer,
                threshold_g: if found { run.peak_a_y_g } else { f64::NAN },
                time: run.time.unwrap_or(f64::NAN),
                end_state: match run.end_state {
                    EndState::Tipped => TankerEndState::TankerEndStateTipped,
                    EndState::Slid => TankerEndState::TankerEndStateSlid,
                    EndState::Recovered => TankerEndState::TankerEndStateRecovered,
                } as i32,
                max_lift_height: run.max_lift_height,
                lifts: run.lifts,
                landings: run.landings,
                impact_energy_loss: run.impact_energy_loss,
                runs: u32::try_from(th.runs).unwrap_or(u32::MAX),
            })
        })();
        write_result(out, r)
    })
}
