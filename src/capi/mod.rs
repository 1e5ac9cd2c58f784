//! C ABI of tanker-slosh: a thin face over the model core (docs/model.md sections 4-5 through
//! [`crate::Model`] and [`crate::PendulumParams`]). `include/tanker_slosh.h` is generated from this
//! file by cbindgen; its doc comments become the header's.
//!
//! Conventions: every function returns a [`TankerStatus`]; outputs go through pointers; every pointer
//! is checked; no panic crosses the boundary. The message of the last error is kept per handle
//! ([`tanker_model_last_error`]) and, for calls without a handle, per thread ([`tanker_last_error`]).
//! SI units throughout: m, kg, s, rad, N.
//!
//! Safety of the exported functions: they are `extern "C"` entry points for C callers, who see no
//! Rust `unsafe`. Each one checks every pointer argument for NULL before it reads or writes through
//! it, catches panics at the boundary, and documents what the caller must guarantee beyond that (a
//! handle from `tanker_model_new` not yet freed, writable output structs); marking them `unsafe fn`
//! would add nothing for a C caller, so clippy's `not_unsafe_ptr_arg_deref` is allowed here.
#![allow(clippy::not_unsafe_ptr_arg_deref)]

use crate::maneuver::{Maneuver, ManeuverKind};
use std::cell::RefCell;
use std::ffi::{c_char, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};

use crate::params::{
    Breach, LiquidModel, Mode, ModelConfig, PendulumSource, Preset, SolverSettings, TruckParams,
    WarnOnce,
};
use crate::quasi_static::{Method, Scenario, SemitrailerParams};
use crate::tank::CentroidMethod;
use crate::tank::{TankPreset, TankSection};
use crate::vehicle::{Inputs, Model};
use crate::PendulumParams;

// The load element of docs/model.md section 10 (tanker_load_*), in its own file.
mod load;
pub use load::*;
// The single unit through the wheel lift of docs/model.md section 11 (tanker_lift_*).
mod lift;
pub use lift::*;

/// Status code of every tanker_ function.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TankerStatus {
    /// Success.
    TankerOk = 0,
    /// A required pointer was NULL.
    TankerNullPointer = 1,
    /// A parameter or input was out of range (the message names it, its value and the limit).
    TankerInvalidArgument = 2,
    /// The integrator could not advance; the model keeps its last good state.
    TankerIntegrationFailed = 3,
    /// An internal error was caught at the boundary (a bug: please report it).
    TankerInternalError = 4,
    /// The linear sloshing problem (the `modal` pendulum source) could not be solved.
    TankerModalFailed = 5,
}

/// Operating mode of the dynamic model.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TankerMode {
    /// Yaw-roll-slosh truck driven by `steer`.
    TankerModeVehicle = 1,
    /// Roll and slosh driven by the input `a_y`; no yaw or sideslip.
    TankerModeRollPlane = 2,
    /// Slosh in a tank that does not roll, driven by `a_y`.
    TankerModeTank = 3,
}

/// Source of the trammel-pendulum parameters.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TankerPendulumSource {
    /// The paper's eq (39) fit (valid for height fill 0.4-0.9, a/b 1-2).
    TankerSourcePaper = 1,
    /// First antisymmetric mode of linear potential sloshing (finite elements), any fill and a/b.
    TankerSourceModal = 2,
}

fn source_of(raw: i32) -> Result<PendulumSource, crate::Error> {
    PendulumSource::from_code(raw)
        .ok_or_else(|| code_error("pendulum_source", raw, &PendulumSource::codes_text()))
}

/// The error for an enumeration code that names no item.
fn code_error(name: &str, raw: i32, codes: &str) -> crate::Error {
    crate::ParamError::new(name, raw as f64, format!("must be one of {codes}")).into()
}

/// The paper's tanks (Table 1): equal area 2.4 m^2, a/b = 1, 1.25, 1.5, 1.75, 2.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TankerTank {
    TankerT1 = 1,
    TankerT2 = 2,
    TankerT3 = 3,
    TankerT4 = 4,
    TankerT5 = 5,
}

/// Parameter presets of both vehicles (docs/model.md sections 3, 5, 8.7 and 8.10): the values of
/// `crate::params::Preset`'s codes.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TankerPreset {
    /// The paper's Table 3 truck and Table 2 tractor-semitrailer (the defaults).
    TankerPresetPaper = 1,
    /// Published class data composed by a rule fixed in advance (docs/model.md section 8.10).
    TankerPresetTypical = 2,
}

/// The single-unit truck (paper Table 3; see docs/model.md for the assumed values).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TankerTruckParams {
    /// Sprung mass m_s [kg]; its CG is at the tank bottom.
    pub sprung_mass: f64,
    /// Unsprung mass m_u [kg].
    pub unsprung_mass: f64,
    /// CG to front axle l_f [m].
    pub front_axle_distance: f64,
    /// CG to rear axle l_r [m].
    pub rear_axle_distance: f64,
    /// Sprung roll inertia about its CG I_x [kg m^2].
    pub roll_inertia: f64,
    /// Roll-yaw product of inertia I_xz [kg m^2].
    pub roll_yaw_inertia: f64,
    /// Yaw inertia I_z without the liquid [kg m^2].
    pub yaw_inertia: f64,
    /// Total roll stiffness k_phi [N m/rad].
    pub roll_stiffness: f64,
    /// Total roll damping c_phi [N m s/rad].
    pub roll_damping: f64,
    /// Sprung CG (tank bottom) above the roll axis h_s [m].
    pub sprung_cg_height: f64,
    /// Roll axis above ground h_R [m].
    pub roll_axis_height: f64,
    /// Unsprung CG above ground h_u [m].
    pub unsprung_cg_height: f64,
    /// Track width T [m].
    pub track_width: f64,
    /// Front axle cornering stiffness C_f [N/rad].
    pub front_cornering_stiffness: f64,
    /// Rear axle cornering stiffness C_r [N/rad].
    pub rear_cornering_stiffness: f64,
}

/// Parameters of a dynamic model. Fill with tanker_params_default() or tanker_params_tank().
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TankerParams {
    /// Operating mode.
    pub mode: TankerMode,
    /// Tank horizontal semi-axis a [m].
    pub tank_half_width: f64,
    /// Tank vertical semi-axis b [m].
    pub tank_half_height: f64,
    /// Tank length [m].
    pub tank_length: f64,
    /// Liquid density [kg/m^3].
    pub liquid_density: f64,
    /// Nonzero: the liquid is rigid at its static centroid (the "ordinary truck"); no slosh DOF.
    pub rigid_liquid: i32,
    /// Source of the pendulum parameters.
    pub pendulum_source: TankerPendulumSource,
    /// Slosh damping ratio zeta [-].
    pub slosh_damping_ratio: f64,
    /// Forward speed V [m/s] (vehicle mode).
    pub speed: f64,
    /// Steering ratio: road-wheel angle = steer / steering_ratio [-].
    pub steering_ratio: f64,
    /// Integrator relative tolerance [-].
    pub solver_tolerance: f64,
    /// Largest internal integrator step [s].
    pub solver_max_step: f64,
    /// The truck.
    pub truck: TankerTruckParams,
}

/// Inputs, held constant over one step.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TankerInputs {
    /// Steer input [rad] (vehicle mode).
    pub steer: f64,
    /// Lateral acceleration of the tank [m/s^2] (roll-plane and tank modes).
    pub a_y: f64,
    /// Liquid volume fraction [-], 0..1.
    pub fill: f64,
}

/// Outputs at the model's current time (the FMU's output variables).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TankerOutputs {
    /// Model time [s].
    pub time: f64,
    /// Sprung-mass roll phi [rad].
    pub roll_angle: f64,
    /// Pendulum angle theta [rad].
    pub pendulum_angle: f64,
    /// Lateral slosh force on the tank F_Y [N].
    pub slosh_force: f64,
    /// Vertical slosh force F_Z [N].
    pub slosh_force_vertical: f64,
    /// Liquid roll moment about the tank's lowest point [N m].
    pub slosh_moment: f64,
    /// Lateral acceleration [m/s^2].
    pub lateral_acceleration: f64,
    /// Yaw rate [rad/s].
    pub yaw_rate: f64,
    /// Sideslip [rad].
    pub sideslip: f64,
    /// Roll rate [rad/s].
    pub roll_rate: f64,
    /// Pendulum rate [rad/s].
    pub pendulum_rate: f64,
    /// Load-transfer ratio [-].
    pub load_transfer_ratio: f64,
    /// 1 when abs(LTR) >= 1 (a wheel lifts), else 0.
    pub wheel_lift: i32,
    /// Linear slosh natural frequency [Hz].
    pub slosh_frequency: f64,
    /// 1 while the model is inside its range of validity; 0 once a wheel lifted or the roll,
    /// pendulum or tyre slip angle passed its limit (docs/limits.md; the reason is in
    /// tanker_model_last_warning()). Results past that point are not physical.
    pub valid: i32,
}

