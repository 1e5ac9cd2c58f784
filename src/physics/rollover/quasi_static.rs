//! Quasi-static roll-plane rollover thresholds of the tractor tank-semitrailer (MODEL.md section 3;
//! paper eqs 9-22).
//!
//! Implements:
//! - the load bookkeeping (9): `W_5 = kappa_t W_t + kappa_L W_L` (changes with fill, kappa_L from the
//!   liquid's longitudinal centroid over four compartments 2:1:1:2), `W_fr = kappa_fr W_5`, one
//!   fifth-wheel height `h_5`;
//! - the sprung (10) and unsprung (11) roll equations in the consistent form of MODEL.md (errata item 8),
//!   i.e. the nonlinear system (12) with the liquid centroid depending on the trailer roll;
//! - wheel lift-off per axle with piecewise-linear continuation (the tyre moment of axle i is
//!   `min(k_ti th_ui, W_i T_i / 2)`, so a lifted axle lands again when its roll falls back);
//! - the equilibrium path with the trailer roll `th_s3` as the parameter, lift-offs located by root
//!   finding, the threshold (largest a_y up to the point where axles 2 and 3 have both lifted);
//! - the improved quasi-static method (eqs 16-22): amplification coefficients C_H, C_V, F_H, F_V as
//!   printed in MODEL.md, clamped to their fitted box and tapered to 1 above D = 0.8;
//! - the rigid-vehicle limit `T / (2 h)`.
//!
//! Units: lengths m, masses kg, stiffnesses N m/rad, angles rad, moments N m. Lateral acceleration is
//! in **g** (as in the paper) everywhere in this module. Sign convention of MODEL.md section 3: a_y,
//! roll angles and the lateral liquid shift are positive toward the outside of the turn.
//!
//! Solution method: at a given trailer roll the five equations of (10)-(11) other than the trailer
//! equation are linear in `(th_s1, th_s2, th_u1, th_u2, th_u3)` for fixed a_y; they are eliminated
//! exactly (5x5 solve per lift-off state), which leaves Newton in a_y alone (to 1e-12 relative),
//! warm-started from the path tangent. This is Newton on the full system (10)-(11) with the linear
//! rows satisfied exactly; [`Scenario::residual`] checks all six equations independently.

use serde::Deserialize;

use crate::params::{check_finite, check_fraction, check_non_negative, check_positive, ParamError};
use crate::tank::{height_fraction, CentroidMethod, Level, TankPreset, TankSection};
use crate::G;

/// Number of tank compartments (volumes 2:1:1:2 by default).
pub const N_COMPARTMENTS: usize = 4;
/// Volume fills of the default table: 0, 0.1, ..., 1.
pub const TABLE_FILLS: [f64; 11] = [0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0];
/// Roll angle [rad] above which the small-angle terms no longer hold (warning).
pub const ROLL_WARNING: f64 = 0.2;
/// Fitted box of the amplification coefficients: fill-height fraction D.
pub const FIT_FILL: (f64, f64) = (0.4, 0.8);
/// Fitted box of the amplification coefficients: lateral acceleration [g].
pub const FIT_ACCEL: (f64, f64) = (0.1, 0.4);
/// The path is traced up to this trailer roll [rad] at most.
pub const MAX_TRAILER_ROLL: f64 = 1.5;

/// The default tractor tank-semitrailer (MODEL.md section 3, Table 2; values marked * there are
/// assumptions). Every field can be overridden from a TOML or JSON file (unknown keys are rejected).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SemitrailerParams {
    /// Suspension roll stiffness, tractor steer axle k_f1 [N m/rad].
    pub k_f1: f64,
    /// Suspension roll stiffness, tractor drive axle k_f2 [N m/rad].
    pub k_f2: f64,
    /// Suspension roll stiffness, trailer axle group k_f3 [N m/rad].
    pub k_f3: f64,
    /// Tyre roll stiffness, axle 1 k_t1 [N m/rad].
    pub k_t1: f64,
    /// Tyre roll stiffness, axle 2 k_t2 [N m/rad].
    pub k_t2: f64,
    /// Tyre roll stiffness, axle 3 k_t3 [N m/rad].
    pub k_t3: f64,
    /// Torsional stiffness of the tractor frame k_tr [N m/rad].
    pub k_tr: f64,
    /// Roll stiffness of the fifth-wheel coupling k_c [N m/rad].
    pub k_c: f64,
    /// Roll centre above the unsprung CG, axle 1 z_u1 [m] (*).
    pub z_u1: f64,
    /// Roll centre above the unsprung CG, axle 2 z_u2 [m] (*).
    pub z_u2: f64,
    /// Roll centre above the unsprung CG, axle 3 z_u3 [m].
    pub z_u3: f64,
    /// Sprung CG of the tractor front share above roll centre 1, z_r1 [m] (*).
    pub z_r1: f64,
    /// Sprung CG of the tractor rear share above roll centre 2, z_r2 [m] (*).
    pub z_r2: f64,
    /// Trailer tare sprung CG above roll centre 3, z_r3 [m].
    pub z_r3: f64,
    /// Tyre (unsprung CG) height, axle 1 R_t1 [m] (*); h_rc1 = R_t1 + z_u1.
    pub r_t1: f64,
    /// Tyre (unsprung CG) height, axle 2 R_t2 [m] (*).
    pub r_t2: f64,
    /// Tyre (unsprung CG) height, axle 3 R_t3 [m] (*).
    pub r_t3: f64,
    /// Fifth-wheel (kingpin) height above ground h_5 [m] (*).
    pub h_5: f64,
    /// Track width, axle 1 T_1 [m] (*).
    pub t_1: f64,
    /// Track width, axle 2 T_2 [m] (*).
    pub t_2: f64,
    /// Track width, axle 3 T_3 [m] (*).
    pub t_3: f64,
    /// Height of the tank bottom above ground [m] (*).
    pub tank_bottom: f64,
    /// Tractor sprung mass carried by the front axle, W_f / g [kg] (*).
    pub m_f: f64,
    /// Tractor sprung mass carried by the rear axle, W_r / g [kg] (*).
    pub m_r: f64,
    /// Unsprung mass, axle 1 [kg] (*).
    pub m_u1: f64,
    /// Unsprung mass, axle 2 [kg] (*).
    pub m_u2: f64,
    /// Unsprung mass, axle 3 [kg] (*).
    pub m_u3: f64,
    /// Trailer tare sprung mass, W_t / g [kg] (*).
    pub m_t: f64,
    /// Share of the trailer tare weight carried by the kingpin kappa_t [-] (*).
    pub kappa_t: f64,
    /// Share of the kingpin load carried by the tractor steer axle kappa_fr [-] (*).
    pub kappa_fr: f64,
    /// Tank length [m].
    pub tank_length: f64,
    /// Relative volumes (= lengths) of the four compartments, front to rear [-].
    pub compartment_volumes: [f64; N_COMPARTMENTS],
    /// Longitudinal centres of the compartments behind the kingpin [m].
    pub compartment_centres: [f64; N_COMPARTMENTS],
    /// Distance of the trailer axle group behind the kingpin [m]; kappa_L = 1 - x_L / this.
    pub axle_group_distance: f64,
    /// Liquid density [kg/m^3].
    pub liquid_density: f64,
}

