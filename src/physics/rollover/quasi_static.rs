//! Quasi-static roll-plane rollover thresholds of the tractor tank-semitrailer (docs/model.md section 3;
//! paper eqs 9-22).
//!
//! Implements:
//! - the load bookkeeping (9): `W_5 = kappa_t W_t + kappa_L W_L` (changes with fill, kappa_L from the
//!   liquid's longitudinal centroid over four compartments 2:1:1:2), `W_fr = kappa_fr W_5`, one
//!   fifth-wheel height `h_5`;
//! - the sprung (10) and unsprung (11) roll equations in the consistent form of docs/model.md (errata item 8),
//!   i.e. the nonlinear system (12) with the liquid centroid depending on the trailer roll;
//! - wheel lift-off per axle with piecewise-linear continuation (the tyre moment of axle i is
//!   `min(k_ti th_ui, W_i T_i / 2)`, so a lifted axle lands again when its roll falls back);
//! - the equilibrium path with the trailer roll `th_s3` as the parameter, lift-offs located by root
//!   finding, the threshold (largest a_y up to the point where axles 2 and 3 have both lifted);
//! - the improved quasi-static method (eqs 16-22): amplification coefficients C_H, C_V, F_H, F_V as
//!   printed in docs/model.md, clamped to their fitted box and tapered to 1 above D = 0.8;
//! - the rigid-vehicle limit `T / (2 h)`.
//!
//! Units: lengths m, masses kg, stiffnesses N m/rad, angles rad, moments N m. Lateral acceleration is
//! in **g** (as in the paper) everywhere in this module. Sign convention of docs/model.md section 3: a_y,
//! roll angles and the lateral liquid shift are positive toward the outside of the turn.
//!
//! Files: [`semitrailer`](super::semitrailer) (parameters, loads), [`amplification`](super::amplification)
//! (eqs 16-22), this file (the scenario, its threshold and residual, the table) and the private
//! path tracer (`path.rs`).
//!
//! Solution method: at a given trailer roll the five equations of (10)-(11) other than the trailer
//! equation are linear in `(th_s1, th_s2, th_u1, th_u2, th_u3)` for fixed a_y; they are eliminated
//! exactly (5x5 solve per lift-off state), which leaves Newton in a_y alone (to 1e-12 relative),
//! warm-started from the path tangent. This is Newton on the full system (10)-(11) with the linear
//! rows satisfied exactly; [`Scenario::residual`] checks all six equations independently.

use crate::params::{check_fraction, check_non_negative, ParamError};
use crate::tank::{height_fraction, CentroidMethod, Level, TankPreset};
use crate::G;

use super::amplification::tank_index;
pub use super::amplification::{
    amplification, Amplification, AMPLIFICATION_FITS, FIT_ACCEL, FIT_FILL,
};
use super::path::RollPlane;
use super::semitrailer::compute_loads;
pub use super::semitrailer::{Loads, RollField, SemitrailerParams, N_COMPARTMENTS, ROLL_FIELDS};

/// Volume fills of the default table: 0, 0.1, ..., 1.
pub const TABLE_FILLS: [f64; 11] = [0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0];
/// Roll angle [rad] above which the small-angle terms no longer hold (warning).
pub const ROLL_WARNING: f64 = 0.2;
/// The path is traced up to this trailer roll [rad] at most.
pub const MAX_TRAILER_ROLL: f64 = 1.5;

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
        self.vehicle
            .check_tank(&self.tank.section(), ("tank", "tank"))?;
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
        Ok(RollPlane::new(self).threshold())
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
        Ok(RollPlane::new(self).equilibrium_at(th_s3))
    }

    /// The rigid-vehicle threshold T / (2 h) [g] of the same loads (see
    /// [`Scenario::rigid_track_and_cg_height`]).
    pub fn rigid_threshold(&self) -> Result<f64, ParamError> {
        let (t, moment, wsum) = self.rigid_sums()?;
        Ok(t / (2.0 * moment / wsum))
    }

    /// The rigid vehicle's track and centre-of-gravity height at rest [m, m]: T = sum W_i T_i /
    /// sum W_i and h the load-weighted CG height (unsprung at R_ti, sprung at h_rci + z_ri, liquid
    /// at tank bottom + h_cg0 of each compartment).
    pub fn rigid_track_and_cg_height(&self) -> Result<(f64, f64), ParamError> {
        let (t, moment, wsum) = self.rigid_sums()?;
        Ok((t, moment / wsum))
    }

    /// T, the weight moment sum W_j h_j [N m] and the total weight sum W_i [N] of the rigid vehicle.
    fn rigid_sums(&self) -> Result<(f64, f64, f64), ParamError> {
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
        Ok((t, moment, wsum))
    }

    /// Residual of (10)-(11) at `eq`, evaluated term by term from docs/model.md section 3 (independently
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
                results.push(RollPlane::new(&sc).threshold());
            }
        }
    }
    Ok(ThresholdTable {
        fills: TABLE_FILLS,
        results,
    })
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