/// Trammel-pendulum parameters of a tank at one fill (docs/model.md section 4).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TankerPendulum {
    /// Liquid mass m [kg].
    pub mass: f64,
    /// Pendulum mass m_p [kg].
    pub pendulum_mass: f64,
    /// Fixed mass m_f [kg].
    pub fixed_mass: f64,
    /// Horizontal semi-axis of the ball's path a_p [m].
    pub a_p: f64,
    /// Vertical semi-axis of the ball's path b_p [m].
    pub b_p: f64,
    /// Fixed-mass height above the tank bottom h_f [m].
    pub h_f: f64,
    /// Linear natural frequency [Hz].
    pub frequency_hz: f64,
    /// Fill-height fraction D_h [-].
    pub height_fraction: f64,
    /// 1 when the fit was evaluated outside its fitted box.
    pub extrapolated: i32,
}

/// The last warning of a model handle ("" if none) and the limits already warned about (each
/// once), for both vehicles' handles.
#[derive(Default)]
struct Warnings {
    warning: CString,
    warned: WarnOnce,
}

impl Warnings {
    /// Keeps `b` as the last warning the first time its limit is broken.
    fn warn(&mut self, what: &str, b: Option<Breach>) {
        if let Some(b) = b {
            if self.warned.first(b.limit) {
                self.warning =
                    CString::new(format!("{what}{b}").replace('\0', " ")).unwrap_or_default();
            }
        }
    }

    /// Warns once of the input warning `input` and of the loss of validity `invalid` at time `t`
    /// (after a change or a step).
    fn warn_input_and_validity(&mut self, input: Option<Breach>, t: f64, invalid: Option<Breach>) {
        self.warn("", input);
        self.warn(
            &format!(
                "t = {} s: the model leaves its range of validity: ",
                crate::Num(t)
            ),
            invalid,
        );
    }
}

/// An opaque dynamic model.
pub struct TankerModel {
    model: Model,
    error: CString,
    warnings: Warnings,
}

impl TankerModel {
    /// Warns once of what the current inputs and outputs break (after a change or a step).
    fn warn_inputs_and_validity(&mut self) {
        let (cfg, u) = (*self.model.config(), self.model.inputs());
        self.warnings.warn_input_and_validity(
            cfg.input_warning(u.steer, u.a_y),
            self.model.time(),
            self.model.outputs().invalid,
        );
    }
}

thread_local! {
    static LAST_ERROR: RefCell<CString> = RefCell::new(CString::default());
}

fn set_thread_error(msg: &str) {
    let c = CString::new(msg.replace('\0', " ")).unwrap_or_default();
    LAST_ERROR.with(|e| *e.borrow_mut() = c);
}

/// Writes a function's result to `out` (checked non-NULL by the caller) and returns TankerOk, or
/// keeps the error as the thread's last error and returns its status.
fn write_result<T>(out: *mut T, r: Result<T, crate::Error>) -> TankerStatus {
    match r {
        Ok(v) => {
            // SAFETY: the caller checked `out` for NULL.
            unsafe { out.write(v) };
            TankerStatus::TankerOk
        }
        Err(e) => {
            set_thread_error(&e.to_string());
            status_of(&e)
        }
    }
}

fn status_of(e: &crate::Error) -> TankerStatus {
    match e {
        crate::Error::Param(_) | crate::Error::NonFiniteOutput { .. } => {
            TankerStatus::TankerInvalidArgument
        }
        crate::Error::Integration(_) | crate::Error::PendulumBound { .. } => {
            TankerStatus::TankerIntegrationFailed
        }
        crate::Error::Modal(_) => TankerStatus::TankerModalFailed,
    }
}

/// Runs `f` with panics caught; a panic becomes TankerInternalError with a thread error message.
/// Frees a handle made by `Box::into_raw` (a model, an articulated model, a load element); NULL is
/// ignored, and a panic in the drop does not cross the C boundary.
fn free_handle<T>(handle: *mut T) {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        if !handle.is_null() {
            // SAFETY: a handle from its type's constructor, freed once (caller's contract).
            drop(unsafe { Box::from_raw(handle) });
        }
    }));
}

fn guard(f: impl FnOnce() -> TankerStatus) -> TankerStatus {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(s) => s,
        Err(_) => {
            set_thread_error("internal error (panic caught at the C boundary)");
            TankerStatus::TankerInternalError
        }
    }
}

fn null(name: &str) -> TankerStatus {
    set_thread_error(&format!("{name} is NULL"));
    TankerStatus::TankerNullPointer
}

/// Builds a `$to` from the same-named fields of `$from` (the two truck structs).
macro_rules! truck_fields {
    ($from:expr => $to:ident) => {{
        let f = $from;
        $to {
            sprung_mass: f.sprung_mass,
            unsprung_mass: f.unsprung_mass,
            front_axle_distance: f.front_axle_distance,
            rear_axle_distance: f.rear_axle_distance,
            roll_inertia: f.roll_inertia,
            roll_yaw_inertia: f.roll_yaw_inertia,
            yaw_inertia: f.yaw_inertia,
            roll_stiffness: f.roll_stiffness,
            roll_damping: f.roll_damping,
            sprung_cg_height: f.sprung_cg_height,
            roll_axis_height: f.roll_axis_height,
            unsprung_cg_height: f.unsprung_cg_height,
            track_width: f.track_width,
            front_cornering_stiffness: f.front_cornering_stiffness,
            rear_cornering_stiffness: f.rear_cornering_stiffness,
        }
    }};
}

impl TankerParams {
    fn from_config(c: &ModelConfig) -> Self {
        let t = &c.truck;
        Self {
            mode: match c.mode {
                Mode::Vehicle => TankerMode::TankerModeVehicle,
                Mode::RollPlane => TankerMode::TankerModeRollPlane,
                Mode::Tank => TankerMode::TankerModeTank,
            },
            tank_half_width: c.tank.a,
            tank_half_height: c.tank.b,
            tank_length: c.tank_length,
            liquid_density: c.liquid_density,
            rigid_liquid: (c.liquid == LiquidModel::Rigid) as i32,
            pendulum_source: match c.pendulum_source {
                PendulumSource::Paper => TankerPendulumSource::TankerSourcePaper,
                PendulumSource::Modal => TankerPendulumSource::TankerSourceModal,
            },
            slosh_damping_ratio: c.slosh_damping_ratio,
            speed: c.speed,
            steering_ratio: c.steering_ratio,
            solver_tolerance: c.solver.tolerance,
            solver_max_step: c.solver.max_step,
            truck: truck_fields!(t => TankerTruckParams),
        }
    }

    /// The core configuration; the mode is read as a raw integer so that a C caller's invalid enum
    /// value is an error, not undefined behaviour.
    fn to_config(p: *const TankerParams) -> Result<ModelConfig, crate::Error> {
        // SAFETY: the caller checked `p` for NULL; read the mode as its underlying int.
        let raw_mode = unsafe { std::ptr::addr_of!((*p).mode).cast::<i32>().read_unaligned() };
        let mode = Mode::from_code(raw_mode)
            .ok_or_else(|| code_error("mode", raw_mode, &Mode::codes_text()))?;
        // SAFETY: as above.
        let raw_source = unsafe {
            std::ptr::addr_of!((*p).pendulum_source)
                .cast::<i32>()
                .read_unaligned()
        };
        let pendulum_source = source_of(raw_source)?;
        // SAFETY: non-NULL, and every other field is plain data valid for any bit pattern.
        let p = unsafe { &*p };
        let t = &p.truck;
        let config = ModelConfig {
            mode,
            tank: TankSection {
                a: p.tank_half_width,
                b: p.tank_half_height,
            },
            tank_preset: None,
            tank_length: p.tank_length,
            liquid_density: p.liquid_density,
            liquid: if p.rigid_liquid != 0 {
                LiquidModel::Rigid
            } else {
                LiquidModel::Sloshing
            },
            pendulum_source,
            slosh_damping_ratio: p.slosh_damping_ratio,
            speed: p.speed,
            steering_ratio: p.steering_ratio,
            truck: truck_fields!(t => TruckParams),
            solver: SolverSettings {
                tolerance: p.solver_tolerance,
                max_step: p.solver_max_step,
                ..SolverSettings::default()
            },
        };
        config.validate()?;
        Ok(config)
    }
}