impl Default for SemitrailerParams {
    fn default() -> Self {
        Self {
            k_f1: 240e3,
            k_f2: 302e3,
            k_f3: 500e3,
            k_t1: 2737e3,
            k_t2: 2660e3,
            k_t3: 1773e3,
            k_tr: 100e3,
            k_c: 5000e3,
            z_u1: 0.2,
            z_u2: 0.25,
            z_u3: 0.1,
            z_r1: 0.6,
            z_r2: 0.5,
            z_r3: 0.3,
            r_t1: 0.5,
            r_t2: 0.5,
            r_t3: 0.5,
            h_5: 1.3,
            t_1: 2.04,
            t_2: 1.83,
            t_3: 1.83,
            tank_bottom: 1.2,
            m_f: 4300.0,
            m_r: 1300.0,
            m_u1: 700.0,
            m_u2: 2000.0,
            m_u3: 2100.0,
            m_t: 6000.0,
            kappa_t: 0.4,
            kappa_fr: 0.1,
            tank_length: 12.0,
            compartment_volumes: [2.0, 1.0, 1.0, 2.0],
            compartment_centres: [3.0, 6.0, 8.0, 11.0],
            axle_group_distance: 10.0,
            liquid_density: crate::WATER_DENSITY,
        }
    }
}

impl SemitrailerParams {
    /// Validates every field; the error names it as `vehicle.<field>`.
    pub fn validate(&self) -> Result<(), ParamError> {
        for (n, v) in [
            ("k_f1", self.k_f1),
            ("k_f2", self.k_f2),
            ("k_f3", self.k_f3),
            ("k_t1", self.k_t1),
            ("k_t2", self.k_t2),
            ("k_t3", self.k_t3),
            ("k_tr", self.k_tr),
            ("k_c", self.k_c),
            ("r_t1", self.r_t1),
            ("r_t2", self.r_t2),
            ("r_t3", self.r_t3),
            ("h_5", self.h_5),
            ("t_1", self.t_1),
            ("t_2", self.t_2),
            ("t_3", self.t_3),
            ("tank_bottom", self.tank_bottom),
            ("m_f", self.m_f),
            ("m_r", self.m_r),
            ("m_t", self.m_t),
            ("tank_length", self.tank_length),
            ("axle_group_distance", self.axle_group_distance),
            ("liquid_density", self.liquid_density),
        ] {
            check_positive(&format!("vehicle.{n}"), v)?;
        }
        for (n, v) in [
            ("z_u1", self.z_u1),
            ("z_u2", self.z_u2),
            ("z_u3", self.z_u3),
            ("z_r1", self.z_r1),
            ("z_r2", self.z_r2),
            ("z_r3", self.z_r3),
            ("m_u1", self.m_u1),
            ("m_u2", self.m_u2),
            ("m_u3", self.m_u3),
        ] {
            check_non_negative(&format!("vehicle.{n}"), v)?;
        }
        check_fraction("vehicle.kappa_t", self.kappa_t)?;
        check_fraction("vehicle.kappa_fr", self.kappa_fr)?;
        for i in 0..N_COMPARTMENTS {
            check_positive(
                &format!("vehicle.compartment_volumes[{i}]"),
                self.compartment_volumes[i],
            )?;
            check_finite(
                &format!("vehicle.compartment_centres[{i}]"),
                self.compartment_centres[i],
            )?;
        }
        Ok(())
    }

    /// A copy with every roll stiffness (k_f*, k_t*, k_tr, k_c) multiplied by `factor`.
    pub fn with_stiffness_scaled(mut self, factor: f64) -> Self {
        for k in [
            &mut self.k_f1,
            &mut self.k_f2,
            &mut self.k_f3,
            &mut self.k_t1,
            &mut self.k_t2,
            &mut self.k_t3,
            &mut self.k_tr,
            &mut self.k_c,
        ] {
            *k *= factor;
        }
        self
    }

    /// Roll-centre heights h_rci = R_ti + z_ui [m].
    pub fn roll_centre_heights(&self) -> [f64; 3] {
        [
            self.r_t1 + self.z_u1,
            self.r_t2 + self.z_u2,
            self.r_t3 + self.z_u3,
        ]
    }

    /// Lengths of the compartments [m] (tank length split in the ratio of `compartment_volumes`).
    pub fn compartment_lengths(&self) -> [f64; N_COMPARTMENTS] {
        let sum: f64 = self.compartment_volumes.iter().sum();
        self.compartment_volumes.map(|v| self.tank_length * v / sum)
    }

    fn k_f(&self) -> [f64; 3] {
        [self.k_f1, self.k_f2, self.k_f3]
    }
    fn k_t(&self) -> [f64; 3] {
        [self.k_t1, self.k_t2, self.k_t3]
    }
    fn z_u(&self) -> [f64; 3] {
        [self.z_u1, self.z_u2, self.z_u3]
    }
    fn r_t(&self) -> [f64; 3] {
        [self.r_t1, self.r_t2, self.r_t3]
    }
    fn track(&self) -> [f64; 3] {
        [self.t_1, self.t_2, self.t_3]
    }
}

/// How the liquid is treated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Method {
    /// The ordinary truck: the same mass rigid at the static liquid centroid (Y_L = 0, Z_L fixed).
    Ordinary,
    /// Quasi-static liquid: centroid of the tilted free surface at theta_s = atan(a_y) + th_s3.
    QuasiStatic,
    /// Improved quasi-static: the quasi-static centroid amplified by C_H, C_V, F_H, F_V (eqs 16-22).
    Improved,
}

impl Method {
    /// All methods in table order.
    pub const ALL: [Method; 3] = [Method::Ordinary, Method::QuasiStatic, Method::Improved];

    /// Interface name: `ordinary`, `quasi-static`, `improved`.
    pub fn name(self) -> &'static str {
        match self {
            Method::Ordinary => "ordinary",
            Method::QuasiStatic => "quasi-static",
            Method::Improved => "improved",
        }
    }

    /// Parses an interface name.
    pub fn parse(s: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|m| m.name() == s)
    }
}

/// The poly22 fits of the amplification coefficients as printed in MODEL.md: indexed
/// `[tank T1..T5][C_H, C_V, F_H, F_V][c0..c5]`, value `c0 + c1 D + c2 a + c3 D^2 + c4 D a + c5 a^2`
/// with D the fill-height fraction and a the lateral acceleration in g.
pub const AMPLIFICATION_FITS: [[[f64; 6]; 4]; 5] = [
    [
        [1.8, 0.764, 0.402, -0.711, -0.9, -0.645],
        [0.94, 0.032, 0.123, -0.011, -0.15, -0.51],
        [2.064, -0.45, -1.073, -0.176, 0.741, 0.61],
        [0.8, 0.0257, -0.010, 0.001, -0.379, 1.23],
    ],
    [
        [2.8, 0.034, 0.453, -0.973, -1.302, -1.304],
        [0.81, 0.023, 0.113, -0.005, -0.131, 0.215],
        [2.057, -0.493, -1.01, -0.507, 0.477, 0.613],
        [0.77, 0.534, 0.75, -0.295, -1.325, 0.970],
    ],
    [
        [3.1, 1.311, 0.274, -1.25, -1.599, -1.965],
        [0.810, 0.017, 0.05, -0.004, -0.115, 0.06],
        [2.047, -0.232, -0.96, -0.732, 0.260, 0.520],
        [0.8, 0.002, 1.237, 0.147, -1.404, -0.003],
    ],
    [
        [4.8, 0.57, -0.146, -1.534, -1.66, -2.66],
        [0.8, 0.01, 0.005, 0.0, -0.1, -0.047],
        [2.067, -0.025, -1.443, -0.91, 0.321, 1.35],
        [0.943, -0.052, 1.052, 0.107, -0.64, -0.392],
    ],
    [
        [5.8, 0.4, -0.7, -1.07, -2.12, -3.213],
        [0.8, 0.019, -0.093, -0.006, -0.09, -0.050],
        [2.355, -0.625, -2.33, -0.51, 0.790, 2.574],
        [0.90, 0.07, 1.005, -0.032, -0.530, -0.04],
    ],
];

