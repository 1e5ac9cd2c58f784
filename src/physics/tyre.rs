//! Tyres that saturate: the pure-slip lateral Magic Formula with load sensitivity (docs/model.md
//! section 11.1; MODEL.md section 11), and the two tyre models the single unit's
//! wheel-lift model chooses between ([`Tyres`]).
//!
//! F_y = D sin(C atan(B alpha - E (B alpha - atan(B alpha)))), with
//! D = mu_y F_z, mu_y = (PDY1 + PDY2 dfz) lambda_mu, C = PCY1, E = PEY1 + PEY2 dfz,
//! K = |PKY1| F_z0 sin(2 atan(F_z / (PKY2 F_z0))), B = K / (C D), dfz = (F_z - F_z0) / F_z0.
//!
//! Sign convention: the data file (ADAMS/Car PAC2002, ISO-W axes) writes PKY1 negative, a lateral
//! force against the slip angle. This crate's tyres push along their slip angle (the linear tyre is
//! F = C alpha with C > 0, alpha = delta - beta - l_f r / V at the front), so the magnitude |PKY1|
//! is used and F_y has the sign of alpha. The slope at zero slip is K, the peak D, and the
//! large-slip limit D sin(C pi / 2). `road_friction` is lambda_mu: it scales D and, through
//! B = K / (C D), leaves K unchanged.

use crate::params::ParamError;

/// Which lateral tyre model the wheel-lift model uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Tyres {
    /// F = C alpha per axle, the paper's (no load sensitivity, no friction limit).
    #[default]
    Linear,
    /// The Magic Formula of [`MagicFormula`] per tyre, at each side's load.
    MagicFormula,
}

impl Tyres {
    pub const ALL: [Tyres; 2] = [Tyres::Linear, Tyres::MagicFormula];
    /// Interface name: `linear`, `magic_formula`.
    pub fn name(self) -> &'static str {
        match self {
            Tyres::Linear => "linear",
            Tyres::MagicFormula => "magic_formula",
        }
    }
}

coded_enum!(Tyres);

/// Pure-slip lateral Magic Formula coefficients (PAC2002 names).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MagicFormula {
    /// Nominal load F_z0 (FNOMIN) [N].
    pub fz0: f64,
    /// Shape factor C.
    pub pcy1: f64,
    /// Friction at nominal load and its variation with load.
    pub pdy1: f64,
    pub pdy2: f64,
    /// Curvature at nominal load and its variation with load.
    pub pey1: f64,
    pub pey2: f64,
    /// Largest cornering stiffness per nominal load |PKY1| (magnitude, see the module doc) and the
    /// load (in units of F_z0) at which it is reached.
    pub pky1: f64,
    pub pky2: f64,
}

/// The 315/80 R22.5 truck tyre of Pacejka's book as the ADAMS/Car PAC2002 example, as
/// redistributed in projectchrono/chrono `data/vehicle/citybus/tire/CityBus_Pac02Tire.tir`
/// (BSD-3-Clause; commit 7689fbc0 read): FNOMIN 35000, PCY1 1.5874, PDY1 0.73957,
/// PDY2 -0.075004, PEY1 0.37562, PEY2 -0.069325, PKY1 -10.289 (magnitude used), PKY2 3.3343.
/// Camber, the curvature's asymmetry PEY3 and the small shifts PHY*, PVY* are left out: a
/// symmetric tyre at zero camber (docs/model.md section 11.1).
pub const TRUCK_315_80_R22_5: MagicFormula = MagicFormula {
    fz0: 35_000.0,
    pcy1: 1.5874,
    pdy1: 0.73957,
    pdy2: -0.075004,
    pey1: 0.37562,
    pey2: -0.069325,
    pky1: 10.289,
    pky2: 3.3343,
};

/// Unloaded radius R_0 [m] and vertical stiffness [N/m] of the same tyre (its file's
/// UNLOADED_RADIUS and VERTICAL_STIFFNESS); the rigid-contact wheel-lift model does not use them.
pub const TRUCK_TYRE_RADIUS: f64 = 0.548;
pub const TRUCK_TYRE_VERTICAL_STIFFNESS: f64 = 1.0e6;

/// The Magic Formula's factors at one load.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Factors {
    pub b: f64,
    pub c: f64,
    pub d: f64,
    pub e: f64,
    /// Cornering stiffness K = B C D [N/rad].
    pub k: f64,
}

impl MagicFormula {
    /// Cornering stiffness K(F_z) [N/rad] of one tyre at load `fz` [N] (0 without load).
    pub fn cornering_stiffness(&self, fz: f64) -> f64 {
        if fz <= 0.0 {
            return 0.0;
        }
        self.pky1 * self.fz0 * (2.0 * (fz / (self.pky2 * self.fz0)).atan()).sin()
    }

    /// Friction coefficient mu_y = (PDY1 + PDY2 dfz) lambda_mu at load `fz` [N].
    pub fn friction(&self, fz: f64, lambda_mu: f64) -> f64 {
        let dfz = (fz - self.fz0) / self.fz0;
        (self.pdy1 + self.pdy2 * dfz) * lambda_mu
    }