fn inputs_of(u: &TankerInputs) -> Inputs {
    Inputs {
        steer: u.steer,
        a_y: u.a_y,
        fill: u.fill,
    }
}

fn outputs_of(time: f64, o: &crate::Outputs) -> TankerOutputs {
    TankerOutputs {
        time,
        roll_angle: o.roll_angle,
        pendulum_angle: o.pendulum_angle,
        slosh_force: o.slosh_force,
        slosh_force_vertical: o.slosh_force_vertical,
        slosh_moment: o.slosh_moment,
        lateral_acceleration: o.lateral_acceleration,
        yaw_rate: o.yaw_rate,
        sideslip: o.sideslip,
        roll_rate: o.roll_rate,
        pendulum_rate: o.pendulum_rate,
        load_transfer_ratio: o.load_transfer_ratio,
        wheel_lift: o.wheel_lift as i32,
        slosh_frequency: o.slosh_frequency,
        valid: o.valid as i32,
    }
}

/// Fills `out` with the default parameters: vehicle mode, tank T3, the paper's truck, water.
#[no_mangle]
pub extern "C" fn tanker_params_default(out: *mut TankerParams) -> TankerStatus {
    guard(|| {
        if out.is_null() {
            return null("out");
        }
        // SAFETY: checked non-NULL; the caller owns writable storage for one TankerParams.
        unsafe { out.write(TankerParams::from_config(&ModelConfig::default())) };
        TankerStatus::TankerOk
    })
}

/// Fills `out` with the default parameters and the tank section of a paper tank T1..T5.
#[no_mangle]
pub extern "C" fn tanker_params_tank(tank: i32, out: *mut TankerParams) -> TankerStatus {
    guard(|| {
        if out.is_null() {
            return null("out");
        }
        let Some(preset) = TankPreset::from_code(tank) else {
            let e = code_error("tank", tank, &TankPreset::codes_text());
            set_thread_error(&e.to_string());
            return status_of(&e);
        };
        let config = ModelConfig {
            tank: preset.section(),
            ..ModelConfig::default()
        };
        // SAFETY: checked non-NULL.
        unsafe { out.write(TankerParams::from_config(&config)) };
        TankerStatus::TankerOk
    })
}

/// The preset of a TankerPreset value, or the error naming the values.
fn preset_of(preset: i32) -> Result<Preset, crate::Error> {
    Preset::from_code(preset).ok_or_else(|| code_error("preset", preset, &Preset::codes_text()))
}

/// Fills `out` with the default parameters and the truck of a preset (TankerPreset value): the
/// truck's fields are the preset's, everything else (tank T3 of 5.3 m, water, vehicle mode) the
/// defaults of tanker_params_default(). Fields set after the call override the preset's.
#[no_mangle]
pub extern "C" fn tanker_params_preset(preset: i32, out: *mut TankerParams) -> TankerStatus {
    guard(|| {
        if out.is_null() {
            return null("out");
        }
        let p = match preset_of(preset) {
            Ok(p) => p,
            Err(e) => {
                set_thread_error(&e.to_string());
                return status_of(&e);
            }
        };
        let config = ModelConfig {
            truck: p.truck(),
            ..ModelConfig::default()
        };
        // SAFETY: checked non-NULL.
        unsafe { out.write(TankerParams::from_config(&config)) };
        TankerStatus::TankerOk
    })
}

/// Fills `out` with the default inputs: steer 0, a_y 0, fill 0.6.
#[no_mangle]
pub extern "C" fn tanker_inputs_default(out: *mut TankerInputs) -> TankerStatus {
    guard(|| {
        if out.is_null() {
            return null("out");
        }
        let d = Inputs::default();
        // SAFETY: checked non-NULL.
        unsafe {
            out.write(TankerInputs {
                steer: d.steer,
                a_y: d.a_y,
                fill: d.fill,
            })
        };
        TankerStatus::TankerOk
    })
}

/// Creates a model at time 0, at rest, with `params` and initial `inputs` (NULL: the defaults).
/// On success `*out` holds a handle to free with tanker_model_free(); on error `*out` is NULL and
/// tanker_last_error() says why.
#[no_mangle]
pub extern "C" fn tanker_model_new(
    params: *const TankerParams,
    inputs: *const TankerInputs,
    out: *mut *mut TankerModel,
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
        let config = match TankerParams::to_config(params) {
            Ok(c) => c,
            Err(e) => {
                set_thread_error(&e.to_string());
                return status_of(&e);
            }
        };
        let u = if inputs.is_null() {
            Inputs::default()
        } else {
            // SAFETY: non-NULL; plain data.
            inputs_of(unsafe { &*inputs })
        };
        match Model::with_inputs(config, u) {
            Ok(model) => {
                let mut h = Box::new(TankerModel {
                    model,
                    error: CString::default(),
                    warnings: Warnings::default(),
                });
                for b in config.warnings() {
                    h.warnings.warn("", Some(b));
                }
                h.warn_inputs_and_validity();
                // SAFETY: checked non-NULL.
                unsafe { out.write(Box::into_raw(h)) };
                TankerStatus::TankerOk
            }
            Err(e @ crate::Error::NonFiniteOutput { .. }) => {
                set_thread_error(&format!("params: {e} (a dimension or mass too large?)"));
                status_of(&e)
            }
            Err(e) => {
                set_thread_error(&e.to_string());
                status_of(&e)
            }
        }
    })
}

fn with_model(
    model: *mut TankerModel,
    f: impl FnOnce(&mut TankerModel) -> Result<(), crate::Error>,
) -> TankerStatus {
    guard(|| {
        if model.is_null() {
            return null("model");
        }
        // SAFETY: non-NULL handle from tanker_model_new, not yet freed (caller's contract).
        let h = unsafe { &mut *model };
        match f(h) {
            Ok(()) => TankerStatus::TankerOk,
            Err(e) => {
                let msg = e.to_string();
                set_thread_error(&msg);
                h.error = CString::new(msg).unwrap_or_default();
                status_of(&e)
            }
        }
    })
}

/// Sets `inputs`, advances the model by `dt` [s] and writes the outputs at the new time to `out`
/// (may be NULL). On error the model keeps its last good state.
#[no_mangle]
pub extern "C" fn tanker_model_step(
    model: *mut TankerModel,
    dt: f64,
    inputs: *const TankerInputs,
    out: *mut TankerOutputs,
) -> TankerStatus {
    if inputs.is_null() {
        return guard(|| null("inputs"));
    }
    with_model(model, |h| {
        let before = h.model.snapshot();
        // SAFETY: non-NULL; plain data.
        let u = inputs_of(unsafe { &*inputs });
        h.model.set_inputs(u)?;
        if let Err(e) = h.model.step(dt) {
            // Restore the inputs too: nothing of a failed call remains.
            h.model
                .set_state(&before)
                .expect("a snapshot of a valid model is valid");
            return Err(e);
        }
        h.warn_inputs_and_validity();
        let o = h.model.outputs();
        if !out.is_null() {
            // SAFETY: non-NULL.
            unsafe { out.write(outputs_of(h.model.time(), &o)) };
        }
        Ok(())
    })
}

/// Writes the outputs at the current time to `out`.
#[no_mangle]
pub extern "C" fn tanker_model_outputs(
    model: *const TankerModel,
    out: *mut TankerOutputs,
) -> TankerStatus {
    guard(|| {
        if model.is_null() {
            return null("model");
        }
        if out.is_null() {
            return null("out");
        }
        // SAFETY: non-NULL handle from tanker_model_new, non-NULL output.
        let m = unsafe { &(*model).model };
        unsafe { out.write(outputs_of(m.time(), &m.outputs())) };
        TankerStatus::TankerOk
    })
}

/// Returns the model to time 0 at rest (parameters and inputs kept).
#[no_mangle]
pub extern "C" fn tanker_model_reset(model: *mut TankerModel) -> TankerStatus {
    with_model(model, |h| {
        h.model.reset();
        Ok(())
    })
}

/// Frees a model; NULL is ignored.
#[no_mangle]
pub extern "C" fn tanker_model_free(model: *mut TankerModel) {
    free_handle(model)
}