/// Amplification coefficients at one fill and acceleration (after clamping and taper).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Amplification {
    /// Lateral centroid amplification C_H [-].
    pub c_h: f64,
    /// Vertical centroid amplification C_V [-].
    pub c_v: f64,
    /// Horizontal force amplification F_H [-].
    pub f_h: f64,
    /// Vertical force amplification F_V [-].
    pub f_v: f64,
    /// True when (D, a_y) lay outside the fitted box and was moved to its edge (D > 0.8 also tapers).
    pub clamped: bool,
}

fn tank_index(tank: TankPreset) -> usize {
    TankPreset::ALL
        .iter()
        .position(|t| *t == tank)
        .expect("preset in ALL")
}

/// Values and a_y-derivatives of [C_H, C_V, F_H, F_V] for one tank's fits.
fn amplification_raw(fits: &[[f64; 6]; 4], d_h: f64, a: f64) -> ([f64; 4], [f64; 4], bool) {
    let d = d_h.clamp(FIT_FILL.0, FIT_FILL.1);
    let ac = a.clamp(FIT_ACCEL.0, FIT_ACCEL.1);
    let a_inside = a > FIT_ACCEL.0 && a < FIT_ACCEL.1;
    let clamped = d != d_h || ac != a;
    // Taper weight toward 1 for D in [0.8, 1].
    let w = if d_h > FIT_FILL.1 {
        ((d_h - FIT_FILL.1) / (1.0 - FIT_FILL.1)).min(1.0)
    } else {
        0.0
    };
    let mut val = [0.0; 4];
    let mut der = [0.0; 4];
    for k in 0..4 {
        let c = &fits[k];
        let v = c[0] + c[1] * d + c[2] * ac + c[3] * d * d + c[4] * d * ac + c[5] * ac * ac;
        let dv = if a_inside {
            c[2] + c[4] * d + 2.0 * c[5] * ac
        } else {
            0.0
        };
        val[k] = v + (1.0 - v) * w;
        der[k] = dv * (1.0 - w);
    }
    (val, der, clamped)
}

/// The amplification coefficients of `tank` at fill-height fraction `d_h` and lateral acceleration
/// `a_y` [g]: the poly22 fit evaluated with both arguments clamped to the fitted box
/// (D in [0.4, 0.8], a_y in [0.1, 0.4]), then tapered linearly to 1 as D goes from 0.8 to 1.
pub fn amplification(tank: TankPreset, d_h: f64, a_y: f64) -> Amplification {
    let (v, _, clamped) = amplification_raw(&AMPLIFICATION_FITS[tank_index(tank)], d_h, a_y);
    Amplification {
        c_h: v[0],
        c_v: v[1],
        f_h: v[2],
        f_v: v[3],
        clamped,
    }
}

/// The weights of (9) for one loading. Weights in N.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Loads {
    /// Liquid weight per compartment W_Li [N].
    pub w_liquid: [f64; N_COMPARTMENTS],
    /// Total liquid weight W_L [N].
    pub w_l: f64,
    /// Liquid kingpin share kappa_L = 1 - x_L / axle_group_distance [-] (x_L the liquid centroid).
    pub kappa_l: f64,
    /// Kingpin load W_5 = kappa_t W_t + kappa_L W_L [N].
    pub w_5: f64,
    /// Kingpin load carried by axle 1, W_fr = kappa_fr W_5 [N].
    pub w_fr: f64,
    /// Sprung loads W_s1, W_s2, W_s3 [N].
    pub w_s: [f64; 3],
    /// Unsprung weights W_u1..3 [N].
    pub w_u: [f64; 3],
    /// Axle loads W_i = W_si + W_ui [N].
    pub w: [f64; 3],
}

/// One point of the equilibrium path.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Equilibrium {
    /// Lateral acceleration a_y [g].
    pub a_y: f64,
    /// Roll angles [th_s1, th_s2, th_s3, th_u1, th_u2, th_u3] [rad].
    pub roll: [f64; 6],
    /// Whether each axle's inner wheels are lifted.
    pub lifted: [bool; 3],
    /// Tyre roll moments min(k_ti th_ui, W_i T_i / 2) [N m].
    pub tyre_moments: [f64; 3],
}

/// A lift-off (or landing) on the path.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LiftEvent {
    /// Axle 1 (tractor steer), 2 (tractor drive) or 3 (trailer group).
    pub axle: usize,
    /// Lateral acceleration at the event [g].
    pub a_y: f64,
    /// Trailer roll at the event [rad].
    pub th_s3: f64,
    /// True for a lift-off, false for a landing.
    pub lift: bool,
}

/// Why the traced path ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PathEnd {
    /// Axles 2 and 3 both lifted (the paper's definition applies).
    BothLifted,
    /// The trailer roll reached [`MAX_TRAILER_ROLL`] first.
    RollLimit,
    /// a_y fell back to zero (the vehicle tips without lateral acceleration).
    AccelerationVanished,
    /// The path folded back (see [`Threshold::trailer_roll_reversals`]) and returned to zero trailer roll.
    RollReturned,
    /// The equilibrium solve failed (or lift-offs chattered) at the last point.
    SolveFailed,
}

/// Conditions met at the threshold point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Warnings {
    /// Some roll angle exceeds [`ROLL_WARNING`] (small-angle terms no longer hold).
    pub large_roll: bool,
    /// The cap |Y_L| <= (a/b) b_cg is active in some compartment (improved method).
    pub y_cap_active: bool,
    /// The amplification coefficients were evaluated outside their fitted box (clamped; tapered
    /// above D = 0.8) in some compartment holding liquid with a free surface (improved method).
    pub amplification_clamped: bool,
}

impl Warnings {
    /// True when no warning is set.
    pub fn is_empty(&self) -> bool {
        !(self.large_roll || self.y_cap_active || self.amplification_clamped)
    }

    /// The warnings in words.
    pub fn messages(&self) -> Vec<&'static str> {
        let mut m = Vec::new();
        if self.large_roll {
            m.push("roll angle above 0.2 rad at the threshold (small-angle terms no longer hold)");
        }
        if self.y_cap_active {
            m.push("lateral centroid shift capped at (a/b) b_cg (C_H non-physical here)");
        }
        if self.amplification_clamped {
            m.push(
                "amplification coefficients clamped to their fitted box (D 0.4-0.8, a_y 0.1-0.4 g)",
            );
        }
        m
    }
}

/// The rollover threshold of one scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct Threshold {
    /// Rollover threshold [g]: the largest a_y on the path up to the point where axles 2 and 3 have
    /// both lifted (or on the whole traced path if they never both lift).
    pub a_y: f64,
    /// The equilibrium at the threshold.
    pub at: Equilibrium,
    /// Lift-offs and landings in path order, up to the end of the path.
    pub lift_sequence: Vec<LiftEvent>,
    /// a_y at the point where axles 2 and 3 had both lifted, if they did [g].
    pub a_y_both_lifted: Option<f64>,
    /// True when a_y peaked before the end of the path (before axles 2 and 3 were both lifted),
    /// so the threshold is that peak and not the later, lower value.
    pub peaked: bool,
    /// How the path ended.
    pub end: PathEnd,
    /// How often the trailer roll reversed its direction along the path. It does so at a fold: when
    /// the state past a lift-off (or landing) exists only at smaller th_s3 (seen with, e.g., a very
    /// soft tractor frame and trailer tyres); the path is then followed with th_s3 decreasing.
    /// 0 for the default vehicle.
    pub trailer_roll_reversals: usize,
    /// Warnings at the threshold point.
    pub warnings: Warnings,
}

