//! The longitudinal slosh's bays (docs/model.md section 13): each compartment's surge masses from
//! the configuration and the modal source, and the four coordinates per compartment (mean and
//! spread of the bays' displacements and rates) that a host's integrator carries in Model
//! Exchange.

use super::{Field, LoadConfig, SurgeBodies, Vec3, MAX_BAYS, MAX_COMPARTMENTS, SURGE_STATES};
use crate::pendulum::{PendulumParams, SurgeTable};

/// Number of the surge's continuous coordinates for a host's integrator (Model Exchange): per
/// compartment the bays' mean displacement P and rate P', and the spread S (the front bay's
/// displacement less the mean) and its rate S' (docs/model.md section 13). The bays share
/// omega_x, zeta and m_x, and the specific force's x component is affine in x along the
/// compartment (f_x(r_j) = A - (w_y^2 + w_z^2) x_j), so u_j = P + eta_j S, u_j' = P' + eta_j S'
/// (eta_j the bay's offset from the bays' mean centre over the front bay's; eta = 1 in front)
/// holds at all times once it holds at the start (at rest it does): the four coordinates carry
/// the bays exactly.
pub const SURGE_MODES: usize = 4 * MAX_COMPARTMENTS;

/// The surge coordinates ([`SURGE_MODES`]), compartment k's (P, P', S, S') at `4 k`.
pub type SurgeModes = [f64; SURGE_MODES];

/// Interface names of the surge coordinates, in the order of [`SurgeModes`].
pub const SURGE_MODE_NAMES: [&str; SURGE_MODES] = [
    "surge_displacement_1",
    "surge_rate_1",
    "surge_spread_1",
    "surge_spread_rate_1",
    "surge_displacement_2",
    "surge_rate_2",
    "surge_spread_2",
    "surge_spread_rate_2",
    "surge_displacement_3",
    "surge_rate_3",
    "surge_spread_3",
    "surge_spread_rate_3",
    "surge_displacement_4",
    "surge_rate_4",
    "surge_spread_4",
    "surge_spread_rate_4",
];

/// The bays' offsets eta_j along x from their mean centre over the front bay's (eta_0 = 1) and
/// 1 / sum eta_j^2 (all 0 for one bay).
pub(super) fn bay_offsets(s: &SurgeBodies) -> ([f64; MAX_BAYS], f64) {
    let n = s.bays.max(1);
    let mean = s.centres[..n].iter().map(|c| c[0]).sum::<f64>() / n as f64;
    let mut eta = [0.0; MAX_BAYS];
    if s.bays < 2 {
        return (eta, 0.0);
    }
    let front = s.centres[0][0] - mean;
    let mut sq = 0.0;
    for j in 0..s.bays {
        eta[j] = (s.centres[j][0] - mean) / front;
        sq += eta[j] * eta[j];
    }
    (eta, 1.0 / sq)
}

/// (mean, slope) of per-bay values `v(j)` over the offsets `xi` (the slope: the least-squares
/// one, exact for values affine in the offsets).
pub(super) fn mean_and_slope<T: crate::vehicle::Real>(
    bays: usize,
    xi: &[f64; MAX_BAYS],
    inv_sq: f64,
    v: impl Fn(usize) -> T,
) -> (T, T)
where
    f64: std::ops::Add<T, Output = T>
        + std::ops::Sub<T, Output = T>
        + std::ops::Mul<T, Output = T>
        + std::ops::Div<T, Output = T>,
{
    let (mut mean, mut slope) = (T::cst(0.0), T::cst(0.0));
    for j in 0..bays {
        let x = v(j);
        mean = mean + x;
        slope = slope + xi[j] * x;
    }
    let inv_n = f64::recip(bays.max(1) as f64);
    (mean * inv_n, slope * inv_sq)
}

/// The per-bay states (u_j, u_j') of compartment coordinates `m` = (P, P', S, S').
pub(super) fn bays_of_modes<T: crate::vehicle::Real>(s: &SurgeBodies, m: &[T], uk: &mut [T])
where
    f64: std::ops::Add<T, Output = T>
        + std::ops::Sub<T, Output = T>
        + std::ops::Mul<T, Output = T>
        + std::ops::Div<T, Output = T>,
{
    let (xi, _) = bay_offsets(s);
    for j in 0..s.bays {
        uk[2 * j] = m[0] + xi[j] * m[2];
        uk[2 * j + 1] = m[1] + xi[j] * m[3];
    }
}