/// The message of the model's last error ("" if none); valid until the next call on that model.
/// NULL model: returns the thread's last error.
#[no_mangle]
pub extern "C" fn tanker_model_last_error(model: *const TankerModel) -> *const c_char {
    if model.is_null() {
        return tanker_last_error();
    }
    // SAFETY: non-NULL handle.
    unsafe { (*model).error.as_ptr() }
}

/// The model's last warning ("" if none): a value past a warning limit of docs/limits.md (tank
/// wider than road vehicles, speed, mass ratio, road-wheel angle, prescribed a_y), or the moment the
/// model left its range of validity (output `valid` = 0) and why. Each limit is reported once per
/// model; valid until the next call on that model. NULL model: "".
#[no_mangle]
pub extern "C" fn tanker_model_last_warning(model: *const TankerModel) -> *const c_char {
    if model.is_null() {
        return c"".as_ptr();
    }
    // SAFETY: non-NULL handle from tanker_model_new, not yet freed (caller's contract).
    unsafe { (*model).warnings.warning.as_ptr() }
}

/// The message of the calling thread's last error ("" if none), for calls without a handle;
/// valid until the thread's next failing call.
#[no_mangle]
pub extern "C" fn tanker_last_error() -> *const c_char {
    LAST_ERROR.with(|e| e.borrow().as_ptr())
}

/// Trammel-pendulum parameters for a tank of semi-axes `a`, `b` [m], `length` [m], liquid `density`
/// [kg/m^3] at volume fraction `fill`, from `source` (a TankerPendulumSource value).
#[no_mangle]
pub extern "C" fn tanker_pendulum(
    a: f64,
    b: f64,
    length: f64,
    density: f64,
    fill: f64,
    source: i32,
    out: *mut TankerPendulum,
) -> TankerStatus {
    guard(|| {
        if out.is_null() {
            return null("out");
        }
        let r = (|| -> Result<PendulumParams, crate::Error> {
            let source = source_of(source)?;
            let sec = TankSection::new(a, b)?;
            crate::params::check_positive("tank_length", length)?;
            crate::params::check_positive("liquid_density", density)?;
            Ok(PendulumParams::new(
                sec,
                length,
                density,
                fill,
                source,
                LiquidModel::Sloshing,
            )?)
        })();
        match r {
            Ok(p) => {
                // SAFETY: checked non-NULL.
                unsafe {
                    out.write(TankerPendulum {
                        mass: p.mass,
                        pendulum_mass: p.pendulum_mass,
                        fixed_mass: p.fixed_mass,
                        a_p: p.a_p,
                        b_p: p.b_p,
                        h_f: p.h_f,
                        frequency_hz: p.frequency_hz(),
                        height_fraction: p.level.height_fraction,
                        extrapolated: p.extrapolated as i32,
                    })
                };
                TankerStatus::TankerOk
            }
            Err(e) => {
                set_thread_error(&e.to_string());
                status_of(&e)
            }
        }
    })
}

/// The tractor tank-semitrailer of the quasi-static model (docs/model.md section 3; * values are
/// assumptions, see there). Fill with tanker_semitrailer_default().
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TankerSemitrailerParams {
    /// Suspension roll stiffness, tractor steer axle [N m/rad].
    pub k_f1: f64,
    /// Suspension roll stiffness, tractor drive axle [N m/rad].
    pub k_f2: f64,
    /// Suspension roll stiffness, trailer axle group [N m/rad].
    pub k_f3: f64,
    /// Tyre roll stiffness, axle 1 [N m/rad].
    pub k_t1: f64,
    /// Tyre roll stiffness, axle 2 [N m/rad].
    pub k_t2: f64,
    /// Tyre roll stiffness, axle 3 [N m/rad].
    pub k_t3: f64,
    /// Torsional stiffness of the tractor frame [N m/rad].
    pub k_tr: f64,
    /// Roll stiffness of the fifth-wheel coupling [N m/rad].
    pub k_c: f64,
    /// Roll centre above the unsprung CG, axle 1 [m].
    pub z_u1: f64,
    /// Roll centre above the unsprung CG, axle 2 [m].
    pub z_u2: f64,
    /// Roll centre above the unsprung CG, axle 3 [m].
    pub z_u3: f64,
    /// Tractor front sprung CG above roll centre 1 [m].
    pub z_r1: f64,
    /// Tractor rear sprung CG above roll centre 2 [m].
    pub z_r2: f64,
    /// Trailer tare sprung CG above roll centre 3 [m].
    pub z_r3: f64,
    /// Unsprung CG (tyre) height, axle 1 [m].
    pub r_t1: f64,
    /// Unsprung CG (tyre) height, axle 2 [m].
    pub r_t2: f64,
    /// Unsprung CG (tyre) height, axle 3 [m].
    pub r_t3: f64,
    /// Fifth-wheel (kingpin) height above ground [m].
    pub h_5: f64,
    /// Track width, axle 1 [m].
    pub t_1: f64,
    /// Track width, axle 2 [m].
    pub t_2: f64,
    /// Track width, axle 3 [m].
    pub t_3: f64,
    /// Height of the tank bottom above ground [m].
    pub tank_bottom: f64,
    /// Tractor sprung mass on the front axle [kg].
    pub m_f: f64,
    /// Tractor sprung mass on the rear axle [kg].
    pub m_r: f64,
    /// Unsprung mass, axle 1 [kg].
    pub m_u1: f64,
    /// Unsprung mass, axle 2 [kg].
    pub m_u2: f64,
    /// Unsprung mass, axle 3 [kg].
    pub m_u3: f64,
    /// Trailer tare sprung mass [kg].
    pub m_t: f64,
    /// Share of the trailer tare weight on the kingpin [-].
    pub kappa_t: f64,
    /// Share of the kingpin load carried by the tractor steer axle [-].
    pub kappa_fr: f64,
    /// Tank length [m].
    pub tank_length: f64,
    /// Relative volumes (= lengths) of the four compartments, front to rear [-].
    pub compartment_volumes: [f64; 4],
    /// Longitudinal centres of the compartments behind the kingpin [m].
    pub compartment_centres: [f64; 4],
    /// Trailer axle group behind the kingpin [m].
    pub axle_group_distance: f64,
    /// Liquid density [kg/m^3].
    pub liquid_density: f64,
}

/// Builds a `$to` from the same-named fields of `$from` (the two semitrailer structs).
macro_rules! semitrailer_fields {
    ($from:expr => $to:ident) => {{
        let f = $from;
        $to {
            k_f1: f.k_f1,
            k_f2: f.k_f2,
            k_f3: f.k_f3,
            k_t1: f.k_t1,
            k_t2: f.k_t2,
            k_t3: f.k_t3,
            k_tr: f.k_tr,
            k_c: f.k_c,
            z_u1: f.z_u1,
            z_u2: f.z_u2,
            z_u3: f.z_u3,
            z_r1: f.z_r1,
            z_r2: f.z_r2,
            z_r3: f.z_r3,
            r_t1: f.r_t1,
            r_t2: f.r_t2,
            r_t3: f.r_t3,
            h_5: f.h_5,
            t_1: f.t_1,
            t_2: f.t_2,
            t_3: f.t_3,
            tank_bottom: f.tank_bottom,
            m_f: f.m_f,
            m_r: f.m_r,
            m_u1: f.m_u1,
            m_u2: f.m_u2,
            m_u3: f.m_u3,
            m_t: f.m_t,
            kappa_t: f.kappa_t,
            kappa_fr: f.kappa_fr,
            tank_length: f.tank_length,
            compartment_volumes: f.compartment_volumes,
            compartment_centres: f.compartment_centres,
            axle_group_distance: f.axle_group_distance,
            liquid_density: f.liquid_density,
        }
    }};
}

/// Method of a quasi-static threshold.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TankerThresholdMethod {
    /// The ordinary truck: the same mass rigid at the static liquid centroid.
    TankerMethodOrdinary = 1,
    /// Quasi-static: the liquid centroid follows the tilted free surface (eqs 9-12).
    TankerMethodQuasiStatic = 2,
    /// Improved quasi-static: with the amplification coefficients (eqs 16-22).
    TankerMethodImproved = 3,
}

/// Largest number of lift-off / landing events reported in a TankerThreshold.
pub const TANKER_MAX_LIFT_EVENTS: usize = 8;