/// Residual of (10)-(11) at an equilibrium: per equation the residual and its largest term [N m].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Residual {
    /// Residuals of the three sprung (10) and three unsprung (11) equations [N m].
    pub values: [f64; 6],
    /// Largest absolute single term of each equation [N m].
    pub largest_term: [f64; 6],
}

impl Residual {
    /// max_j |values_j| / largest_term_j.
    pub fn relative(&self) -> f64 {
        (0..6)
            .map(|j| {
                if self.largest_term[j] > 0.0 {
                    self.values[j].abs() / self.largest_term[j]
                } else {
                    self.values[j].abs()
                }
            })
            .fold(0.0, f64::max)
    }
}

/// One threshold computation: vehicle, tank, compartment fills and method.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scenario {
    pub vehicle: SemitrailerParams,
    pub tank: TankPreset,
    /// Volume fractions of the four compartments, front to rear, each in [0, 1].
    pub fills: [f64; N_COMPARTMENTS],
    pub method: Method,
    /// Centroid formula of the free surface (the improved method uses it for its base terms; its
    /// C_H term always uses eq (8), what the fit was made against).
    pub centroid: CentroidMethod,
}

impl Scenario {
    /// All compartments at the same volume fill, exact centroid.
    pub fn new(vehicle: SemitrailerParams, tank: TankPreset, fill: f64, method: Method) -> Self {
        Self {
            vehicle,
            tank,
            fills: [fill; N_COMPARTMENTS],
            method,
            centroid: CentroidMethod::Exact,
        }
    }

    fn validate(&self) -> Result<(), ParamError> {
        self.vehicle.validate()?;
        for i in 0..N_COMPARTMENTS {
            check_fraction(&format!("fill[{i}]"), self.fills[i])?;
        }
        Ok(())
    }

    /// The weights of (9).
    pub fn loads(&self) -> Result<Loads, ParamError> {
        self.validate()?;
        Ok(compute_loads(
            &self.vehicle,
            &self.tank.section(),
            &self.fills,
        ))
    }

    /// The rollover threshold (traces the equilibrium path; see [`Threshold`]).
    pub fn threshold(&self) -> Result<Threshold, ParamError> {
        self.validate()?;
        Ok(Model::new(self).threshold())
    }

    /// The equilibrium on the path at trailer roll `th_s3` [rad] (>= 0), or `None` when the path ends
    /// before it (a_y falls to zero, the roll limit, or a failed solve). Lift-offs before `th_s3` are
    /// followed; the path is not cut at the threshold.
    pub fn equilibrium_at(&self, th_s3: f64) -> Result<Option<Equilibrium>, ParamError> {
        self.validate()?;
        check_non_negative("th_s3", th_s3)?;
        if th_s3 > MAX_TRAILER_ROLL {
            return Err(ParamError::new(
                "th_s3",
                th_s3,
                format!("must be <= {MAX_TRAILER_ROLL}"),
            ));
        }
        Ok(Model::new(self).equilibrium_at(th_s3))
    }

    /// The rigid-vehicle threshold T / (2 h) [g] of the same loads: T = sum W_i T_i / sum W_i and h
    /// the load-weighted CG height (unsprung at R_ti, sprung at h_rci + z_ri, liquid at tank bottom
    /// + h_cg0 of each compartment).
    pub fn rigid_threshold(&self) -> Result<f64, ParamError> {
        self.validate()?;
        let v = &self.vehicle;
        let sec = self.tank.section();
        let ld = compute_loads(v, &sec, &self.fills);
        let tr = v.track();
        let wsum: f64 = ld.w.iter().sum();
        let t = (0..3).map(|i| ld.w[i] * tr[i]).sum::<f64>() / wsum;
        let hrc = v.roll_centre_heights();
        let rt = v.r_t();
        let mut moment = 0.0;
        for i in 0..3 {
            moment += ld.w_u[i] * rt[i];
        }
        moment +=
            G * (v.m_f * (hrc[0] + v.z_r1) + v.m_r * (hrc[1] + v.z_r2) + v.m_t * (hrc[2] + v.z_r3));
        for c in 0..N_COMPARTMENTS {
            let lv = sec.level_at_height(height_fraction(self.fills[c]));
            moment += ld.w_liquid[c] * (v.tank_bottom + lv.h_cg0);
        }
        Ok(t / (2.0 * moment / wsum))
    }

    /// Residual of (10)-(11) at `eq`, evaluated term by term from MODEL.md section 3 (independently
    /// of the solver), with the tyre moments min(k_ti th_ui, W_i T_i / 2).
    pub fn residual(&self, eq: &Equilibrium) -> Result<Residual, ParamError> {
        self.validate()?;
        let v = &self.vehicle;
        let sec = self.tank.section();
        let ld = compute_loads(v, &sec, &self.fills);
        let a = eq.a_y;
        let [s1, s2, s3, u1, u2, u3] = eq.roll;
        let hrc = v.roll_centre_heights();
        let (z_fr, z_52, z_53) = (v.h_5 - hrc[0], v.h_5 - hrc[1], v.h_5 - hrc[2]);
        let (w_f, w_r, w_t) = (v.m_f * G, v.m_r * G, v.m_t * G);
        let (w5, wfr) = (ld.w_5, ld.w_fr);
        let z0 = v.tank_bottom - hrc[2];
        // Liquid moment terms, compartment by compartment.
        let mut liquid_terms: Vec<f64> = Vec::new();
        let theta_s = a.atan() + s3;
        let ratio = sec.aspect_ratio();
        for c in 0..N_COMPARTMENTS {
            let wl = ld.w_liquid[c];
            if wl == 0.0 {
                continue;
            }
            let lv: Level = sec.level(self.fills[c])?;
            match self.method {
                Method::Ordinary => liquid_terms.push(wl * (z0 + lv.h_cg0) * (a + s3)),
                Method::QuasiStatic => {
                    let (y1, z1) = sec.centroid(&lv, theta_s, self.centroid);
                    liquid_terms.push(wl * (z0 + z1) * (a + s3));
                    liquid_terms.push(wl * y1 * (1.0 - a * s3));
                }
                Method::Improved => {
                    let amp = amplification(self.tank, lv.height_fraction, a);
                    let (y1, z1) = sec.centroid(&lv, theta_s, self.centroid);
                    let (y8, _) = sec.centroid(&lv, a.atan(), CentroidMethod::PaperEq8);
                    let cap = ratio * lv.b_cg;
                    let y_l = (y1 + (amp.c_h - 1.0) * y8).clamp(-cap, cap);
                    let z_l = z0 + lv.h_cg0 + amp.c_v * (z1 - lv.h_cg0);
                    liquid_terms.push(z_l * amp.f_h * wl * a);
                    liquid_terms.push(z_l * amp.f_v * wl * s3);
                    liquid_terms.push(y_l * amp.f_v * wl);
                    liquid_terms.push(-y_l * amp.f_h * wl * a * s3);
                }
            }
        }
        let e1 = [
            w_f * v.z_r1 * (a + s1),
            wfr * z_fr * (a + s1),
            -v.k_f1 * (s1 - u1),
            v.k_tr * (s2 - s1),
        ];
        let e2 = [
            w_r * v.z_r2 * (a + s2),
            (w5 - wfr) * z_52 * (a + s2),
            -v.k_f2 * (s2 - u2),
            -v.k_tr * (s2 - s1),
            v.k_c * (s3 - s2),
        ];
        let mut e3 = vec![
            w_t * v.z_r3 * (a + s3),
            -w5 * z_53 * (a + s3),
            -v.k_f3 * (s3 - u3),
            -v.k_c * (s3 - s2),
        ];
        e3.extend_from_slice(&liquid_terms);
        let kf = v.k_f();
        let kt = v.k_t();
        let zu = v.z_u();
        let rt = v.r_t();
        let tr = v.track();
        let s = [s1, s2, s3];
        let u = [u1, u2, u3];
        let mut values = [0.0; 6];
        let mut largest = [0.0; 6];
        let mut put = |j: usize, terms: &[f64]| {
            values[j] = terms.iter().sum();
            largest[j] = terms.iter().fold(0.0_f64, |m, t| m.max(t.abs()));
        };
        put(0, &e1);
        put(1, &e2);
        put(2, &e3);
        for i in 0..3 {
            let tyre = (kt[i] * u[i]).min(ld.w[i] * tr[i] / 2.0);
            let terms = [
                kf[i] * (s[i] - u[i]),
                ld.w_s[i] * zu[i] * (a + u[i]),
                -tyre,
                ld.w[i] * a * rt[i],
            ];
            put(3 + i, &terms);
        }
        Ok(Residual {
            values,
            largest_term: largest,
        })
    }
}