    /// The factors B, C, D, E and K at load `fz` > 0 [N] on a road of friction `lambda_mu`.
    pub fn factors(&self, fz: f64, lambda_mu: f64) -> Factors {
        let dfz = (fz - self.fz0) / self.fz0;
        let c = self.pcy1;
        let d = self.friction(fz, lambda_mu) * fz;
        let e = self.pey1 + self.pey2 * dfz;
        let k = self.cornering_stiffness(fz);
        Factors {
            b: k / (c * d),
            c,
            d,
            e,
            k,
        }
    }

    /// Lateral force [N] of one tyre at slip angle `alpha` [rad] and load `fz` [N] on a road of
    /// friction `lambda_mu`; 0 for a tyre without load (fz <= 0).
    pub fn lateral_force(&self, alpha: f64, fz: f64, lambda_mu: f64) -> f64 {
        if fz <= 0.0 {
            return 0.0;
        }
        let f = self.factors(fz, lambda_mu);
        let ba = f.b * alpha;
        f.d * (f.c * (ba - f.e * (ba - ba.atan())).atan()).sin()
    }

    /// Lateral force [N] of an axle with `per_side` tyres on each side at slip angle `alpha`, each
    /// tyre of side k at the load `loads[k]` [N]: n (F_y(alpha, loads[0]) + F_y(alpha, loads[1]))
    /// (the single unit's axles and the tractor-semitrailer's axle groups).
    pub fn axle_force(&self, alpha: f64, loads: [f64; 2], per_side: f64, lambda_mu: f64) -> f64 {
        per_side
            * (self.lateral_force(alpha, loads[0], lambda_mu)
                + self.lateral_force(alpha, loads[1], lambda_mu))
    }

    /// Whether a tyre at load `fz` [N] is at or past its peak slip at slip angle `alpha` (its
    /// friction limit: "sliding"); never without load.
    pub fn past_peak(&self, alpha: f64, fz: f64, lambda_mu: f64) -> bool {
        fz > 0.0
            && self
                .peak_slip(fz, lambda_mu)
                .is_some_and(|p| alpha.abs() >= p)
    }

    /// The slip angle [rad] at which the force peaks (F_y = D) at load `fz` > 0: where the
    /// argument C atan(x) reaches pi/2, x = B alpha - E (B alpha - atan(B alpha)) =
    /// tan(pi / (2 C)), solved for B alpha by Newton's method (x is increasing in B alpha for
    /// E < 1). None when C <= 1 (no peak: the force rises to D only at infinite slip).
    pub fn peak_slip(&self, fz: f64, lambda_mu: f64) -> Option<f64> {
        let f = self.factors(fz, lambda_mu);
        if f.c <= 1.0 || f.e >= 1.0 {
            return None;
        }
        let target = (std::f64::consts::FRAC_PI_2 / f.c).tan();
        let mut u = target;
        for _ in 0..60 {
            let g = u - f.e * (u - u.atan()) - target;
            let dg = 1.0 - f.e * (1.0 - 1.0 / (1.0 + u * u));
            let step = g / dg;
            u -= step;
            if step.abs() <= 1e-15 * u.abs().max(1.0) {
                break;
            }
        }
        Some(u / f.b)
    }
}

/// Tyres per side of the single unit's two axles (front, rear): singles or duals.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TyresPerSide {
    pub front: u32,
    pub rear: u32,
}

impl Default for TyresPerSide {
    /// Single front tyres, dual rear tyres (a two-axle tank truck).
    fn default() -> Self {
        Self { front: 1, rear: 2 }
    }
}

impl TyresPerSide {
    /// Refuses a count of 0 or more than 4 per side (by name, with the limit).
    pub fn validate(&self) -> Result<(), ParamError> {
        for (name, n) in [
            ("tyres_per_side.front", self.front),
            ("tyres_per_side.rear", self.rear),
        ] {
            if !(1..=4).contains(&n) {
                return Err(ParamError::new(
                    name,
                    f64::from(n),
                    "must be 1 (singles) to 4 tyres per side",
                ));
            }
        }
        Ok(())
    }
}

/// Refuses a road friction lambda_mu outside (0, 2] (by name, with the limit).
pub fn check_road_friction(lambda_mu: f64) -> Result<f64, ParamError> {
    if lambda_mu.is_finite() && lambda_mu > 0.0 && lambda_mu <= 2.0 {
        Ok(lambda_mu)
    } else {
        Err(ParamError::new(
            "road_friction",
            lambda_mu,
            "must lie in (0, 2] (1 = the tyre data's dry road, about 0.3-0.5 wet or icy)",
        ))
    }
}

/// The cornering stiffness [N/rad] of an axle of `per_side` tyres on each side at the axle load
/// `axle_load` [N] shared equally by its 2 `per_side` tyres: 2 n K(F_z / (2 n)).
pub fn axle_cornering_stiffness(tyre: &MagicFormula, axle_load: f64, per_side: u32) -> f64 {
    let n = f64::from(2 * per_side);
    n * tyre.cornering_stiffness(axle_load / n)
}

#[cfg(test)]
mod tests {
    use super::*;
    const T: MagicFormula = TRUCK_315_80_R22_5;