/// A quasi-static rollover threshold and how the equilibrium path got there.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TankerThreshold {
    /// Rollover threshold [g]: the largest a_y on the path up to axles 2 and 3 both lifted.
    pub a_y: f64,
    /// 1 when axles 2 and 3 both lifted on the traced path, else 0.
    pub both_lifted: i32,
    /// 1 when a_y peaked before axles 2 and 3 had both lifted (the threshold is that peak).
    pub peaked: i32,
    /// Roll angles at the threshold: sprung th_s1..th_s3, unsprung th_u1..th_u3 [rad].
    pub roll: [f64; 6],
    /// Number of lift-off and landing events on the path (may exceed TANKER_MAX_LIFT_EVENTS).
    pub lift_events: i32,
    /// Axle (1, 2, 3) of the first TANKER_MAX_LIFT_EVENTS events; positive lift-off, negative landing.
    pub lift_axle: [i32; TANKER_MAX_LIFT_EVENTS],
    /// Lateral acceleration at those events [g].
    pub lift_a_y: [f64; TANKER_MAX_LIFT_EVENTS],
    /// Rigid-vehicle limit T / (2 h) of the same loads [g].
    pub rigid_limit: f64,
    /// 1 when a roll angle exceeds 0.2 rad at the threshold (small-angle terms no longer hold).
    pub warn_large_roll: i32,
    /// 1 when the cap on the lateral centroid shift is active (improved method).
    pub warn_centroid_cap: i32,
    /// 1 when the amplification coefficients were clamped to their fitted box (improved method).
    pub warn_amplification_clamped: i32,
}

/// Fills `out` with the default tractor tank-semitrailer (docs/model.md section 3).
#[no_mangle]
pub extern "C" fn tanker_semitrailer_default(out: *mut TankerSemitrailerParams) -> TankerStatus {
    guard(|| {
        if out.is_null() {
            return null("out");
        }
        let d = SemitrailerParams::default();
        // SAFETY: checked non-NULL.
        unsafe { out.write(semitrailer_fields!(d => TankerSemitrailerParams)) };
        TankerStatus::TankerOk
    })
}

/// Quasi-static rollover threshold of the tractor tank-semitrailer `params` with paper tank `tank`
/// (1..5 = T1..T5), all compartments at volume fraction `fill`, by `method` (a
/// TankerThresholdMethod value); `paper_centroid` nonzero uses the paper's eq (8) centroid instead of
/// the exact one.
#[no_mangle]
pub extern "C" fn tanker_threshold(
    params: *const TankerSemitrailerParams,
    tank: i32,
    fill: f64,
    method: i32,
    paper_centroid: i32,
    out: *mut TankerThreshold,
) -> TankerStatus {
    guard(|| {
        if params.is_null() {
            return null("params");
        }
        if out.is_null() {
            return null("out");
        }
        let result = (|| -> Result<TankerThreshold, crate::Error> {
            let tank = TankPreset::from_code(tank)
                .ok_or_else(|| code_error("tank", tank, &TankPreset::codes_text()))?;
            let method = Method::from_code(method)
                .ok_or_else(|| code_error("method", method, &Method::codes_text()))?;
            // SAFETY: non-NULL; plain data.
            let p = unsafe { &*params };
            let vehicle = semitrailer_fields!(p => SemitrailerParams);
            let mut scenario = Scenario::new(vehicle, tank, fill, method);
            if paper_centroid != 0 {
                scenario.centroid = CentroidMethod::PaperEq8;
            }
            let th = scenario.threshold()?;
            let rigid = scenario.rigid_threshold()?;
            let mut lift_axle = [0i32; TANKER_MAX_LIFT_EVENTS];
            let mut lift_a_y = [0.0; TANKER_MAX_LIFT_EVENTS];
            for (i, ev) in th
                .lift_sequence
                .iter()
                .take(TANKER_MAX_LIFT_EVENTS)
                .enumerate()
            {
                lift_axle[i] = if ev.lift {
                    ev.axle as i32
                } else {
                    -(ev.axle as i32)
                };
                lift_a_y[i] = ev.a_y;
            }
            Ok(TankerThreshold {
                a_y: th.a_y,
                both_lifted: th.a_y_both_lifted.is_some() as i32,
                peaked: th.peaked as i32,
                roll: th.at.roll,
                lift_events: th.lift_sequence.len().min(i32::MAX as usize) as i32,
                lift_axle,
                lift_a_y,
                rigid_limit: rigid,
                warn_large_roll: th.warnings.large_roll as i32,
                warn_centroid_cap: th.warnings.y_cap_active as i32,
                warn_amplification_clamped: th.warnings.amplification_clamped as i32,
            })
        })();
        write_result(out, result)
    })
}

/// The tractor-semitrailer's tilt-table result (tanker_semitrailer_tilt; docs/model.md section
/// 11.3): section 3's quasi-static roll-plane model on the tilted table, linear in the roll angles
/// (its quasi-static answer, not the exact trigonometry of the single unit's tanker_tilt).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TankerSemitrailerTilt {
    /// The table's angle where the vehicle rolls over (axles 2 and 3 both lifted, or an earlier
    /// peak of section 3's a_y) [rad].
    pub angle: f64,
    /// tan(angle) [-]: the lateral acceleration in g that the table stands for quasi-statically.
    pub tan_tilt: f64,
    /// The axle (1, 2, 3) that lifts first, 0 when none lifts before the roll-over.
    pub first_lift_axle: i32,
    /// The table's angle at that first lift [rad] (NaN when none).
    pub first_lift_angle: f64,
    /// The axle whose lift completed axles 2 and 3 at `angle`, 0 when a_y peaked earlier or
    /// they never both lifted.
    pub last_lift_axle: i32,
    /// 1 for each axle (1..3) whose inner wheels are lifted at `angle`.
    pub lifted: [i32; 3],
    /// 1 when section 3's a_y peaked before axles 2 and 3 had both lifted (the roll-over is there).
    pub peaked: i32,
    /// Roll angles relative to the table at `angle`: sprung th_s1..th_s3, unsprung th_u1..th_u3 [rad].
    pub roll: [f64; 6],
    /// Section 3's steady-turn threshold of the same vehicle and loading (level road) [g].
    pub steady_turn: f64,
    /// Height of the whole vehicle's centre of gravity at rest above the road [m].
    pub cg_height: f64,
    /// The rigid vehicle's T / (2 h) of the same loads, for comparison [-].
    pub rigid_t_over_2h: f64,
    /// 1 when nothing limits the answer, else 0 (then the angle is an estimate): section 3's
    /// warnings at the angle (e.g. a roll above 0.2 rad), a path on which axles 2 and 3 never
    /// both lifted, broken parameter limits.
    pub valid: i32,
    /// The first of those reasons, NUL-terminated ("" when valid).
    pub invalid_reason: [c_char; TANKER_REASON_LEN],
}

/// The tilt-table test (SAE J2180, ISO 16333, UN ECE R111) of the tractor tank-semitrailer
/// `params` with paper tank `tank` (1..5 = T1..T5), all compartments at volume fraction `fill`,
/// through section 3's quasi-static model: on a plane tilted by th its equations are section 3's
/// steady turn at a_y = tan(th) with every roll stiffness divided by cos(th), and the angle is the
/// fixed point th = atan(A(th)) of that threshold A (to 1e-10 rad). `method` is a
/// TankerThresholdMethod value, ordinary (rigid liquid) or quasi-static (the improved method is
/// refused: its coefficients are peaks of sloshing in a turn); `paper_centroid` nonzero uses the
/// paper's eq (8) centroid. A fixed point that does not converge is refused naming "tilt angle".
#[no_mangle]
pub extern "C" fn tanker_semitrailer_tilt(
    params: *const TankerSemitrailerParams,
    tank: i32,
    fill: f64,
    method: i32,
    paper_centroid: i32,
    out: *mut TankerSemitrailerTilt,
) -> TankerStatus {
    guard(|| {
        if params.is_null() {
            return null("params");
        }
        if out.is_null() {
            return null("out");
        }
        let result = (|| -> Result<TankerSemitrailerTilt, crate::Error> {
            let tank = TankPreset::from_code(tank)
                .ok_or_else(|| code_error("tank", tank, &TankPreset::codes_text()))?;
            let method = Method::from_code(method)
                .ok_or_else(|| code_error("method", method, &Method::codes_text()))?;
            // SAFETY: non-NULL; plain data.
            let p = unsafe { &*params };
            let vehicle = semitrailer_fields!(p => SemitrailerParams);
            let mut scenario = Scenario::new(vehicle, tank, fill, method);
            if paper_centroid != 0 {
                scenario.centroid = CentroidMethod::PaperEq8;
            }
            let t = crate::rollover::tilt_table::semitrailer_tilt_table(&scenario)?;
            let validity = t.validity();
            let axle = |a: Option<usize>| a.map_or(0, |a| a as i32);
            Ok(TankerSemitrailerTilt {
                angle: t.angle,
                tan_tilt: t.tan_tilt(),
                first_lift_axle: axle(t.first_lift.map(|(a, _)| a)),
                first_lift_angle: t.first_lift.map_or(f64::NAN, |(_, th)| th),
                last_lift_axle: axle(t.last_lift_axle()),
                lifted: t.threshold.at.lifted.map(i32::from),
                peaked: i32::from(t.threshold.peaked),
                roll: t.threshold.at.roll,
                steady_turn: t.steady_turn,
                cg_height: t.cg_height,
                rigid_t_over_2h: t.rigid_t_over_2h,
                valid: i32::from(validity.is_empty()),
                invalid_reason: reason_buffer(validity.first().map_or("", String::as_str)),
            })
        })();
        write_result(out, result)
    })
}