fn compute_loads(v: &SemitrailerParams, sec: &TankSection, fills: &[f64; N_COMPARTMENTS]) -> Loads {
    let lengths = v.compartment_lengths();
    let mut w_liquid = [0.0; N_COMPARTMENTS];
    let mut w_l = 0.0;
    let mut moment = 0.0;
    for c in 0..N_COMPARTMENTS {
        w_liquid[c] = sec.liquid_mass(lengths[c], v.liquid_density, fills[c]) * G;
        w_l += w_liquid[c];
        moment += w_liquid[c] * v.compartment_centres[c];
    }
    let x_l = if w_l > 0.0 {
        moment / w_l
    } else {
        // No liquid: the centroid of the tank volume (kappa_L does not matter).
        (0..N_COMPARTMENTS)
            .map(|c| lengths[c] * v.compartment_centres[c])
            .sum::<f64>()
            / v.tank_length
    };
    let kappa_l = 1.0 - x_l / v.axle_group_distance;
    let w_t = v.m_t * G;
    let w_5 = v.kappa_t * w_t + kappa_l * w_l;
    let w_fr = v.kappa_fr * w_5;
    let w_s = [v.m_f * G + w_fr, v.m_r * G + w_5 - w_fr, w_t + w_l - w_5];
    let w_u = [v.m_u1 * G, v.m_u2 * G, v.m_u3 * G];
    let w = [w_s[0] + w_u[0], w_s[1] + w_u[1], w_s[2] + w_u[2]];
    Loads {
        w_liquid,
        w_l,
        kappa_l,
        w_5,
        w_fr,
        w_s,
        w_u,
        w,
    }
}

/// The full default table: every method x tank x volume fill of [`TABLE_FILLS`].
#[derive(Debug, Clone, PartialEq)]
pub struct ThresholdTable {
    /// Volume fills of the columns.
    pub fills: [f64; 11],
    /// Results indexed by [`ThresholdTable::index`].
    pub results: Vec<Threshold>,
}

impl ThresholdTable {
    /// Position of (method, tank, fill index) in `results`.
    pub fn index(method: Method, tank: TankPreset, fill: usize) -> usize {
        let m = Method::ALL
            .iter()
            .position(|x| *x == method)
            .expect("method in ALL");
        (m * 5 + tank_index(tank)) * TABLE_FILLS.len() + fill
    }

    /// The result for (method, tank, fill index).
    pub fn get(&self, method: Method, tank: TankPreset, fill: usize) -> &Threshold {
        &self.results[Self::index(method, tank, fill)]
    }

    /// The 11 thresholds [g] of one method and tank.
    pub fn thresholds(&self, method: Method, tank: TankPreset) -> [f64; 11] {
        std::array::from_fn(|k| self.get(method, tank, k).a_y)
    }
}

/// Computes the whole table (3 methods x 5 tanks x 11 volume fills, all compartments equally filled)
/// for `vehicle` with the given centroid formula.
pub fn threshold_table(
    vehicle: &SemitrailerParams,
    centroid: CentroidMethod,
) -> Result<ThresholdTable, ParamError> {
    vehicle.validate()?;
    let mut results = Vec::with_capacity(3 * 5 * TABLE_FILLS.len());
    for method in Method::ALL {
        for tank in TankPreset::ALL {
            for fill in TABLE_FILLS {
                let sc = Scenario {
                    centroid,
                    ..Scenario::new(*vehicle, tank, fill, method)
                };
                results.push(Model::new(&sc).threshold());
            }
        }
    }
    Ok(ThresholdTable {
        fills: TABLE_FILLS,
        results,
    })
}

// ---------------------------------------------------------------------------------------------
// Solver internals.

/// Liquid with one fill (compartments of equal fill are merged).
#[derive(Clone, Copy)]
struct Group {
    w: f64,
    bcg: f64,
    hcg0: f64,
    d_h: f64,
}

/// Affine solution of the five linear rows for one lift-off state:
/// [s1, s2, u1, u2, u3] = r0 + ra a + rp p.
#[derive(Clone, Copy)]
struct Branch {
    set: [bool; 3],
    r0: [f64; 5],
    ra: [f64; 5],
    rp: [f64; 5],
}

#[derive(Clone, Copy, Default)]
struct LiquidFlags {
    capped: bool,
    clamped: bool,
}

/// f (trailer equation with the other rows eliminated) and its partials at (a, p).
#[derive(Clone, Copy)]
struct Eval {
    f: f64,
    fa: f64,
    fp: f64,
}

/// A converged point on the current branch.
#[derive(Clone, Copy)]
struct Pt {
    p: f64,
    a: f64,
    /// da/dp along the branch.
    da: f64,
}

struct Model {
    method: Method,
    centroid: CentroidMethod,
    fits: &'static [[f64; 6]; 4],
    ratio: f64,
    b: f64,
    groups: [Group; N_COMPARTMENTS],
    n_groups: usize,
    z0: f64,
    a1: f64,
    a2: f64,
    a3: f64,
    kf: [f64; 3],
    kt: [f64; 3],
    ktr: f64,
    kc: f64,
    bu: [f64; 3],
    cu: [f64; 3],
    lim: [f64; 3],
}

const NEWTON_TOL: f64 = 1e-12;
const MAX_EVENTS: usize = 32;

