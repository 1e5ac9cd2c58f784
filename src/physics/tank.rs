//! Elliptical tank cross-section: fill conversions, level centroid and the centroid of the liquid
//! under a tilted free surface (docs/model.md section 2; paper Table 1 and eqs 3-8).
//!
//! The cross-section is the ellipse y^2/a^2 + z^2/b^2 = 1 with a the horizontal and b the vertical
//! semi-axis, origin at the tank centre. Lengths in m, angles in rad.
//!
//! Two fill measures exist: the paper's fill percentage is the fill-*height* fraction
//! D_h = h / (2b); the public interfaces take the fill-*volume* fraction D_v, what a loading gauge
//! reports. They are related through the half-angle alpha = acos(1 - 2 D_h):
//! D_v = (alpha - sin(alpha) cos(alpha)) / pi, the same for every a/b.

use std::f64::consts::PI;

use crate::params::{check_fraction, check_positive, ParamError};

/// Which centroid formula to use for a tilted free surface.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CentroidMethod {
    /// The exact centroid of the tilted segment (affine image of the circle's solution).
    #[default]
    Exact,
    /// The paper's eq (8): exact only for circles, understates the lateral shift for a/b > 1.
    PaperEq8,
}

/// The five tanks of the paper (Table 1): equal cross-sectional area 2.4 m^2, a/b = 1 ... 2.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TankPreset {
    T1,
    T2,
    T3,
    T4,
    T5,
}

impl TankPreset {
    /// All presets in order T1..T5.
    pub const ALL: [TankPreset; 5] = [Self::T1, Self::T2, Self::T3, Self::T4, Self::T5];
    /// Cross-sectional area shared by the presets [m^2].
    pub const AREA: f64 = 2.4;

    /// Ratio a/b of the preset.
    pub fn aspect_ratio(self) -> f64 {
        match self {
            Self::T1 => 1.0,
            Self::T2 => 1.25,
            Self::T3 => 1.5,
            Self::T4 => 1.75,
            Self::T5 => 2.0,
        }
    }

    /// The preset's label, "T1" ... "T5".
    pub fn name(self) -> &'static str {
        match self {
            Self::T1 => "T1",
            Self::T2 => "T2",
            Self::T3 => "T3",
            Self::T4 => "T4",
            Self::T5 => "T5",
        }
    }

    /// Parses "T1" ... "T5" (case-insensitive).
    pub fn parse(s: &str) -> Option<Self> {
        Self::ALL
            .into_iter()
            .find(|t| t.name().eq_ignore_ascii_case(s))
    }

    /// The preset's cross-section: a = sqrt(A z_r / pi), b = a / z_r.
    pub fn section(self) -> TankSection {
        let zr = self.aspect_ratio();
        let a = (Self::AREA * zr / PI).sqrt();
        TankSection { a, b: a / zr }
    }
}

/// Converts a fill-height fraction D_h in [0, 1] to the segment half-angle alpha in [0, pi].
pub fn alpha_from_height_fraction(d_h: f64) -> f64 {
    (1.0 - 2.0 * d_h).clamp(-1.0, 1.0).acos()
}

/// Fill-volume fraction of a horizontal elliptical tank filled to height fraction `d_h`.
pub fn volume_fraction(d_h: f64) -> f64 {
    let al = alpha_from_height_fraction(d_h);
    (al - al.sin() * al.cos()) / PI
}

/// Fill-height fraction for a fill-volume fraction `d_v` in [0, 1] (inverse of [`volume_fraction`]).
///
/// Solves 2 alpha - sin(2 alpha) = 2 pi D_v by safeguarded Newton iteration to machine precision.
pub fn height_fraction(d_v: f64) -> f64 {
    if d_v <= 0.0 {
        return 0.0;
    }
    if d_v >= 1.0 {
        return 1.0;
    }
    let target = 2.0 * PI * d_v;
    let (mut lo, mut hi) = (0.0_f64, PI);
    // Start from the cube-root asymptote near the ends, midpoint-ish in between.
    let mut al = if d_v < 0.5 {
        (1.5 * PI * d_v).cbrt().min(PI / 2.0)
    } else {
        PI - (1.5 * PI * (1.0 - d_v)).cbrt().min(PI / 2.0)
    };
    for _ in 0..100 {
        let f = 2.0 * al - (2.0 * al).sin() - target;
        if f < 0.0 {
            lo = al;
        } else {
            hi = al;
        }
        let df = 2.0 - 2.0 * (2.0 * al).cos();
        let mut next = al - f / df;
        if !(next > lo && next < hi && next.is_finite()) {
            next = 0.5 * (lo + hi);
        }
        if (next - al).abs() <= 1e-15 * PI {
            al = next;
            break;
        }
        al = next;
    }
    (1.0 - al.cos()) / 2.0
}

/// An elliptical tank cross-section with semi-axes `a` (horizontal) and `b` (vertical), in m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TankSection {
    /// Horizontal semi-axis [m].
    pub a: f64,
    /// Vertical semi-axis [m].
    pub b: f64,
}

/// The liquid at rest (level free surface) for one fill.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Level {
    /// Fill-volume fraction D_v [-].
    pub volume_fraction: f64,
    /// Fill-height fraction D_h = h / (2b) [-].
    pub height_fraction: f64,
    /// Segment half-angle alpha = acos(1 - 2 D_h) [rad].
    pub alpha: f64,
    /// Depth of the liquid centroid below the tank centre, b_cg [m].
    pub b_cg: f64,
    /// Height of the liquid centroid above the tank bottom, h_cg0 = b - b_cg [m].
    pub h_cg0: f64,
}