// ---------------------------------------------------------------------------------------------
// The tractor tank-semitrailer in motion (docs/model.md section 8).

/// Yaw-plane, inertia and damping data of the tractor-semitrailer (docs/model.md section 8.7).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TankerYawPlaneParams {
    /// Tractor wheelbase L_1 [m].
    pub tractor_wheelbase: f64,
    /// Cornering stiffness of the axle groups 1..3 [N/rad].
    pub cornering_stiffness: [f64; 3],
    /// Yaw inertia of the whole tractor about its centre of mass [kg m^2].
    pub tractor_yaw_inertia: f64,
    /// Roll inertia of the tractor's sprung mass about its centre of mass [kg m^2].
    pub tractor_roll_inertia: f64,
    /// Yaw inertia of the semitrailer tare about its centre of mass [kg m^2].
    pub trailer_yaw_inertia: f64,
    /// Roll inertia of the semitrailer tare about its centre of mass [kg m^2].
    pub trailer_roll_inertia: f64,
    /// Roll inertia of each axle group about its centre [kg m^2].
    pub unsprung_roll_inertia: [f64; 3],
    /// Suspension roll damping per axle group [N m s/rad].
    pub suspension_damping: [f64; 3],
    /// Tyre roll damping per axle group [N m s/rad].
    pub tyre_damping: [f64; 3],
}

/// Parameters of the articulated model. Fill with tanker_articulated_params_default().
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TankerArticulatedParams {
    /// Operating mode (TankerMode value).
    pub mode: i32,
    /// Tank horizontal semi-axis a [m].
    pub tank_half_width: f64,
    /// Tank vertical semi-axis b [m].
    pub tank_half_height: f64,
    /// Nonzero: rigid cargo (section 3's ordinary truck).
    pub rigid_liquid: i32,
    /// Source of the pendulum parameters (TankerPendulumSource value).
    pub pendulum_source: i32,
    /// Slosh damping ratio zeta [-].
    pub slosh_damping_ratio: f64,
    /// Forward speed V [m/s] (vehicle mode).
    pub speed: f64,
    /// Road-wheel angle = steer / steering_ratio [-]. Default 1: `steer` is the road-wheel angle
    /// itself (the FMU's and tanker_params_default()'s convention), where `tanker simulate` takes a
    /// steering-wheel angle with `--steering-ratio` 20; set 20 to drive it with a steering-wheel
    /// angle.
    pub steering_ratio: f64,
    /// Integrator relative tolerance [-]. Unused by the articulated model's default stepper (the
    /// fixed-step exponential ETDRK4 of docs/model.md section 8.8, which has no error control);
    /// it applies to the single unit and to the adaptive stepper of the Rust core.
    pub solver_tolerance: f64,
    /// Largest internal integrator step [s]: the exponential stepper takes internal steps of at
    /// most min(this, 1 ms) (docs/model.md section 8.8).
    pub solver_max_step: f64,
    /// The roll plane (section 3's parameters; tank length, compartments and density included).
    pub roll: TankerSemitrailerParams,
    /// The yaw-plane data.
    pub yaw: TankerYawPlaneParams,
}

/// Inputs of the articulated model, held constant over one step.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TankerArticulatedInputs {
    /// Steer input [rad] (vehicle mode).
    pub steer: f64,
    /// Prescribed lateral acceleration [m/s^2] (roll-plane and tank modes).
    pub a_y: f64,
    /// Volume fraction of each compartment, front to rear [-].
    pub fills: [f64; 4],
}

/// Outputs of the articulated model at its current time.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TankerArticulatedOutputs {
    /// Model time [s].
    pub time: f64,
    /// Semitrailer sprung roll th_s3 [rad].
    pub roll_angle: f64,
    /// Sprung roll th_s1..th_s3 [rad].
    pub roll_angles: [f64; 3],
    /// Unsprung roll th_u1..th_u3 [rad].
    pub unsprung_roll_angles: [f64; 3],
    /// Load-transfer ratio per axle group [-].
    pub load_transfer_ratios: [f64; 3],
    /// The axle load-transfer ratio of largest magnitude [-].
    pub load_transfer_ratio: f64,
    /// Articulation angle [rad].
    pub articulation_angle: f64,
    /// Semitrailer lateral acceleration at its centre of mass [m/s^2].
    pub trailer_lateral_acceleration: f64,
    /// Semitrailer yaw rate [rad/s].
    pub trailer_yaw_rate: f64,
    /// Tractor lateral acceleration [m/s^2].
    pub lateral_acceleration: f64,
    /// Tractor yaw rate [rad/s].
    pub yaw_rate: f64,
    /// Tractor sideslip [rad].
    pub sideslip: f64,
    /// Pendulum angle per compartment [rad].
    pub pendulum_angles: [f64; 4],
    /// Lateral force of all liquid on the tank [N].
    pub slosh_force: f64,
    /// Roll moment of all liquid about the tank's lowest point [N m].
    pub slosh_moment: f64,
    /// 1 when some axle's inner wheels lifted, else 0.
    pub wheel_lift: i32,
    /// Per axle group (tractor steer axle, tractor drive axles, semitrailer axles): 1 when its
    /// inner wheels lifted (abs(load_transfer_ratios[i]) >= 1), else 0.
    pub lifted: [i32; 3],
    /// 1 while the model is inside its range of validity, 0 while a wheel is lifted or a sprung
    /// roll, compartment pendulum or axle slip angle is past its limit (docs/limits.md: the single
    /// unit's meaning for every body and compartment; the reason is in
    /// tanker_articulated_last_warning()). Results past that point are not physical.
    pub valid: i32,
}

/// An opaque articulated model.
pub struct TankerArticulatedModel {
    model: crate::articulated::Model,
    error: CString,
    warnings: Warnings,
}

impl TankerArticulatedModel {
    /// Warns once of what the current inputs and outputs break (after a change or a step).
    fn warn_inputs_and_validity(&mut self) {
        let u = self.model.inputs();
        self.warnings.warn_input_and_validity(
            self.model.config().input_warning(u.steer, u.a_y),
            self.model.time(),
            self.model.outputs().invalid,
        );
    }
}

fn articulated_config_of(
    p: &TankerArticulatedParams,
) -> Result<crate::articulated::ArticulatedConfig, crate::Error> {
    use crate::articulated::{ArticulatedConfig, ArticulatedParams};
    let mode =
        Mode::from_code(p.mode).ok_or_else(|| code_error("mode", p.mode, &Mode::codes_text()))?;
    let r = &p.roll;
    let y = &p.yaw;
    let config = ArticulatedConfig {
        mode,
        tank: TankSection {
            a: p.tank_half_width,
            b: p.tank_half_height,
        },
        liquid: if p.rigid_liquid != 0 {
            LiquidModel::Rigid
        } else {
            LiquidModel::Sloshing
        },
        pendulum_source: source_of(p.pendulum_source)?,
        slosh_damping_ratio: p.slosh_damping_ratio,
        speed: p.speed,
        steering_ratio: p.steering_ratio,
        vehicle: ArticulatedParams {
            roll: semitrailer_fields!(r => SemitrailerParams),
            yaw: yaw_plane_of(y),
        },
        solver: SolverSettings {
            tolerance: p.solver_tolerance,
            max_step: p.solver_max_step,
            ..SolverSettings::default()
        },
        ..ArticulatedConfig::default()
    };
    // The model validates it (and refuses non-finite outputs) when it is built.
    Ok(config)
}

