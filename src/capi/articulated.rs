//! The C face of the tractor tank-semitrailer in motion (docs/model.md section 8): its yaw-plane
//! and roll-plane parameters, its tyres (linear or the Magic Formula, docs/model.md 11.4),
//! inputs, outputs and the `tanker_articulated_*` handle. The conventions are the module's; the
//! helpers are the parent's.

use super::*;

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
    /// Lateral tyre model of the axle groups (TankerTyres value: 1 linear, the default; 2 the
    /// Magic Formula per tyre at each side's load, docs/model.md 11.4), bilateral contact.
    pub tyres: i32,
    /// Road friction lambda_mu of the Magic Formula, in (0, 2] (1: the tyre data's dry road).
    pub road_friction: f64,
    /// Tyres per side of axle groups 1-3 (the Magic Formula's), 1 to 12 each (default 1, 4, 4).
    pub tyres_per_side: [u32; 3],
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
    /// 1 while some axle group is at its friction limit (Magic Formula tyres), else 0.
    pub sliding: i32,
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
        tyres: crate::articulated::AxleTyres {
            tyres: crate::tyre::Tyres::from_code(p.tyres)
                .ok_or_else(|| code_error("tyres", p.tyres, &crate::tyre::Tyres::codes_text()))?,
            road_friction: p.road_friction,
            tyres_per_side: p.tyres_per_side,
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

fn articulated_outputs_of(m: &crate::articulated::Model) -> TankerArticulatedOutputs {
    let (time, o) = (m.time(), &m.outputs());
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
        sliding: m.sliding() as i32,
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
        tyres: c.tyres.tyres.code(),
        road_friction: c.tyres.road_friction,
        tyres_per_side: c.tyres.tyres_per_side,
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
                    unsafe { out.write(articulated_outputs_of(&h.model)) };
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
        unsafe { out.write(articulated_outputs_of(m)) };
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