impl Model {
    fn new(sc: &Scenario) -> Self {
        let v = &sc.vehicle;
        let sec = sc.tank.section();
        let ld = compute_loads(v, &sec, &sc.fills);
        let hrc = v.roll_centre_heights();
        let (z_fr, z_52, z_53) = (v.h_5 - hrc[0], v.h_5 - hrc[1], v.h_5 - hrc[2]);
        let mut groups = [Group {
            w: 0.0,
            bcg: 0.0,
            hcg0: 0.0,
            d_h: 0.0,
        }; N_COMPARTMENTS];
        let mut n_groups = 0;
        for c in 0..N_COMPARTMENTS {
            if ld.w_liquid[c] == 0.0 {
                continue;
            }
            if let Some(g) = groups[..n_groups]
                .iter_mut()
                .find(|g| g.d_h == height_fraction(sc.fills[c]))
            {
                g.w += ld.w_liquid[c];
                continue;
            }
            let lv = sec.level_at_height(height_fraction(sc.fills[c]));
            groups[n_groups] = Group {
                w: ld.w_liquid[c],
                bcg: lv.b_cg,
                hcg0: lv.h_cg0,
                d_h: lv.height_fraction,
            };
            n_groups += 1;
        }
        let zu = v.z_u();
        let rt = v.r_t();
        let tr = v.track();
        Self {
            method: sc.method,
            centroid: sc.centroid,
            fits: &AMPLIFICATION_FITS[tank_index(sc.tank)],
            ratio: sec.aspect_ratio(),
            b: sec.b,
            groups,
            n_groups,
            z0: v.tank_bottom - hrc[2],
            a1: G * v.m_f * v.z_r1 + ld.w_fr * z_fr,
            a2: G * v.m_r * v.z_r2 + (ld.w_5 - ld.w_fr) * z_52,
            a3: G * v.m_t * v.z_r3 - ld.w_5 * z_53,
            kf: v.k_f(),
            kt: v.k_t(),
            ktr: v.k_tr,
            kc: v.k_c,
            bu: std::array::from_fn(|i| ld.w_s[i] * zu[i]),
            cu: std::array::from_fn(|i| ld.w[i] * rt[i]),
            lim: std::array::from_fn(|i| ld.w[i] * tr[i] / 2.0),
        }
    }

    fn branch(&self, set: [bool; 3]) -> Branch {
        let (kf, ktr, kc) = (self.kf, self.ktr, self.kc);
        let kt = |i: usize| if set[i] { 0.0 } else { self.kt[i] };
        // Rows E1, E2, E4, E5, E6 (MODEL.md (10) rows 1-2 and (11)); columns s1, s2, u1, u2, u3.
        let mut k = [
            [self.a1 - kf[0] - ktr, ktr, kf[0], 0.0, 0.0],
            [ktr, self.a2 - kf[1] - ktr - kc, 0.0, kf[1], 0.0],
            [kf[0], 0.0, -kf[0] + self.bu[0] - kt(0), 0.0, 0.0],
            [0.0, kf[1], 0.0, -kf[1] + self.bu[1] - kt(1), 0.0],
            [0.0, 0.0, 0.0, 0.0, -kf[2] + self.bu[2] - kt(2)],
        ];
        // Right-hand sides: K r = -(c + Ka a + Kp p).
        let lifted = |i: usize| if set[i] { self.lim[i] } else { 0.0 };
        let mut rhs = [
            [0.0, -self.a1, 0.0],
            [0.0, -self.a2, -kc],
            [lifted(0), -(self.bu[0] + self.cu[0]), 0.0],
            [lifted(1), -(self.bu[1] + self.cu[1]), 0.0],
            [lifted(2), -(self.bu[2] + self.cu[2]), -kf[2]],
        ];
        solve5(&mut k, &mut rhs);
        Branch {
            set,
            r0: std::array::from_fn(|j| rhs[j][0]),
            ra: std::array::from_fn(|j| rhs[j][1]),
            rp: std::array::from_fn(|j| rhs[j][2]),
        }
    }

    /// Liquid roll moment M_L and its partials in a and p.
    #[inline]
    fn liquid(&self, a: f64, p: f64, sp: f64, cp: f64) -> (f64, f64, f64, LiquidFlags) {
        let mut m = 0.0;
        let mut ma = 0.0;
        let mut mp = 0.0;
        let mut flags = LiquidFlags::default();
        if self.n_groups == 0 {
            return (m, ma, mp, flags);
        }
        if self.method == Method::Ordinary {
            // Same association as the quasi-static terms with Y = 0, so that the two agree to the
            // last bit where the free surface cannot move (fill 0 and 1).
            for g in &self.groups[..self.n_groups] {
                let z = self.z0 + g.hcg0;
                m += g.w * (z * (a + p));
                ma += g.w * z;
                mp += g.w * z;
            }
            return (m, ma, mp, flags);
        }
        let q2 = 1.0 / (1.0 + a * a);
        let q = q2.sqrt();
        // theta_s = atan(a) + p.
        let st = (sp + a * cp) * q;
        let ct = (cp - a * sp) * q;
        let r = self.ratio;
        let (sn, cn, dth) = match self.centroid {
            CentroidMethod::Exact => {
                let s = r * st;
                let n2 = s * s + ct * ct;
                let n = n2.sqrt();
                (s / n, ct / n, r / n2)
            }
            CentroidMethod::PaperEq8 => (st, ct, 1.0),
        };
        for g in &self.groups[..self.n_groups] {
            let y1 = r * g.bcg * sn;
            let z1 = self.b - g.bcg * cn;
            let y1t = r * g.bcg * cn * dth;
            let z1t = g.bcg * sn * dth;
            if self.method == Method::QuasiStatic {
                let z = self.z0 + z1;
                let h = a + p;
                let vv = 1.0 - a * p;
                m += g.w * (z * h + y1 * vv);
                ma += g.w * (z1t * q2 * h + z + y1t * q2 * vv - y1 * p);
                mp += g.w * (z1t * h + z + y1t * vv - y1 * a);
                continue;
            }
            // Improved (eqs 16-22).
            let (c, dc, clamped) = amplification_raw(self.fits, g.d_h, a);
            if g.d_h < 1.0 {
                flags.clamped |= clamped;
            }
            let [ch, cv, fh, fv] = c;
            let [dch, dcv, dfh, dfv] = dc;
            let y8 = r * g.bcg * a * q;
            let y8a = r * g.bcg * q2 * q;
            let mut y = y1 + (ch - 1.0) * y8;
            let mut ya = y1t * q2 + dch * y8 + (ch - 1.0) * y8a;
            let mut yp = y1t;
            let cap = r * g.bcg;
            if y.abs() > cap {
                y = cap.copysign(y);
                ya = 0.0;
                yp = 0.0;
                flags.capped = true;
            }
            let z = self.z0 + g.hcg0 + cv * (z1 - g.hcg0);
            let za = dcv * (z1 - g.hcg0) + cv * z1t * q2;
            let zp = cv * z1t;
            let h = fh * a + fv * p;
            let ha = dfh * a + fh + dfv * p;
            let hp = fv;
            let vv = fv - fh * a * p;
            let va = dfv - dfh * a * p - fh * p;
            let vp = -fh * a;
            m += g.w * (z * h + y * vv);
            ma += g.w * (za * h + z * ha + ya * vv + y * va);
            mp += g.w * (zp * h + z * hp + yp * vv + y * vp);
        }
        (m, ma, mp, flags)
    }

    #[inline]
    fn eval(&self, br: &Branch, a: f64, p: f64, sp: f64, cp: f64) -> Eval {
        let u3 = br.r0[4] + br.ra[4] * a + br.rp[4] * p;
        let s2 = br.r0[1] + br.ra[1] * a + br.rp[1] * p;
        let (m, ma, mp, _) = self.liquid(a, p, sp, cp);
        let (kf3, kc) = (self.kf[2], self.kc);
        Eval {
            f: self.a3 * (a + p) - kf3 * (p - u3) - kc * (p - s2) + m,
            fa: self.a3 + kf3 * br.ra[4] + kc * br.ra[1] + ma,
            fp: self.a3 - kf3 * (1.0 - br.rp[4]) - kc * (1.0 - br.rp[1]) + mp,
        }
    }