fn articulated_inputs_of(i: &TankerArticulatedInputs) -> crate::articulated::Inputs {
    crate::articulated::Inputs {
        steer: i.steer,
        a_y: i.a_y,
        fills: i.fills,
    }
}

fn articulated_outputs_of(time: f64, o: &crate::articulated::Outputs) -> TankerArticulatedOutputs {
    TankerArticulatedOutputs {
        time,
        roll_angle: o.roll_angle,
        roll_angles: o.roll_angles,
        unsprung_roll_angles: o.unsprung_roll_angles,
        load_transfer_ratios: o.load_transfer_ratios,
        load_transfer_ratio: o.load_transfer_ratio,
        articulation_angle: o.articulation_angle,
        trailer_lateral_acceleration: o.trailer_lateral_acceleration,
        trailer_yaw_rate: o.trailer_yaw_rate,
        lateral_acceleration: o.lateral_acceleration,
        yaw_rate: o.yaw_rate,
        sideslip: o.sideslip,
        pendulum_angles: o.pendulum_angles,
        slosh_force: o.slosh_force,
        slosh_moment: o.slosh_moment,
        wheel_lift: o.wheel_lift as i32,
        lifted: o
            .load_transfer_ratios
            .map(|r| crate::vehicle::wheel_lifts(r) as i32),
        valid: o.valid as i32,
    }
}

/// Fills `out` with the default articulated model: vehicle mode, tank T3, sloshing cargo, paper
/// pendulum, 20 m/s, section 3's vehicle and the published yaw-plane data (docs/model.md 8.7).
#[no_mangle]
pub extern "C" fn tanker_articulated_params_default(
    out: *mut TankerArticulatedParams,
) -> TankerStatus {
    guard(|| {
        if out.is_null() {
            return null("out");
        }
        let p = articulated_params_of(&crate::articulated::ArticulatedConfig::default());
        // SAFETY: checked non-NULL.
        unsafe { out.write(p) };
        TankerStatus::TankerOk
    })
}

/// Fills `out` with the default articulated model on the vehicle of a preset (TankerPreset
/// value): `roll` and `yaw` are `ArticulatedParams::preset`'s (the typical semitrailer carries
/// its petrol, roll.liquid_density = 745 kg/m^3), everything else the defaults of
/// tanker_articulated_params_default(). Fields set after the call override the preset's.
#[no_mangle]
pub extern "C" fn tanker_articulated_params_preset(
    preset: i32,
    out: *mut TankerArticulatedParams,
) -> TankerStatus {
    guard(|| {
        if out.is_null() {
            return null("out");
        }
        let p = match preset_of(preset) {
            Ok(p) => p,
            Err(e) => {
                set_thread_error(&e.to_string());
                return status_of(&e);
            }
        };
        let c = crate::articulated::ArticulatedConfig {
            vehicle: crate::articulated::ArticulatedParams::preset(p),
            ..crate::articulated::ArticulatedConfig::default()
        };
        // SAFETY: checked non-NULL.
        unsafe { out.write(articulated_params_of(&c)) };
        TankerStatus::TankerOk
    })
}

/// The C parameters of an articulated configuration in the default mode, cargo and pendulum.
fn articulated_params_of(c: &crate::articulated::ArticulatedConfig) -> TankerArticulatedParams {
    let r = c.vehicle.roll;
    let y = c.vehicle.yaw;
    TankerArticulatedParams {
        mode: 1,
        tank_half_width: c.tank.a,
        tank_half_height: c.tank.b,
        rigid_liquid: 0,
        pendulum_source: 1,
        slosh_damping_ratio: c.slosh_damping_ratio,
        speed: c.speed,
        steering_ratio: c.steering_ratio,
        solver_tolerance: c.solver.tolerance,
        solver_max_step: c.solver.max_step,
        roll: semitrailer_fields!(r => TankerSemitrailerParams),
        yaw: c_yaw_plane_of(&y),
    }
}

/// Creates an articulated model at time 0, at rest, with `params` and initial `inputs` (NULL: every
/// compartment at 0.6, no steer). On success `*out` holds a handle to free with
/// tanker_articulated_free(); on error `*out` is NULL and tanker_last_error() says why.
#[no_mangle]
pub extern "C" fn tanker_articulated_new(
    params: *const TankerArticulatedParams,
    inputs: *const TankerArticulatedInputs,
    out: *mut *mut TankerArticulatedModel,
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
        // SAFETY: non-NULL; plain data (the enums are read as i32).
        let config = match articulated_config_of(unsafe { &*params }) {
            Ok(c) => c,
            Err(e) => {
                set_thread_error(&e.to_string());
                return status_of(&e);
            }
        };
        let u = if inputs.is_null() {
            crate::articulated::Inputs::default()
        } else {
            // SAFETY: non-NULL; plain data.
            articulated_inputs_of(unsafe { &*inputs })
        };
        match crate::articulated::Model::with_inputs(config, u) {
            Ok(model) => {
                let mut h = Box::new(TankerArticulatedModel {
                    model,
                    error: CString::default(),
                    warnings: Warnings::default(),
                });
                for b in config.warnings() {
                    h.warnings.warn("", Some(b));
                }
                h.warn_inputs_and_validity();
                // SAFETY: checked non-NULL.
                unsafe { out.write(Box::into_raw(h)) };
                TankerStatus::TankerOk
            }
            Err(e @ crate::Error::NonFiniteOutput { .. }) => {
                set_thread_error(&format!("params: {e} (a dimension or mass too large?)"));
                status_of(&e)
            }
            Err(e) => {
                set_thread_error(&e.to_string());
                status_of(&e)
            }
        }
    })
}

/// Sets `inputs`, advances the articulated model by `dt` [s] and writes the outputs at the new time
/// to `out` (may be NULL). On error the model keeps its last good state and inputs.
#[no_mangle]
pub extern "C" fn tanker_articulated_step(
    model: *mut TankerArticulatedModel,
    dt: f64,
    inputs: *const TankerArticulatedInputs,
    out: *mut TankerArticulatedOutputs,
) -> TankerStatus {
    guard(|| {
        if model.is_null() {
            return null("model");
        }
        if inputs.is_null() {
            return null("inputs");
        }
        // SAFETY: non-NULL handle from tanker_articulated_new, not yet freed (caller's contract).
        let h = unsafe { &mut *model };
        let before = h.model.snapshot();
        // SAFETY: non-NULL; plain data.
        let u = articulated_inputs_of(unsafe { &*inputs });
        // The core refuses a bad input and a step to a non-finite output and leaves the model
        // unchanged; the snapshot puts back the inputs of a call whose step failed.
        let result = h
            .model
            .set_inputs(u)
            .and_then(|()| h.model.step(dt).map(|_| ()));
        match result {
            Ok(()) => {
                h.warn_inputs_and_validity();
                if !out.is_null() {
                    // SAFETY: non-NULL.
                    unsafe {
                        out.write(articulated_outputs_of(h.model.time(), &h.model.outputs()))
                    };
                }
                TankerStatus::TankerOk
            }
            Err(e) => {
                h.model
                    .set_state(&before)
                    .expect("a snapshot of a valid model is valid");
                let msg = e.to_string();
                set_thread_error(&msg);
                h.error = CString::new(msg).unwrap_or_default();
                status_of(&e)
            }
        }
    })
}

/// Writes the articulated model's outputs at its current time to `out`.
#[no_mangle]
pub extern "C" fn tanker_articulated_outputs(
    model: *const TankerArticulatedModel,
    out: *mut TankerArticulatedOutputs,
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
        unsafe { out.write(articulated_outputs_of(m.time(), &m.outputs())) };
        TankerStatus::TankerOk
    })
}

/// The message of the articulated model's last error ("" if none). NULL model: the thread's last
/// error.
#[no_mangle]
pub extern "C" fn tanker_articulated_last_error(
    model: *const TankerArticulatedModel,
) -> *const c_char {
    if model.is_null() {
        return tanker_last_error();
    }
    // SAFETY: non-NULL handle.
    unsafe { (*model).error.as_ptr() }
}

