//! The improved quasi-static method's amplification coefficients (docs/model.md section 3, eqs
//! 16-22): C_H, C_V, F_H, F_V as poly22 fits in fill height D and a_y (g), clamped to their fitted
//! box and tapered linearly to 1 as D goes from 0.8 to 1.

use crate::tank::TankPreset;

/// Fitted box of the amplification coefficients: fill-height fraction D.
pub const FIT_FILL: (f64, f64) = (0.4, 0.8);
/// Fitted box of the amplification coefficients: lateral acceleration [g].
pub const FIT_ACCEL: (f64, f64) = (0.1, 0.4);

/// The poly22 fits of the amplification coefficients as printed in the paper (docs/model.md
/// section 3): indexed `[tank T1..T5][C_H, C_V, F_H, F_V][c0..c5]`, value
/// `c0 + c1 D + c2 a + c3 D^2 + c4 D a + c5 a^2` with D the fill-height fraction and a the lateral
/// acceleration in g.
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

pub(super) fn tank_index(tank: TankPreset) -> usize {
    TankPreset::ALL
        .iter()
        .position(|t| *t == tank)
        .expect("preset in ALL")
}

/// Values and a_y-derivatives of [C_H, C_V, F_H, F_V] for one tank's fits.
pub(super) fn amplification_raw(
    fits: &[[f64; 6]; 4],
    d_h: f64,
    a: f64,
) -> ([f64; 4], [f64; 4], bool) {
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
