//! The C face of the tractor tank-semitrailer's quasi-static model (docs/model.md section 3):
//! its parameters, the thresholds of section 3 (`tanker_threshold`) and its tilt table (section
//! 11.3, `tanker_semitrailer_tilt`). The conventions are the module's; the helpers are the
//! parent's.

use super::*;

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

/// Section 3's scenario of the C arguments of tanker_threshold and tanker_semitrailer_tilt: the
/// vehicle `p`, paper tank code `tank`, volume fraction `fill`, TankerThresholdMethod code `method`
/// and the eq (8) centroid when `paper_centroid` is nonzero; a code out of range refused by name.
fn scenario_of(
    p: &TankerSemitrailerParams,
    tank: i32,
    fill: f64,
    method: i32,
    paper_centroid: i32,
) -> Result<Scenario, crate::Error> {
    let tank = TankPreset::from_code(tank)
        .ok_or_else(|| code_error("tank", tank, &TankPreset::codes_text()))?;
    let method = Method::from_code(method)
        .ok_or_else(|| code_error("method", method, &Method::codes_text()))?;
    let vehicle = semitrailer_fields!(p => SemitrailerParams);
    let mut scenario = Scenario::new(vehicle, tank, fill, method);
    if paper_centroid != 0 {
        scenario.centroid = CentroidMethod::PaperEq8;
    }
    Ok(scenario)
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
            // SAFETY: non-NULL; plain data.
            let scenario = scenario_of(unsafe { &*params }, tank, fill, method, paper_centroid)?;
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
            // SAFETY: non-NULL; plain data.
            let scenario = scenario_of(unsafe { &*params }, tank, fill, method, paper_centroid)?;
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