impl TankSection {
    /// A validated section: both semi-axes finite and positive.
    pub fn new(a: f64, b: f64) -> Result<Self, ParamError> {
        check_positive("tank_half_width", a)?;
        check_positive("tank_half_height", b)?;
        Ok(Self { a, b })
    }

    /// Aspect ratio z_r = a / b.
    pub fn aspect_ratio(&self) -> f64 {
        self.a / self.b
    }

    /// Cross-sectional area pi a b [m^2].
    pub fn area(&self) -> f64 {
        PI * self.a * self.b
    }

    /// Liquid mass [kg] for a tank of `length` [m], liquid `density` [kg/m^3] and volume fraction.
    pub fn liquid_mass(&self, length: f64, density: f64, volume_fraction: f64) -> f64 {
        density * length * self.area() * volume_fraction
    }

    /// The level liquid at a volume fraction in [0, 1] (validated).
    pub fn level(&self, volume_fraction: f64) -> Result<Level, ParamError> {
        check_fraction("fill", volume_fraction)?;
        Ok(self.level_at_height(height_fraction(volume_fraction)))
    }

    /// The level liquid at a fill-height fraction D_h in [0, 1] (not validated).
    pub fn level_at_height(&self, d_h: f64) -> Level {
        let alpha = alpha_from_height_fraction(d_h);
        let seg = alpha - alpha.sin() * alpha.cos();
        let b_cg = if seg > 0.0 {
            2.0 * self.b * alpha.sin().powi(3) / (3.0 * seg)
        } else {
            // Empty tank: the centroid limit is the bottom point.
            self.b
        };
        Level {
            volume_fraction: seg / PI,
            height_fraction: d_h,
            alpha,
            b_cg,
            h_cg0: self.b - b_cg,
        }
    }

    /// Height of the tilted free surface where it crosses the tank's vertical axis (centre origin),
    /// for slope S = tan(theta_s): h(S) = b (2 D_h - 1) sqrt(1 + a^2 S^2 / b^2).
    pub fn surface_height(&self, level: &Level, slope: f64) -> f64 {
        self.b
            * (2.0 * level.height_fraction - 1.0)
            * (1.0 + (self.a * slope / self.b).powi(2)).sqrt()
    }

    /// Lateral coordinates y1 <= y2 where the free surface z = S y + h meets the wall (eq 6).
    /// Returns `None` when the line misses the ellipse (empty or full tank).
    pub fn wall_intersections(&self, slope: f64, h: f64) -> Option<(f64, f64)> {
        let (a, b) = (self.a, self.b);
        let den = a * a * slope * slope + b * b;
        let disc = a * a * slope * slope + b * b - h * h;
        if disc < 0.0 {
            return None;
        }
        let root = a * b * disc.sqrt();
        let c = -a * a * slope * h;
        Some(((c - root) / den, (c + root) / den))
    }

    /// Centroid (Y1, Z1) of the liquid with the free surface tilted by `theta_s` [rad]
    /// (surface rising toward +y for theta_s > 0, so the liquid shifts toward +y).
    /// Y1 is lateral from the tank's vertical axis, Z1 the height above the tank bottom, both in m.
    ///
    /// `Exact`: theta' = atan2((a/b) sin theta_s, cos theta_s), Y1 = (a/b) b_cg sin theta',
    /// Z1 = b - b_cg cos theta'. `PaperEq8` uses theta_s in place of theta'.
    pub fn centroid(&self, level: &Level, theta_s: f64, method: CentroidMethod) -> (f64, f64) {
        let th = match method {
            CentroidMethod::Exact => (self.aspect_ratio() * theta_s.sin()).atan2(theta_s.cos()),
            CentroidMethod::PaperEq8 => theta_s,
        };
        (
            self.aspect_ratio() * level.b_cg * th.sin(),
            self.b - level.b_cg * th.cos(),
        )
    }
}

coded_enum!(TankPreset);

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn presets_have_equal_area() {
        for t in TankPreset::ALL {
            assert_relative_eq!(t.section().area(), 2.4, max_relative = 1e-12);
            assert_relative_eq!(
                t.section().aspect_ratio(),
                t.aspect_ratio(),
                max_relative = 1e-12
            );
        }
        // docs/model.md's table, given to 4 decimals (some rounded, some truncated).
        let table = [
            (0.8740, 0.8740),
            (0.9772, 0.7817),
            (1.0705, 0.7137),
            (1.1562, 0.6607),
            (1.2361, 0.6180),
        ];
        for (t, (a, b)) in TankPreset::ALL.into_iter().zip(table) {
            let s = t.section();
            assert!(
                (s.a - a).abs() < 1e-4 && (s.b - b).abs() < 1e-4,
                "{t:?}: {s:?}"
            );
        }
    }

    #[test]
    fn height_volume_roundtrip() {
        for i in 0..=1000 {
            let d_h = i as f64 / 1000.0;
            let d_v = volume_fraction(d_h);
            assert!((height_fraction(d_v) - d_h).abs() < 1e-9, "d_h {d_h}");
        }
    }
}
