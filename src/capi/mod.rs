//! C ABI of tanker-slosh: a thin face over the model core (docs/model.md sections 4-5 through
//! [`crate::Model`] and [`crate::PendulumParams`]). `include/tanker_slosh.h` is generated from this
//! module and its modules by concept (`load`, `lift`, `semitrailer`, `articulated`) by cbindgen;
//! their doc comments become the header's.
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
// The tractor tank-semitrailer's quasi-static model of section 3 (tanker_threshold, its tilt).
#[macro_use]
mod semitrailer;
pub use semitrailer::*;
// The tractor tank-semitrailer in motion of section 8 (tanker_articulated_*).
mod articulated;
pub use articulated::*;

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