    /// Newton in a at fixed p, from `a0`. Returns the point with its tangent.
    fn solve(&self, br: &Branch, p: f64, a0: f64) -> Option<Pt> {
        let (sp, cp) = p.sin_cos();
        let mut a = a0;
        for _ in 0..60 {
            let e = self.eval(br, a, p, sp, cp);
            if !(e.fa.is_finite() && e.fa != 0.0 && e.f.is_finite()) {
                return None;
            }
            let step = -e.f / e.fa;
            a += step;
            if step.abs() <= NEWTON_TOL * a.abs() || step == 0.0 {
                // Tangent at the converged point.
                let e = self.eval(br, a, p, sp, cp);
                return Some(Pt {
                    p,
                    a,
                    da: -e.fp / e.fa,
                });
            }
        }
        None
    }

    fn rest(&self, br: &Branch, a: f64, p: f64) -> [f64; 5] {
        std::array::from_fn(|j| br.r0[j] + br.ra[j] * a + br.rp[j] * p)
    }

    /// Lift function g_i = k_ti th_ui - W_i T_i / 2 on branch `br`, and its p-derivative.
    fn g(&self, br: &Branch, i: usize, pt: &Pt) -> (f64, f64) {
        let j = 2 + i;
        let u = br.r0[j] + br.ra[j] * pt.a + br.rp[j] * pt.p;
        (
            self.kt[i] * u - self.lim[i],
            self.kt[i] * (br.ra[j] * pt.da + br.rp[j]),
        )
    }

    /// True when axle i's lift state changes between on branch `br` at `pt`.
    fn crossed(&self, br: &Branch, i: usize, pt: &Pt) -> bool {
        let (g, _) = self.g(br, i, pt);
        if br.set[i] {
            g < -1e-12 * self.lim[i]
        } else {
            g > 0.0
        }
    }

    fn equilibrium(&self, br: &Branch, pt: &Pt) -> Equilibrium {
        let r = self.rest(br, pt.a, pt.p);
        let u = [r[2], r[3], r[4]];
        Equilibrium {
            a_y: pt.a,
            roll: [r[0], r[1], pt.p, r[2], r[3], r[4]],
            lifted: br.set,
            tyre_moments: std::array::from_fn(|i| {
                if br.set[i] {
                    self.lim[i]
                } else {
                    self.kt[i] * u[i]
                }
            }),
        }
    }

    /// Root of g_i on branch `br` between `ok` (state unchanged) and `bad` (state changed); the two
    /// may lie in either order of p.
    fn locate_event(&self, br: &Branch, i: usize, mut ok: Pt, mut bad: Pt) -> Pt {
        let crossed = |g: f64| if br.set[i] { g < 0.0 } else { g > 0.0 };
        let (mut g_ok, _) = self.g(br, i, &ok);
        let (mut g_bad, _) = self.g(br, i, &bad);
        let mut best = bad;
        for _ in 0..80 {
            let (lo, hi) = (ok.p.min(bad.p), ok.p.max(bad.p));
            // Secant on the bracket, then one Newton step on g (quadratic for smooth g).
            let mut p = ok.p - g_ok * (bad.p - ok.p) / (g_bad - g_ok);
            if !(p > lo && p < hi) {
                p = 0.5 * (lo + hi);
            }
            let a0 = ok.a + (bad.a - ok.a) * (p - ok.p) / (bad.p - ok.p);
            // Stay on this stretch of the branch (not another root of the same th_s3).
            let span = (ok.a - bad.a).abs() + 1e-9 * ok.a.abs();
            let inside = |q: &Pt| q.a >= ok.a.min(bad.a) - span && q.a <= ok.a.max(bad.a) + span;
            let Some(mut pt) = self.solve(br, p, a0).filter(inside) else {
                break;
            };
            let (mut gv, dg) = self.g(br, i, &pt);
            if dg != 0.0 {
                let pn = pt.p - gv / dg;
                if pn > lo && pn < hi {
                    if let Some(q) = self
                        .solve(br, pn, pt.a + pt.da * (pn - pt.p))
                        .filter(inside)
                    {
                        pt = q;
                        gv = self.g(br, i, &pt).0;
                    }
                }
            }
            best = pt;
            if gv.abs() <= 1e-13 * self.lim[i] || (hi - lo) <= 1e-15 * hi {
                break;
            }
            if crossed(gv) {
                bad = pt;
                g_bad = gv;
            } else {
                ok = pt;
                g_ok = gv;
            }
        }
        best
    }

    /// Zero of da/dp on branch `br` between two points where it has opposite signs (Illinois); returns
    /// the point of largest a_y met.
    fn locate_peak(&self, br: &Branch, x: Pt, y: Pt) -> Pt {
        let (mut lo, mut hi) = if x.p < y.p { (x, y) } else { (y, x) };
        let mut best = if lo.a >= hi.a { lo } else { hi };
        let (mut flo, mut fhi) = (lo.da, hi.da);
        let mut side = 0;
        for _ in 0..100 {
            let mut p = (lo.p * fhi - hi.p * flo) / (fhi - flo);
            if !(p > lo.p && p < hi.p) {
                p = 0.5 * (lo.p + hi.p);
            }
            let a0 = lo.a + (hi.a - lo.a) * (p - lo.p) / (hi.p - lo.p);
            let Some(pt) = self.solve(br, p, a0) else {
                break;
            };
            if pt.a > best.a {
                best = pt;
            }
            if (hi.p - lo.p) <= 1e-13 * hi.p || pt.da == 0.0 {
                break;
            }
            if (pt.da > 0.0) == (flo > 0.0) {
                lo = pt;
                flo = pt.da;
                if side == -1 {
                    fhi *= 0.5;
                }
                side = -1;
            } else {
                hi = pt;
                fhi = pt.da;
                if side == 1 {
                    flo *= 0.5;
                }
                side = 1;
            }
        }
        best
    }

    fn threshold(&self) -> Threshold {
        let tr = self.trace(None);
        let best_br = self.branch(tr.best_set);
        let at = self.equilibrium(&best_br, &tr.best);
        let mut warnings = Warnings {
            large_roll: at.roll.iter().any(|r| r.abs() > ROLL_WARNING),
            ..Warnings::default()
        };
        if self.method == Method::Improved {
            let (sp, cp) = tr.best.p.sin_cos();
            let (_, _, _, flags) = self.liquid(tr.best.a, tr.best.p, sp, cp);
            warnings.y_cap_active = flags.capped;
            warnings.amplification_clamped = flags.clamped;
        }
        let both = tr.end == PathEnd::BothLifted;
        Threshold {
            a_y: tr.best.a,
            at,
            lift_sequence: tr.events,
            a_y_both_lifted: if both { Some(tr.last.a) } else { None },
            peaked: tr.best.a > tr.last.a + 1e-12 * tr.best.a.abs(),
            end: tr.end,
            trailer_roll_reversals: tr.reversals,
            warnings,
        }
    }

    fn equilibrium_at(&self, p: f64) -> Option<Equilibrium> {
        let tr = self.trace(Some(p));
        if tr.reached {
            Some(self.equilibrium(&self.branch(tr.last_set), &tr.last))
        } else {
            None
        }
    }