/// The articulated model's last warning ("" if none): a value past a warning limit of
/// docs/limits.md with the tractor-semitrailer's own masses, tracks and tank (tank wider than road
/// vehicles, speed, liquid-to-empty-vehicle mass ratio, track width, empty mass, road-wheel angle,
/// prescribed a_y), or the moment the model left its range of validity (output `valid` = 0) and
/// why. Each limit is reported once per model; valid until the next call on that model. NULL
/// model: "".
#[no_mangle]
pub extern "C" fn tanker_articulated_last_warning(
    model: *const TankerArticulatedModel,
) -> *const c_char {
    if model.is_null() {
        return c"".as_ptr();
    }
    // SAFETY: non-NULL handle from tanker_articulated_new, not yet freed (caller's contract).
    unsafe { (*model).warnings.warning.as_ptr() }
}

/// Fills `out` with the articulated model's default inputs: steer 0, a_y 0, every compartment at
/// fill 0.6.
#[no_mangle]
pub extern "C" fn tanker_articulated_inputs_default(
    out: *mut TankerArticulatedInputs,
) -> TankerStatus {
    guard(|| {
        if out.is_null() {
            return null("out");
        }
        let d = crate::articulated::Inputs::default();
        // SAFETY: checked non-NULL.
        unsafe {
            out.write(TankerArticulatedInputs {
                steer: d.steer,
                a_y: d.a_y,
                fills: d.fills,
            })
        };
        TankerStatus::TankerOk
    })
}

/// Fills `out` with the default articulated model (tanker_articulated_params_default()) and the
/// tank section of a paper tank T1..T5 (TankerTank value).
#[no_mangle]
pub extern "C" fn tanker_articulated_params_tank(
    tank: i32,
    out: *mut TankerArticulatedParams,
) -> TankerStatus {
    guard(|| {
        if out.is_null() {
            return null("out");
        }
        let Some(preset) = TankPreset::from_code(tank) else {
            let e = code_error("tank", tank, &TankPreset::codes_text());
            set_thread_error(&e.to_string());
            return status_of(&e);
        };
        let c = crate::articulated::ArticulatedConfig {
            tank: preset.section(),
            ..crate::articulated::ArticulatedConfig::default()
        };
        // SAFETY: checked non-NULL.
        unsafe { out.write(articulated_params_of(&c)) };
        TankerStatus::TankerOk
    })
}

/// Sets the tractor-semitrailer's parameter `name` in `params.roll` or `params.yaw` to `value`, by
/// the name the FMU gives it (`"semitrailer.k_f3"`, `"tractor.m_f"`, `"tractor.wheelbase"`,
/// `"semitrailer.cornering_stiffness_3"`: the `tractor.*` and `semitrailer.*` parameters of
/// TankerSlosh.fmu, the same fields, README "C API"). A value outside the parameter's range
/// (finite; finite and positive; non-negative; in [0, 1]; or a track width of at most 4 m) or an
/// unknown name is an error naming it
/// (tanker_last_error()); `params` is then unchanged. The limits that tie several parameters (the
/// tank against the track, the tractor's yaw inertia against its axle masses) are checked by
/// tanker_articulated_new().
#[no_mangle]
pub extern "C" fn tanker_articulated_params_set(
    params: *mut TankerArticulatedParams,
    name: *const c_char,
    value: f64,
) -> TankerStatus {
    guard(|| {
        if params.is_null() {
            return null("params");
        }
        if name.is_null() {
            return null("name");
        }
        // SAFETY: non-NULL, NUL-terminated (caller's contract).
        let name = unsafe { std::ffi::CStr::from_ptr(name) }.to_string_lossy();
        // SAFETY: non-NULL; plain data.
        let p = unsafe { &mut *params };
        let mut roll = semitrailer_fields!(p.roll => SemitrailerParams);
        let mut yaw = yaw_plane_of(&p.yaw);
        let r = if let Some(f) = crate::quasi_static::ROLL_FIELDS
            .iter()
            .find(|f| f.name == name)
        {
            f.rule.check(f.name, value).map(|v| (f.set)(&mut roll, v))
        } else if let Some(f) = crate::articulated::YAW_FIELDS
            .iter()
            .find(|f| f.name == name)
        {
            f.rule.check(f.name, value).map(|v| (f.set)(&mut yaw, v))
        } else {
            Err(crate::params::ParamError::new(
                &name,
                value,
                "is no parameter of the tractor-semitrailer: must be one of the FMU's tractor.* and semitrailer.* (README, C API)",
            ))
        };
        match r {
            Ok(()) => {
                p.roll = semitrailer_fields!(roll => TankerSemitrailerParams);
                p.yaw = c_yaw_plane_of(&yaw);
                TankerStatus::TankerOk
            }
            Err(e) => {
                let e = crate::Error::from(e);
                set_thread_error(&e.to_string());
                status_of(&e)
            }
        }
    })
}

/// The core's yaw-plane data of the C struct.
fn yaw_plane_of(y: &TankerYawPlaneParams) -> crate::articulated::YawPlaneParams {
    crate::articulated::YawPlaneParams {
        tractor_wheelbase: y.tractor_wheelbase,
        cornering_stiffness: y.cornering_stiffness,
        tractor_yaw_inertia: y.tractor_yaw_inertia,
        tractor_roll_inertia: y.tractor_roll_inertia,
        trailer_yaw_inertia: y.trailer_yaw_inertia,
        trailer_roll_inertia: y.trailer_roll_inertia,
        unsprung_roll_inertia: y.unsprung_roll_inertia,
        suspension_damping: y.suspension_damping,
        tyre_damping: y.tyre_damping,
    }
}

/// The C struct of the core's yaw-plane data.
fn c_yaw_plane_of(y: &crate::articulated::YawPlaneParams) -> TankerYawPlaneParams {
    TankerYawPlaneParams {
        tractor_wheelbase: y.tractor_wheelbase,
        cornering_stiffness: y.cornering_stiffness,
        tractor_yaw_inertia: y.tractor_yaw_inertia,
        tractor_roll_inertia: y.tractor_roll_inertia,
        trailer_yaw_inertia: y.trailer_yaw_inertia,
        trailer_roll_inertia: y.trailer_roll_inertia,
        unsprung_roll_inertia: y.unsprung_roll_inertia,
        suspension_damping: y.suspension_damping,
        tyre_damping: y.tyre_damping,
    }
}

/// Frees an articulated model; NULL is ignored.
#[no_mangle]
pub extern "C" fn tanker_articulated_free(model: *mut TankerArticulatedModel) {
    free_handle(model)
}

/// The open-loop input signal of a manoeuvre (docs/model.md sections 5 and 9), for a C host that
/// drives the model itself. In the order of the arguments: manoeuvre `maneuver` (1 circle,
/// 2 serpentine, 3 step, 4 forced, 5 ramp-steer, 6 step-steer, 7 lane-change, 8 double-lane-change,
/// 9 fishhook), amplitude `amplitude` (a steering-wheel angle [rad]; the forced tank-mode signal
/// has its own amplitude 0.2 g), steer `frequency` [Hz] of the lane changes and `ramp_time` [s] of
/// the ramp steer (each ignored by the other manoeuvres), and the time `t` [s] at which the signal
/// is evaluated. Writes the value at `t` to `value` and the manoeuvre's duration [s] to `duration`
/// (may be NULL; 0 for the unending circle, serpentine, step and forced signals).
#[no_mangle]
pub extern "C" fn tanker_maneuver(
    maneuver: i32,
    amplitude: f64,
    frequency: f64,
    ramp_time: f64,
    t: f64,
    value: *mut f64,
    duration: *mut f64,
) -> TankerStatus {
    guard(|| {
        if value.is_null() {
            return null("value");
        }
        let r = (|| -> Result<(f64, f64), crate::Error> {
            let kind = ManeuverKind::from_code(maneuver)
                .ok_or_else(|| code_error("maneuver", maneuver, &ManeuverKind::codes_text()))?;
            let m = Maneuver {
                frequency,
                ramp_time,
                ..Maneuver::new(kind, amplitude)
            };
            m.check_mode(if kind == ManeuverKind::Forced {
                Mode::Tank
            } else {
                Mode::Vehicle
            })?;
            crate::params::check_finite("t", t)?;
            Ok((m.value(t), m.duration().unwrap_or(0.0)))
        })();
        match r {
            Ok((v, d)) => {
                // SAFETY: `value` checked non-NULL; `duration` written only when non-NULL.
                unsafe {
                    value.write(v);
                    if !duration.is_null() {
                        duration.write(d);
                    }
                }
                TankerStatus::TankerOk
            }
            Err(e) => {
                set_thread_error(&e.to_string());
                status_of(&e)
            }
        }
    })
}