/// The per-bay surge states of the coordinates `m` (0 for a compartment without surge).
pub(super) fn bays_of<T: crate::vehicle::Real>(
    surge: &[SurgeBodies; MAX_COMPARTMENTS],
    n: usize,
    m: &[T; SURGE_MODES],
) -> [T; SURGE_STATES]
where
    f64: std::ops::Add<T, Output = T>
        + std::ops::Sub<T, Output = T>
        + std::ops::Mul<T, Output = T>
        + std::ops::Div<T, Output = T>,
{
    let mut u = [T::cst(0.0); SURGE_STATES];
    for k in 0..n {
        if surge[k].active() {
            bays_of_modes(
                &surge[k],
                &m[4 * k..4 * k + 4],
                &mut u[2 * k * MAX_BAYS..2 * (k + 1) * MAX_BAYS],
            );
        }
    }
    u
}

/// The surge coordinates of the per-bay states `u` (0 for a compartment without surge; the
/// spread 0 with one bay).
pub(super) fn modes_of(
    surge: &[SurgeBodies; MAX_COMPARTMENTS],
    n: usize,
    u: &[f64; SURGE_STATES],
) -> SurgeModes {
    let mut m = [0.0; SURGE_MODES];
    for k in 0..n {
        let s = &surge[k];
        if !s.active() {
            continue;
        }
        let (xi, inv_sq) = bay_offsets(s);
        let uk = &u[2 * k * MAX_BAYS..];
        let (p, q) = mean_and_slope(s.bays, &xi, inv_sq, |j| uk[2 * j]);
        let (pd, qd) = mean_and_slope(s.bays, &xi, inv_sq, |j| uk[2 * j + 1]);
        m[4 * k..4 * k + 4].copy_from_slice(&[p, pd, q, qd]);
    }
    m
}

/// d/dt of the surge coordinates `m` under `field`: (P', mean u_j'', S', spread of u_j'') per
/// compartment, u_j'' the bays' equation of motion ([`SurgeBodies::surge_ddot`]) at the bays'
/// states of `m`; 0 for a compartment without surge, and for the spread with one bay.
pub(super) fn modes_rhs_of<T: crate::vehicle::Real>(
    surge: &[SurgeBodies; MAX_COMPARTMENTS],
    n: usize,
    field: &Field<T>,
    m: &[T; SURGE_MODES],
) -> [T; SURGE_MODES]
where
    f64: std::ops::Add<T, Output = T>
        + std::ops::Sub<T, Output = T>
        + std::ops::Mul<T, Output = T>
        + std::ops::Div<T, Output = T>,
{
    let mut d = [T::cst(0.0); SURGE_MODES];
    let u = bays_of(surge, n, m);
    for k in 0..n {
        let s = &surge[k];
        if !s.active() {
            continue;
        }
        let (xi, inv_sq) = bay_offsets(s);
        let uk = &u[2 * k * MAX_BAYS..];
        let (pdd, qdd) = mean_and_slope(s.bays, &xi, inv_sq, |j| {
            s.surge_ddot(j, uk[2 * j], uk[2 * j + 1], field)
        });
        d[4 * k] = m[4 * k + 1];
        d[4 * k + 1] = pdd;
        if s.bays > 1 {
            d[4 * k + 2] = m[4 * k + 3];
            d[4 * k + 3] = qdd;
        }
    }
    d
}

/// The surge spring-masses of one compartment (docs/model.md section 13) of length `len` whose
/// centre is `centre` (relative to O, at the tank bottom's height) for pendulum parameters `p`:
/// `baffles_per_compartment + 1` equal bays, each with the first longitudinal mode of its length
/// from the modal solver (tabulated over the fill, [`SurgeTable`]). None in an empty or full
/// compartment or where the liquid is too thin to mesh.
pub(super) fn surge_bodies(
    c: &LoadConfig,
    p: &PendulumParams,
    len: f64,
    centre: Vec3<f64>,
) -> SurgeBodies {
    let d = p.level.height_fraction;
    if !(d > 0.0 && d < 1.0) || p.mass <= 0.0 {
        return SurgeBodies::NONE;
    }
    let bays = c.baffles_per_compartment + 1;
    let bay = len / bays as f64;
    let section = c.section();
    let Some([omega, frac, hb]) = SurgeTable::shared(section, bay).at(d) else {
        return SurgeBodies::NONE;
    };
    if !(omega > 0.0 && frac > 0.0 && omega.is_finite() && frac.is_finite() && hb.is_finite()) {
        return SurgeBodies::NONE;
    }
    let mut centres = [[0.0; 3]; MAX_BAYS];
    for (j, r) in centres.iter_mut().enumerate().take(bays) {
        *r = [
            centre[0] + 0.5 * len - (j as f64 + 0.5) * bay,
            centre[1],
            centre[2] + hb * section.b,
        ];
    }
    SurgeBodies {
        bays,
        m_x: frac.min(1.0) * p.mass / bays as f64,
        omega,
        zeta: c.longitudinal_damping_ratio,
        centres,
    }
}