    /// Traces the path from the upright state. With `stop_at` the path runs to that trailer roll
    /// (through any lift-offs); without, it stops where axles 2 and 3 have both lifted.
    fn trace(&self, stop_at: Option<f64>) -> Trace {
        let mut br = self.branch([false; 3]);
        let e0 = self.eval(&br, 0.0, 0.0, 0.0, 1.0);
        let mut pt = Pt {
            p: 0.0,
            a: 0.0,
            da: -e0.fp / e0.fa,
        };
        let mut tr = Trace {
            events: Vec::new(),
            reversals: 0,
            best: pt,
            best_set: br.set,
            last: pt,
            last_set: br.set,
            end: PathEnd::AccelerationVanished,
            reached: stop_at == Some(0.0),
        };
        if tr.reached {
            return tr;
        }
        if !(pt.da > 0.0) {
            // Unstable even upright: no positive acceleration is sustained.
            return tr;
        }
        let ordinary = self.method == Method::Ordinary;
        // Scale of the path: the first predicted lift-off from the upright tangent.
        let mut p_scale = f64::INFINITY;
        for i in 0..3 {
            let (g, dg) = self.g(&br, i, &pt);
            if dg > 0.0 {
                p_scale = p_scale.min(-g / dg);
            }
        }
        if !p_scale.is_finite() {
            p_scale = 0.05;
        }
        let p_end = stop_at.unwrap_or(MAX_TRAILER_ROLL).min(MAX_TRAILER_ROLL);
        let h_max = if ordinary {
            f64::INFINITY
        } else {
            0.5 * p_scale
        };
        let h_min = 1e-6 * p_scale;
        let mut h_fail = f64::INFINITY;
        // Direction of travel in th_s3: +1, or -1 after a fold at a lift-off or landing.
        let mut dir = 1.0_f64;
        loop {
            // Predicted distance to the next lift-off or landing along the tangent.
            let mut d = f64::INFINITY;
            for i in 0..3 {
                let (g, dg) = self.g(&br, i, &pt);
                let rate = dir * dg;
                if !br.set[i] && rate > 0.0 {
                    d = d.min((-g).max(0.0) / rate);
                } else if br.set[i] && rate < 0.0 {
                    d = d.min(g.max(0.0) / -rate);
                }
            }
            let mut h = (1.05 * d).max(h_min).min(h_max).min(h_fail);
            if !h.is_finite() {
                h = p_scale;
            }
            let p1 = if dir > 0.0 {
                (pt.p + h).min(p_end)
            } else {
                (pt.p - h).max(0.0)
            };
            let a_pred = pt.a + pt.da * (p1 - pt.p);
            // A converged a_y far from the tangent prediction is another root (near a fold): refuse it
            // and shorten the step.
            let near = |q: &Pt| {
                (q.a - a_pred).abs() <= 0.05 * pt.a.abs().max(0.01) + 0.5 * (a_pred - pt.a).abs()
            };
            let Some(next) = self.solve(&br, p1, a_pred).filter(near) else {
                h_fail = 0.5 * (p1 - pt.p).abs();
                if h_fail < 1e-12 * p_scale {
                    tr.end = PathEnd::SolveFailed;
                    return tr;
                }
                continue;
            };
            h_fail = f64::INFINITY;
            // Earliest lift-off / landing between pt and next.
            let mut event: Option<(usize, Pt)> = None;
            for i in 0..3 {
                if self.crossed(&br, i, &next) {
                    let e = self.locate_event(&br, i, pt, next);
                    if event.map_or(true, |(_, best)| dir * e.p < dir * best.p) {
                        event = Some((i, e));
                    }
                }
            }
            let end_pt = event.map_or(next, |(_, e)| e);
            // An interior maximum of a_y on this branch (a_y rising, then falling along the path).
            if dir * pt.da > 0.0 && dir * end_pt.da < 0.0 {
                let pk = self.locate_peak(&br, pt, end_pt);
                if pk.a > tr.best.a {
                    tr.best = pk;
                    tr.best_set = br.set;
                }
            }
            if end_pt.a <= 0.0 {
                tr.last = end_pt;
                tr.last_set = br.set;
                tr.end = PathEnd::AccelerationVanished;
                return tr;
            }
            pt = end_pt;
            if let Some((i, _)) = event {
                let mut set = br.set;
                set[i] = !set[i];
                tr.events.push(LiftEvent {
                    axle: i + 1,
                    a_y: pt.a,
                    th_s3: pt.p,
                    lift: set[i],
                });
                br = self.branch(set);
                let (sp, cp) = pt.p.sin_cos();
                let e = self.eval(&br, pt.a, pt.p, sp, cp);
                pt.da = -e.fp / e.fa;
                // The new branch is valid on one side of the event only: a lifted axle needs
                // g_i >= 0, a landed one g_i <= 0. If that side lies behind, th_s3 folds back.
                let (_, dg) = self.g(&br, i, &pt);
                let new_dir = if set[i] { dg.signum() } else { -dg.signum() };
                if dg != 0.0 && new_dir != dir {
                    dir = new_dir;
                    tr.reversals += 1;
                }
            }
            if pt.a > tr.best.a {
                tr.best = pt;
                tr.best_set = br.set;
            }
            tr.last = pt;
            tr.last_set = br.set;
            if stop_at.is_none() && br.set[1] && br.set[2] {
                tr.end = PathEnd::BothLifted;
                return tr;
            }
            if tr.events.len() > MAX_EVENTS {
                tr.end = PathEnd::SolveFailed;
                return tr;
            }
            if dir > 0.0 && pt.p >= p_end {
                tr.reached = stop_at.is_some();
                tr.end = PathEnd::RollLimit;
                return tr;
            }
            if dir < 0.0 && pt.p <= 0.0 {
                tr.end = PathEnd::RollReturned;
                return tr;
            }
        }
    }
}

struct Trace {
    events: Vec<LiftEvent>,
    reversals: usize,
    best: Pt,
    best_set: [bool; 3],
    last: Pt,
    last_set: [bool; 3],
    end: PathEnd,
    reached: bool,
}

/// Gaussian elimination with partial pivoting, 5x5 with three right-hand sides (in place).
fn solve5(k: &mut [[f64; 5]; 5], rhs: &mut [[f64; 3]; 5]) {
    for col in 0..5 {
        let piv = (col..5)
            .max_by(|&i, &j| k[i][col].abs().total_cmp(&k[j][col].abs()))
            .unwrap_or(col);
        k.swap(col, piv);
        rhs.swap(col, piv);
        let d = k[col][col];
        for row in col + 1..5 {
            let f = k[row][col] / d;
            if f == 0.0 {
                continue;
            }
            for c in col..5 {
                k[row][c] -= f * k[col][c];
            }
            for c in 0..3 {
                rhs[row][c] -= f * rhs[col][c];
            }
        }
    }
    for row in (0..5).rev() {
        for c in 0..3 {
            let mut s = rhs[row][c];
            for j in row + 1..5 {
                s -= k[row][j] * rhs[j][c];
            }
            rhs[row][c] = s / k[row][row];
        }
    }
}

coded_enum!(Method);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_kappa_l_is_0_3() {
        let sc = Scenario::new(
            SemitrailerParams::default(),
            TankPreset::T3,
            0.5,
            Method::QuasiStatic,
        );
        let ld = sc.loads().unwrap();
        assert!((ld.kappa_l - 0.3).abs() < 1e-12);
    }
}