    /// The slope at zero slip is K in closed form, at several loads and frictions (central
    /// difference of the formula against K = |PKY1| F_z0 sin(2 atan(F_z / (PKY2 F_z0)))).
    #[test]
    fn slope_at_zero_slip_is_k() {
        for fz in [5e3, 20e3, 35e3, 60e3] {
            for mu in [0.3, 1.0, 1.7] {
                let h = 1e-7;
                let slope = (T.lateral_force(h, fz, mu) - T.lateral_force(-h, fz, mu)) / (2.0 * h);
                let k = 10.289 * 35e3 * (2.0 * (fz / (3.3343 * 35e3)).atan()).sin();
                assert!((slope - k).abs() <= 1e-6 * k, "{fz} {mu}: {slope} {k}");
            }
        }
        // At the nominal load K = 10.289 F_z0 sin(2 atan(1 / 3.3343)) = 198180.46 N/rad
        // (evaluated apart, in Python).
        let k0 = T.cornering_stiffness(35e3);
        assert!((k0 - 198_180.46).abs() < 0.01, "{k0}");
    }

    /// The largest force over slip is D = mu_y F_z, reached at the peak slip; far past it the
    /// force tends to D sin(C pi / 2); forces are odd in the slip; no load, no force.
    #[test]
    fn peak_and_large_slip_limit() {
        for fz in [5e3, 20e3, 35e3, 60e3] {
            for mu in [0.3, 1.0] {
                let d = (0.73957 - 0.075004 * (fz - 35e3) / 35e3) * mu * fz;
                let mut best: f64 = 0.0;
                for i in 0..=200_000 {
                    let a = i as f64 * 1e-5;
                    best = best.max(T.lateral_force(a, fz, mu));
                }
                assert!(
                    best <= d * (1.0 + 1e-12) && best >= d * (1.0 - 1e-9),
                    "{best} {d}"
                );
                let ap = T.peak_slip(fz, mu).unwrap();
                assert!((T.lateral_force(ap, fz, mu) - d).abs() <= 1e-9 * d);
                assert_eq!(T.lateral_force(-ap, fz, mu), -T.lateral_force(ap, fz, mu));
                let lim = d * (1.5874 * std::f64::consts::FRAC_PI_2).sin();
                let far = T.lateral_force(1e9, fz, mu);
                assert!((far - lim).abs() <= 1e-6 * d, "{far} {lim}");
            }
        }
        assert_eq!(T.lateral_force(0.1, 0.0, 1.0), 0.0);
        assert_eq!(T.lateral_force(0.1, -10.0, 1.0), 0.0);
    }

    /// Load sensitivity: the friction coefficient falls with load as PDY2 says (mu_y at twice the
    /// nominal load is PDY1 + PDY2), K peaks at F_z = PKY2 F_z0 with |PKY1| F_z0, and the force
    /// at a given slip grows less than in proportion to the load.
    #[test]
    fn load_sensitivity() {
        assert!((T.friction(70e3, 1.0) - (0.73957 - 0.075004)).abs() < 1e-15);
        assert!((T.friction(35e3, 0.5) - 0.5 * 0.73957).abs() < 1e-15);
        let kmax = T.cornering_stiffness(3.3343 * 35e3);
        assert!((kmax - 10.289 * 35e3).abs() < 1e-6 * kmax);
        assert!(T.cornering_stiffness(3.0 * 35e3) < kmax);
        assert!(T.cornering_stiffness(3.6 * 35e3) < kmax);
        for a in [0.02, 0.1, 0.3] {
            let (f1, f2) = (T.lateral_force(a, 20e3, 1.0), T.lateral_force(a, 40e3, 1.0));
            assert!(f2 < 2.0 * f1 && f2 > f1, "{a}: {f1} {f2}");
        }
    }

    /// Road friction scales the peak and leaves the slope at zero slip alone.
    #[test]
    fn road_friction_scales_the_peak_only() {
        let (a, b) = (T.factors(25e3, 1.0), T.factors(25e3, 0.4));
        assert!((b.d - 0.4 * a.d).abs() < 1e-9 * a.d);
        assert_eq!(a.k, b.k);
        assert!((b.b * b.c * b.d - a.k).abs() < 1e-9 * a.k);
    }

    /// Bad parameters are refused by name with their limits.
    #[test]
    fn bad_parameters_are_refused() {
        for bad in [0.0, -0.5, 2.01, f64::NAN, f64::INFINITY] {
            let e = check_road_friction(bad).unwrap_err();
            assert_eq!(e.name, "road_friction");
            assert!(e.limit.contains("(0, 2]"), "{e}");
        }
        assert_eq!(check_road_friction(2.0).unwrap(), 2.0);
        let e = TyresPerSide { front: 0, rear: 2 }.validate().unwrap_err();
        assert_eq!(e.name, "tyres_per_side.front");
        let e = TyresPerSide { front: 1, rear: 0 }.validate().unwrap_err();
        assert_eq!(e.name, "tyres_per_side.rear");
        assert!(TyresPerSide::default().validate().is_ok());
    }
}
