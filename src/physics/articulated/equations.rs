//! Equations of motion of the tractor tank-semitrailer (docs/model.md section 8): Kane's form
//! (equivalently Lagrange's with the hitch built into the kinematics) with the rigid bodies'
//! inertia linearised in the roll angles about straight running, and the balls' exact in their
//! pendulum angles and the tank's roll: their partial velocities follow section 4's elliptic path
//! in the rolling tank (docs/model.md section 8.2, item 5), so that each compartment's pendulum
//! row is the load element's trammel pendulum
//! ([`crate::liquid::equations::path_balance`], one implementation). The applied forces (gravity,
//! the lateral loads of the prescribed or centripetal acceleration, tyres, kingpin, springs,
//! dampers) keep the exact lever arms of section 3's roll-plane geometry: M(q) u' = f(q, u,
//! inputs). Without sloshing liquid M is constant for one fill and mode and inverted once; with
//! it each evaluation assembles M(theta, th_s3) and solves ([`Bodies::mass_matrix`]).
//!
//! Generalised speeds u = [v_1, r_1, Gamma', th_s1', th_s2', th_s3', th_u1', th_u2', th_u3',
//! theta_1' .. theta_4'] and coordinates q = [Gamma, th_s1..3, th_u1..3, theta_1..4]; the state is
//! x = [u, q] (24 values). ISO 8855 signs: y left, a_y > 0 and roll > 0 in a left turn (roll leans
//! the bodies to the right, the outside), the same as section 3's "positive toward the outside".

use nalgebra::SMatrix;

use super::params::{ArticulatedParams, Geometry};
use crate::liquid::equations::{path, path_balance};
use crate::params::{LiquidModel, Mode, PendulumSource};
use crate::pendulum::{ModalTable, PendulumParams};
use crate::quasi_static::N_COMPARTMENTS;
use crate::tank::TankSection;
use crate::tyre::{Tyres, TRUCK_315_80_R22_5};
use crate::{trig, G};

/// Number of generalised speeds.
pub const NU: usize = 13;
/// Number of states (speeds and coordinates).
pub const NX: usize = 24;
/// State vector [u, q].
pub type State = nalgebra::SVector<f64, NX>;
/// Vector of generalised speeds or forces.
pub type Speeds = nalgebra::SVector<f64, NU>;
/// Mass matrix.
pub type MassMatrix = SMatrix<f64, NU, NU>;

/// Indices into [`State`].
pub mod idx {
    /// Tractor lateral velocity at its centre of mass v_1 [m/s].
    pub const V1: usize = 0;
    /// Tractor yaw rate r_1 [rad/s].
    pub const R1: usize = 1;
    /// Articulation rate Gamma' [rad/s].
    pub const GAMMA_DOT: usize = 2;
    /// Sprung roll rates th_s1'..th_s3' (3..5).
    pub const S_DOT: usize = 3;
    /// Unsprung roll rates th_u1'..th_u3' (6..8).
    pub const U_DOT: usize = 6;
    /// Pendulum rates theta_1'..theta_4' (9..12).
    pub const TH_DOT: usize = 9;
    /// Articulation angle Gamma = psi_1 - psi_2 [rad] (> 0 in a steady left turn).
    pub const GAMMA: usize = 13;
    /// Sprung roll angles th_s1..th_s3 (14..16).
    pub const S: usize = 14;
    /// Unsprung roll angles th_u1..th_u3 (17..19).
    pub const U: usize = 17;
    /// Pendulum angles theta_1..theta_4 (20..23).
    pub const TH: usize = 20;
    /// Offset from a generalised speed (index >= 2) to its coordinate.
    pub const Q_OFFSET: usize = 11;
}

/// State names in the order of [`State`].
pub const STATE_NAMES: [&str; NX] = [
    "tractor_lateral_velocity",
    "yaw_rate",
    "articulation_rate",
    "roll_rate_1",
    "roll_rate_2",
    "roll_rate_3",
    "unsprung_roll_rate_1",
    "unsprung_roll_rate_2",
    "unsprung_roll_rate_3",
    "pendulum_rate_1",
    "pendulum_rate_2",
    "pendulum_rate_3",
    "pendulum_rate_4",
    "articulation_angle",
    "roll_angle_1",
    "roll_angle_2",
    "roll_angle_3",
    "unsprung_roll_angle_1",
    "unsprung_roll_angle_2",
    "unsprung_roll_angle_3",
    "pendulum_angle_1",
    "pendulum_angle_2",
    "pendulum_angle_3",
    "pendulum_angle_4",
];

/// Lever arms of the applied forces in the roll angles th_s, th_u (the pendulum angles are always
/// exact).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum RollGeometry {
    /// Exact: sin and cos of the roll angles (the default).
    #[default]
    Exact,
    /// Section 3's small-angle forms: sin th -> th, cos th -> 1, so that the static equations are
    /// section 3's (10)-(11) term by term.
    SmallAngle,
}

impl RollGeometry {
    pub const ALL: [RollGeometry; 2] = [RollGeometry::Exact, RollGeometry::SmallAngle];
    /// Interface name: `exact`, `small_angle`.
    pub fn name(self) -> &'static str {
        match self {
            RollGeometry::Exact => "exact",
            RollGeometry::SmallAngle => "small_angle",
        }
    }
}

/// One compartment's liquid at its fill.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Compartment {
    pub pendulum: PendulumParams,
    /// Fixed mass above roll centre 3 [m].
    pub z_fixed: f64,
    /// Tank centre above roll centre 3, B [m].
    pub b_centre: f64,
    /// Slosh damping c_theta [N m s/rad] and c_theta / m_p [m^2/s] (0 without a ball).
    pub c_th: f64,
    pub c_over_m: f64,
    /// Station behind the kingpin [m].
    pub xi: f64,
    /// Whether theta is a degree of freedom (sloshing cargo, 0 < fill < 1).
    pub active: bool,
}

/// Everything the right-hand side needs at one fill and mode (derived, never in a snapshot).
#[derive(Debug, Clone, PartialEq)]
pub struct Bodies {
    pub mode: Mode,
    pub roll_geometry: RollGeometry,
    pub speed: f64,
    pub inv_speed: f64,
    pub geometry: Geometry,
    pub compartments: [Compartment; N_COMPARTMENTS],
    /// Static axle loads W_1..W_3 [N] and kingpin load W_5 [N].
    pub w_axle: [f64; 3],
    pub w_5: f64,
    /// Masses M_i = W_i / g carried by each axle group [kg] and by the kingpin [kg].
    pub m_axle: [f64; 3],
    pub m_5: f64,
    /// Semitrailer mass m_2 (tare, liquid, axle group) [kg] and its centre behind the kingpin [m].
    pub trailer_mass: f64,
    pub trailer_xi: f64,
    /// Sum of m z over the rigid particles of each sprung body (above its roll centre) [kg m].
    pub mz: [f64; 3],
    /// Mass of each sprung body's particles (with the balls) [kg].
    pub m_body: [f64; 3],
    /// Kingpin heights above the roll centres z_fr, z_52, z_53 [m].
    pub z_k: [f64; 3],
    pub kappa_fr: f64,
    pub z_u: [f64; 3],
    pub r_t: [f64; 3],
    pub k_f: [f64; 3],
    pub k_t: [f64; 3],
    pub k_tr: f64,
    pub k_c: f64,
    pub c_f: [f64; 3],
    pub c_t: [f64; 3],
    /// Tyre moment limits W_i T_i / 2 [N m].
    pub lim: [f64; 3],
    pub cornering: [f64; 3],
    /// Sum over all particles of m times the base partial velocities (P in docs/model.md 8.3).
    pub p_base: [f64; 3],
    /// Linear lever of the kingpin force on each speed (g_K) and the trailer's momentum row (h_K).
    pub g_k: Speeds,
    pub h_k: Speeds,
    /// Which generalised speeds are degrees of freedom.
    pub active: [bool; NU],
    /// The mass matrix with every ball at theta = 0 (inactive rows replaced by identity rows) and
    /// its inverse: the whole mass matrix when no compartment sloshes.
    pub m: MassMatrix,
    pub m_inv: MassMatrix,
    /// Whether some compartment has a ball (then the mass matrix depends on its angle,
    /// [`Bodies::mass_matrix`], and each evaluation solves with it).
    pub sloshing: bool,
    /// The constant blocks of the sloshing solve (None without sloshing liquid).
    pub blocks: Option<SloshBlocks>,
    /// Tank bottom above roll centre 3 [m].
    pub z_bottom: f64,
    /// The axle groups' lateral tyre model ([`AxleTyres`]; linear from [`Bodies::new`]).
    pub tyres: AxleTyres,
}

/// The lateral tyre model of the tractor-semitrailer's three axle groups (docs/model.md section
/// 11.4): linear, F_i = C_i alpha_i (section 8), or the pure-slip Magic Formula of section 11.1
/// per tyre ([`crate::tyre::TRUCK_315_80_R22_5`]), each side of a group carrying its static share
/// W_i / 2 moved by the tyre roll moment: W_i (1 +- LTR_i) / 2 over its `tyres_per_side` tyres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxleTyres {
    pub tyres: Tyres,
    /// lambda_mu [-], refused outside (0, 2] ([`crate::tyre::check_road_friction`]).
    pub road_friction: f64,
    /// Tyres per side of axle groups 1-3 (1: singles; two axles of duals: 4).
    pub tyres_per_side: [u32; 3],
}

impl Default for AxleTyres {
    /// Linear tyres on a dry road; a steer axle of singles and two-axle groups of duals.
    fn default() -> Self {
        Self {
            tyres: Tyres::Linear,
            road_friction: 1.0,
            tyres_per_side: [1, 4, 4],
        }
    }
}

/// The names of the tyre counts per side of axle groups 1-3.
pub const TYRES_PER_SIDE_NAMES: [&str; 3] =
    ["tyres_per_side_1", "tyres_per_side_2", "tyres_per_side_3"];

impl AxleTyres {
    /// Refuses a road friction outside (0, 2] and a tyre count outside 1-12 per side, by name
    /// with the limit.
    pub fn validate(&self) -> Result<(), crate::params::ParamError> {
        crate::tyre::check_road_friction(self.road_friction)?;
        for (name, n) in TYRES_PER_SIDE_NAMES.iter().zip(self.tyres_per_side) {
            if !(1..=12).contains(&n) {
                return Err(crate::params::ParamError::new(
                    name,
                    f64::from(n),
                    "must be 1 to 12 tyres per side of an axle group",
                ));
            }
        }
        Ok(())
    }
}

/// The part of one evaluation of the applied forces that does not depend on the steer
/// ([`Bodies::assemble`]); [`Bodies::finish_forces`] completes it for any road-wheel angle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteerFree {
    /// The forces without the steer axle's tyre force.
    pub f: Speeds,
    /// The steer axle's slip angle without the road-wheel angle, (v_1 + a r_1) / V.
    pub slip: f64,
    /// r_t1 cos th_u1: the steer axle's tyre-force lever in the th_u1 row.
    pub lever_u1: f64,
    /// The steer axle's unsprung roll th_u1 (its sides' loads, for the Magic Formula).
    pub u1: f64,
    /// With sloshing liquid, what the solve needs of the state ([`Bodies::schur`]).
    pub schur: Schur,
}

impl Default for SteerFree {
    fn default() -> Self {
        Self {
            f: Speeds::zeros(),
            slip: 0.0,
            lever_u1: 0.0,
            u1: 0.0,
            schur: Schur::default(),
        }
    }
}

/// One ball's exact partial velocities (docs/model.md section 8.2, item 5) at sine and cosine
/// `st`, `ct` of its angle and `roll` = (sine, cosine) of the tank's roll th_s3, on the speeds
/// [v_1, r_1, Gamma', th_s3', th_u3', theta_c']: lateral W_Y (w_0 at theta = 0 and no roll) and
/// vertical W_Z. The ball is at R(th_s3) r(theta) from roll centre 3, r = (a_p sin theta, B -
/// b_p cos theta), so its partials on th_s3' and theta_c' are R J r and R dr/dtheta (J turns a
/// vector by 90 degrees); roll centre 3 and the base keep the partials of straight running.
#[inline(always)]
fn ball_partials(
    base: [f64; 3],
    cp: &Compartment,
    z_u3: f64,
    st: f64,
    ct: f64,
    roll: (f64, f64),
) -> ([f64; 6], [f64; 6], [f64; 6]) {
    let p = &cp.pendulum;
    let (ap, bp, b) = (p.a_p, p.b_p, cp.b_centre);
    let (ss, cs) = roll;
    let (y, z) = (ap * st, b - bp * ct);
    let (ty, tz) = (ap * ct, bp * st);
    let w0 = [base[0], base[1], base[2], -(b - bp), -z_u3, ap];
    let wy = [
        base[0],
        base[1],
        base[2],
        -(y * ss + z * cs),
        -z_u3,
        ty * cs - tz * ss,
    ];
    let wz = [0.0, 0.0, 0.0, y * cs - z * ss, 0.0, ty * ss + tz * cs];
    (w0, wy, wz)
}

/// The known part (no accelerations) of one ball's acceleration in the road frame, d/dt(W) . u:
/// R(th_s3) (-th_s3'^2 r + 2 th_s3' theta' J dr/dtheta + theta'^2 d2r/dtheta2) with
/// [`ball_partials`]' r, J and `roll` (the centripetal, Coriolis and path-curvature terms of
/// the ball's motion relative to roll centre 3): lateral and vertical.
#[inline(always)]
fn ball_velocity_terms(
    cp: &Compartment,
    st: f64,
    ct: f64,
    roll: (f64, f64),
    sd3: f64,
    thd: f64,
) -> (f64, f64) {
    let p = &cp.pendulum;
    let (ss, cs) = roll;
    let (sd2, td2, cross) = (sd3 * sd3, thd * thd, 2.0 * sd3 * thd);
    let vy = -st * (p.a_p * (sd2 + td2) + p.b_p * cross);
    let vz = ct * (p.a_p * cross + p.b_p * td2) - sd2 * (cp.b_centre - p.b_p * ct);
    (vy * cs - vz * ss, vy * ss + vz * cs)
}

/// m v for fixed sizes, column by column (the compiler keeps it in registers and vectorises it;
/// nalgebra's generic product is not inlined in the hot path).
#[inline(always)]
pub fn mat_vec<const R: usize, const C: usize>(
    m: &SMatrix<f64, R, C>,
    v: &nalgebra::SVector<f64, C>,
) -> nalgebra::SVector<f64, R> {
    let mut out = [0.0; R];
    let data = m.as_slice();
    for k in 0..C {
        let vk = v[k];
        let col = &data[k * R..(k + 1) * R];
        for i in 0..R {
            out[i] += col[i] * vk;
        }
    }
    nalgebra::SVector::from(out)
}

/// Base partial velocities [v_1, r_1, Gamma'] of a tractor station x (forward of its centre).
#[inline]
pub fn tractor_base(x: f64) -> [f64; 3] {
    [1.0, x, 0.0]
}

/// Base partial velocities of a semitrailer station xi behind the kingpin.
#[inline]
pub fn trailer_base(g: &Geometry, xi: f64) -> [f64; 3] {
    [1.0, -(g.d1 + xi), xi]
}

/// The speeds whose rows and columns of the mass matrix do not depend on the pendulum angles
/// (every one but th_s3' and the theta_c'), and those that do (docs/model.md section 8.2, item 5).
pub const X_SPEEDS: [usize; 8] = [0, 1, 2, 3, 4, 6, 7, 8];
pub const Y_SPEEDS: [usize; 5] = [5, 9, 10, 11, 12];

/// The constant blocks of the mass matrix for the solve with the balls' exact partials
/// ([`Bodies::solve_sloshing`]): with X = [`X_SPEEDS`] and Y = [`Y_SPEEDS`], M(theta) =
/// [[M_XX, M0_XY T], [T^T M0_YX, M_YY(theta)]] with M_XX constant and T(theta) sparse, so the
/// Schur complement on Y is M_YY(theta) - T^T S0 T with S0 = M0_YX M_XX^-1 M0_XY constant.
#[derive(Debug, Clone, PartialEq)]
pub struct SloshBlocks {
    /// M_XX^-1.
    pub xx_inv: SMatrix<f64, 8, 8>,
    /// M0_YX (theta = 0).
    pub yx: SMatrix<f64, 5, 8>,
    /// M_XX^-1 M0_XY.
    pub p0: SMatrix<f64, 8, 5>,
    /// S0 = M0_YX M_XX^-1 M0_XY.
    pub s0: SMatrix<f64, 5, 5>,
    /// M0_YY.
    pub yy: SMatrix<f64, 5, 5>,
}

/// T (its entries ts on u_s3 and tt on u_c per ball) and the Schur complement of one state's
/// mass matrix on Y ([`Bodies::schur`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Schur {
    pub s: SMatrix<f64, 5, 5>,
    pub ts: [f64; N_COMPARTMENTS],
    pub tt: [f64; N_COMPARTMENTS],
}

impl Default for Schur {
    fn default() -> Self {
        Self {
            s: SMatrix::identity(),
            ts: [0.0; N_COMPARTMENTS],
            tt: [1.0; N_COMPARTMENTS],
        }
    }
}

/// Solves s u = r for a 5 x 5 s by Gaussian elimination without pivoting (s is the Schur
/// complement of a mass matrix on its roll and pendulum block: its diagonal dominates).
#[inline(always)]
fn solve5(s: &SMatrix<f64, 5, 5>, r: nalgebra::SVector<f64, 5>) -> nalgebra::SVector<f64, 5> {
    let mut a = *s;
    let mut b = r;
    for k in 0..5 {
        let inv = 1.0 / a[(k, k)];
        for i in k + 1..5 {
            let l = a[(i, k)] * inv;
            for j in k + 1..5 {
                a[(i, j)] -= l * a[(k, j)];
            }
            b[i] -= l * b[k];
        }
    }
    for i in (0..5).rev() {
        let mut v = b[i];
        for j in i + 1..5 {
            v -= a[(i, j)] * b[j];
        }
        b[i] = v / a[(i, i)];
    }
    b
}

impl SloshBlocks {
    fn new(m: &MassMatrix, active: &[bool; NU]) -> Option<Self> {
        let xx = SMatrix::<f64, 8, 8>::from_fn(|i, j| m[(X_SPEEDS[i], X_SPEEDS[j])]);
        let xy = SMatrix::<f64, 8, 5>::from_fn(|i, j| m[(X_SPEEDS[i], Y_SPEEDS[j])]);
        let yx = SMatrix::<f64, 5, 8>::from_fn(|i, j| m[(Y_SPEEDS[i], X_SPEEDS[j])]);
        let yy = SMatrix::<f64, 5, 5>::from_fn(|i, j| m[(Y_SPEEDS[i], Y_SPEEDS[j])]);
        let mut xx_inv = xx.try_inverse()?;
        // An inactive speed's row is a unit row of M_XX, so exactly of its inverse (as for
        // `Bodies::m_inv`): its acceleration stays exactly 0.
        for (i, &xi) in X_SPEEDS.iter().enumerate() {
            if !active[xi] {
                for k in 0..8 {
                    xx_inv[(i, k)] = if i == k { 1.0 } else { 0.0 };
                }
            }
        }
        let p0 = xx_inv * xy;
        Some(Self {
            xx_inv,
            yx,
            p0,
            s0: yx * p0,
            yy,
        })
    }
}

impl Bodies {
    /// The bodies of `vehicle` with compartment `fills` (volume fractions) in `mode`.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        vehicle: &ArticulatedParams,
        tank: TankSection,
        mode: Mode,
        roll_geometry: RollGeometry,
        speed: f64,
        liquid: LiquidModel,
        source: PendulumSource,
        modal: Option<&ModalTable>,
        slosh_damping_ratio: f64,
        fills: &[f64; N_COMPARTMENTS],
    ) -> Result<Self, crate::params::ParamError> {
        let v = &vehicle.roll;
        let y = &vehicle.yaw;
        let g = vehicle.geometry();
        let hrc = v.roll_centre_heights();
        let z_bottom = v.tank_bottom - hrc[2];
        let lengths = v.compartment_lengths();
        let mut comps = [None; N_COMPARTMENTS];
        for c in 0..N_COMPARTMENTS {
            let p = match modal {
                Some(t) => {
                    PendulumParams::from_table(t, lengths[c], v.liquid_density, fills[c], liquid)?
                }
                None => PendulumParams::new(
                    tank,
                    lengths[c],
                    v.liquid_density,
                    fills[c],
                    source,
                    liquid,
                )?,
            };
            comps[c] = Some(Compartment {
                pendulum: p,
                z_fixed: z_bottom + p.h_f,
                b_centre: z_bottom + tank.b,
                c_th: p.damping_coefficient(slosh_damping_ratio),
                c_over_m: if p.has_slosh() {
                    p.damping_coefficient(slosh_damping_ratio) / p.pendulum_mass
                } else {
                    0.0
                },
                xi: g.xi_compartments[c],
                active: p.has_slosh(),
            });
        }
        let compartments = comps.map(|c| c.expect("set above"));

        // Particles: (mass, base partials, roll partials as (speed index, lever) pairs).
        let mut m = MassMatrix::zeros();
        let mut p_base = [0.0; 3];
        let mut h_k = Speeds::zeros();
        let mut add = |mass: f64,
                       base: [f64; 3],
                       roll: &[(usize, f64)],
                       trailer: bool,
                       m: &mut MassMatrix| {
            let mut w = Speeds::zeros();
            w[0] = base[0];
            w[1] = base[1];
            w[2] = base[2];
            for &(j, l) in roll {
                w[j] += l;
            }
            *m += mass * w * w.transpose();
            for k in 0..3 {
                p_base[k] += mass * base[k];
            }
            if trailer {
                h_k += mass * w;
            }
        };
        let (s1, s2, s3) = (idx::S_DOT, idx::S_DOT + 1, idx::S_DOT + 2);
        let (u1, u2, u3) = (idx::U_DOT, idx::U_DOT + 1, idx::U_DOT + 2);
        let zu = [v.z_u1, v.z_u2, v.z_u3];
        add(
            v.m_f,
            tractor_base(g.a),
            &[(s1, -v.z_r1), (u1, -zu[0])],
            false,
            &mut m,
        );
        add(
            v.m_r,
            tractor_base(-g.b),
            &[(s2, -v.z_r2), (u2, -zu[1])],
            false,
            &mut m,
        );
        add(v.m_u1, tractor_base(g.a), &[], false, &mut m);
        add(v.m_u2, tractor_base(-g.b), &[], false, &mut m);
        add(
            v.m_t,
            trailer_base(&g, g.xi_tare),
            &[(s3, -v.z_r3), (u3, -zu[2])],
            true,
            &mut m,
        );
        add(v.m_u3, trailer_base(&g, g.l2), &[], true, &mut m);
        let mut mz = [v.m_f * v.z_r1, v.m_r * v.z_r2, v.m_t * v.z_r3];
        let mut m_body = [v.m_f, v.m_r, v.m_t];
        let mut trailer_mass = v.m_t + v.m_u3;
        let mut trailer_moment = v.m_t * g.xi_tare + v.m_u3 * g.l2;
        let mut rods = 0.0;
        for (c, cp) in compartments.iter().enumerate() {
            let p = &cp.pendulum;
            let base = trailer_base(&g, cp.xi);
            add(
                p.fixed_mass,
                base,
                &[(s3, -cp.z_fixed), (u3, -zu[2])],
                true,
                &mut m,
            );
            mz[2] += p.fixed_mass * cp.z_fixed;
            if p.pendulum_mass > 0.0 {
                let th = idx::TH_DOT + c;
                add(
                    p.pendulum_mass,
                    base,
                    &[(s3, -(cp.b_centre - p.b_p)), (u3, -zu[2]), (th, p.a_p)],
                    true,
                    &mut m,
                );
            }
            m_body[2] += p.mass;
            trailer_mass += p.mass;
            trailer_moment += p.mass * cp.xi;
            rods += p.mass * lengths[c] * lengths[c] / 12.0;
        }
        // Own inertias: yaw of the tractor beyond its point masses, of the semitrailer tare and the
        // liquid rods (about r_2 = r_1 - Gamma'), roll of every body about its own centre.
        let point = (v.m_f + v.m_u1) * g.a * g.a + (v.m_r + v.m_u2) * g.b * g.b;
        m[(1, 1)] += y.tractor_yaw_inertia - point;
        let i2 = y.trailer_yaw_inertia + rods;
        m[(1, 1)] += i2;
        m[(1, 2)] -= i2;
        m[(2, 1)] -= i2;
        m[(2, 2)] += i2;
        let share = y.tractor_roll_inertia / (v.m_f + v.m_r);
        m[(s1, s1)] += share * v.m_f;
        m[(s2, s2)] += share * v.m_r;
        m[(s3, s3)] += y.trailer_roll_inertia;
        for i in 0..3 {
            m[(u1 + i, u1 + i)] += y.unsprung_roll_inertia[i];
        }

        // Static loads from the stations (moment balance of each unit): section 3's (9).
        let trailer_xi = trailer_moment / trailer_mass;
        let m_5 = trailer_mass * (1.0 - trailer_xi / g.l2);
        let m3 = trailer_mass - m_5;
        let front = v.m_f + v.m_u1;
        let rear = v.m_r + v.m_u2;
        let m_axle = [
            front + v.kappa_fr * m_5,
            rear + (1.0 - v.kappa_fr) * m_5,
            m3,
        ];
        let w_axle = m_axle.map(|x| x * G);
        let tracks = [v.t_1, v.t_2, v.t_3];
        let z_k = [v.h_5 - hrc[0], v.h_5 - hrc[1], v.h_5 - hrc[2]];
        let mut g_k = Speeds::zeros();
        g_k[s1] = v.kappa_fr * z_k[0];
        g_k[u1] = v.kappa_fr * zu[0];
        g_k[s2] = (1.0 - v.kappa_fr) * z_k[1];
        g_k[u2] = (1.0 - v.kappa_fr) * zu[1];
        g_k[s3] = -z_k[2];
        g_k[u3] = -zu[2];

        let mut active = [false; NU];
        for (j, a) in active.iter_mut().enumerate() {
            *a = match j {
                0..=2 => mode == Mode::Vehicle,
                3..=8 => mode != Mode::Tank,
                _ => compartments[j - idx::TH_DOT].active,
            };
        }
        // Vehicle mode: the kingpin force F_K = h_K . u' + ... enters the roll rows (M - g_K h_K^T).
        if mode == Mode::Vehicle {
            m -= g_k * h_k.transpose();
        }
        for j in 0..NU {
            if !active[j] {
                for k in 0..NU {
                    m[(j, k)] = 0.0;
                }
                m[(j, j)] = 1.0;
            }
        }
        let mut m_inv = m.try_inverse().ok_or_else(|| {
            crate::params::ParamError::new(
                "vehicle",
                f64::NAN,
                "mass matrix is singular (check the inertias)",
            )
        })?;
        // An inactive speed's row of M is a unit row, so is its row of the inverse: exactly, so
        // that its acceleration is its zero force and the speed stays zero (the elimination
        // leaves round-off there otherwise).
        for j in 0..NU {
            if !active[j] {
                for k in 0..NU {
                    m_inv[(j, k)] = if j == k { 1.0 } else { 0.0 };
                }
            }
        }
        let sloshing = compartments.iter().any(|c| c.active);
        let blocks = if sloshing {
            Some(SloshBlocks::new(&m, &active).ok_or_else(|| {
                crate::params::ParamError::new(
                    "vehicle",
                    f64::NAN,
                    "mass matrix is singular (check the inertias)",
                )
            })?)
        } else {
            None
        };
        let bodies = Self {
            mode,
            roll_geometry,
            speed,
            inv_speed: if mode == Mode::Vehicle {
                1.0 / speed
            } else {
                0.0
            },
            geometry: g,
            compartments,
            w_axle,
            w_5: m_5 * G,
            m_axle,
            m_5,
            trailer_mass,
            trailer_xi,
            mz,
            m_body,
            z_k,
            kappa_fr: v.kappa_fr,
            z_u: zu,
            r_t: [v.r_t1, v.r_t2, v.r_t3],
            k_f: [v.k_f1, v.k_f2, v.k_f3],
            k_t: [v.k_t1, v.k_t2, v.k_t3],
            k_tr: v.k_tr,
            k_c: v.k_c,
            c_f: y.suspension_damping,
            c_t: y.tyre_damping,
            lim: std::array::from_fn(|i| w_axle[i] * tracks[i] / 2.0),
            cornering: y.cornering_stiffness,
            p_base,
            g_k,
            h_k,
            active,
            m,
            m_inv,
            sloshing,
            blocks,
            z_bottom,
            tyres: AxleTyres::default(),
        };
        Ok(bodies)
    }
    /// Tyre roll moment of axle i at unsprung roll `u`: k_ti u limited to +-W_i T_i / 2 (lift-off).
    #[inline(always)]
    pub fn tyre_moment(&self, i: usize, u: f64) -> f64 {
        (self.k_t[i] * u).clamp(-self.lim[i], self.lim[i])
    }

    /// Lateral tyre forces F_1..F_3 [N] without the steer axle's: in vehicle mode F_1 = 0 (the
    /// road-wheel angle's part, added by [`Bodies::finish_forces`]) and F_2, F_3 by the tyres of
    /// [`Bodies::tyres`] at the slip angles [`Bodies::slip_angles`]; otherwise the static shares
    /// M_i a_y of the prescribed acceleration.
    #[inline(always)]
    pub fn steer_free_tyre_forces(&self, x: &State, a_y: f64) -> [f64; 3] {
        if self.mode != Mode::Vehicle {
            return self.m_axle.map(|m| m * a_y);
        }
        let alpha = self.slip_angles(x, 0.0);
        let force = |i: usize| match self.tyres.tyres {
            Tyres::Linear => self.cornering[i] * alpha[i],
            Tyres::MagicFormula => self.axle_force(i, alpha[i], x[idx::U + i]),
        };
        [0.0, force(1), force(2)]
    }

    /// The per-tyre loads [N] of axle group `i`'s two sides at unsprung roll `u`: W_i (1 +-
    /// LTR_i) / (2 n), LTR_i the tyre roll moment over its lift-off limit
    /// ([`Bodies::tyre_moment`]; 0 on a lifted side), and n its tyres per side.
    #[inline]
    fn side_loads(&self, i: usize, u: f64) -> ([f64; 2], f64) {
        let n = f64::from(self.tyres.tyres_per_side[i]);
        let ltr = self.tyre_moment(i, u) / self.lim[i];
        let per_tyre = 0.5 * self.w_axle[i] / n;
        ([per_tyre * (1.0 + ltr), per_tyre * (1.0 - ltr)], n)
    }

    /// The Magic Formula force [N] of axle group `i` at slip angle `alpha` and unsprung roll `u`
    /// ([`crate::tyre::MagicFormula::axle_force`] at [`Bodies::side_loads`]; a lifted side carries none).
    /// Kept out of line, so that the linear tyres' path stays as short as before.
    #[inline(never)]
    pub fn axle_force(&self, i: usize, alpha: f64, u: f64) -> f64 {
        let (loads, n) = self.side_loads(i, u);
        TRUCK_315_80_R22_5.axle_force(alpha, loads, n, self.tyres.road_friction)
    }

    /// Whether the tyres have a friction limit here: Magic Formula tyres in vehicle mode (linear
    /// tyres never slide, and the other modes have no tyre model).
    pub fn tyres_can_slide(&self) -> bool {
        self.tyres.tyres == Tyres::MagicFormula && self.mode == Mode::Vehicle
    }

    /// Whether axle group `i`'s Magic Formula tyres are at their friction limit: past the peak
    /// slip of the more loaded side's tyres ([`crate::tyre::MagicFormula::past_peak`]); for
    /// [`Bodies::tyres_can_slide`] only.
    pub(crate) fn axle_sliding(&self, i: usize, alpha: f64, u: f64) -> bool {
        let (loads, _) = self.side_loads(i, u);
        TRUCK_315_80_R22_5.past_peak(alpha, loads[0].max(loads[1]), self.tyres.road_friction)
    }

    /// The Magic Formula's cornering stiffness of each axle group at its static load (2 n K(W_i
    /// / (2 n)), [`crate::tyre::axle_cornering_stiffness`]) [N/rad], to set beside the preset's
    /// linear C_i.
    pub fn implied_cornering_stiffness(&self) -> [f64; 3] {
        std::array::from_fn(|i| {
            crate::tyre::axle_cornering_stiffness(
                &TRUCK_315_80_R22_5,
                self.w_axle[i],
                self.tyres.tyres_per_side[i],
            )
        })
    }

    /// Slip angles of the three axle groups [rad] at road-wheel angle `delta` (vehicle mode; 0 in
    /// the other modes, which have no tyre model): the angles of
    /// [`Bodies::steer_free_tyre_forces`] and [`Bodies::finish_forces`].
    #[inline]
    pub fn slip_angles(&self, x: &State, delta: f64) -> [f64; 3] {
        if self.mode != Mode::Vehicle {
            return [0.0; 3];
        }
        let g = &self.geometry;
        let (v1, r1, gd, gamma) = (x[idx::V1], x[idx::R1], x[idx::GAMMA_DOT], x[idx::GAMMA]);
        let iv = self.inv_speed;
        [
            delta - (v1 + g.a * r1) * iv,
            -(v1 - g.b * r1) * iv,
            -(v1 - (g.d1 + g.l2) * r1 + g.l2 * gd) * iv - gamma,
        ]
    }

    /// The lateral acceleration every particle's base carries besides M u': V r_1 (vehicle) or the
    /// prescribed a_y.
    #[inline(always)]
    pub fn base_acceleration(&self, x: &State, a_y: f64) -> f64 {
        if self.mode == Mode::Vehicle {
            self.speed * x[idx::R1]
        } else {
            a_y
        }
    }

    /// The applied generalised forces f(q, u) (docs/model.md section 8.3) at road-wheel angle
    /// `delta`: [`Bodies::assemble`], then [`Bodies::finish_forces`].
    #[inline(always)]
    pub fn forces(&self, x: &State, delta: f64, a_y: f64) -> Speeds {
        self.finish_forces(&self.assemble(x, a_y), delta)
    }

    /// Everything of the applied forces at `x` that does not depend on the steer. The road-wheel
    /// angle enters only the steer axle's tyre force F_1 = C_1 (delta - slip), and F_1 only the
    /// rows v_1, r_1 (with lever a) and th_u1 (with lever r_t1 cos th_u1), as the last term of
    /// each: [`Bodies::finish_forces`] adds it, so forces finished from a kept assembly are the
    /// bits of a fresh evaluation.
    #[inline(always)]
    pub fn assemble(&self, x: &State, a_y: f64) -> SteerFree {
        let mut f = Speeds::zeros();
        let a = self.base_acceleration(x, a_y);
        let vehicle = self.mode == Mode::Vehicle;
        let tyre = self.steer_free_tyre_forces(x, a_y);
        let mut sc = [(0.0, 1.0); 3];
        let mut uc = [(0.0, 1.0); 3];
        for i in 0..3 {
            let (s, u) = (x[idx::S + i], x[idx::U + i]);
            (sc[i], uc[i]) = match self.roll_geometry {
                RollGeometry::Exact => trig::sin_cos2(s, u),
                RollGeometry::SmallAngle => ((s, 1.0), (u, 1.0)),
            };
        }
        // The balls' trig and the known part of their accelerations (their partials depend on
        // theta and th_s3: docs/model.md section 8.2, item 5).
        let roll = sc[2];
        let mut ball = [(0.0, 1.0, 0.0, 0.0); N_COMPARTMENTS];
        let mut ball_momentum_rate = 0.0;
        for (c, cp) in self.compartments.iter().enumerate() {
            if cp.active {
                let (st, ct) = trig::sin_cos(x[idx::TH + c]);
                let (ay, az) =
                    ball_velocity_terms(cp, st, ct, roll, x[idx::S_DOT + 2], x[idx::TH_DOT + c]);
                ball[c] = (st, ct, ay, az);
                ball_momentum_rate += cp.pendulum.pendulum_mass * ay;
            }
        }
        // Kingpin lateral force without its M u' part: m_2 a - F_3 plus the balls' known
        // accelerations (vehicle) or M_5 a_y.
        let f_k = if vehicle {
            self.trailer_mass * a - tyre[2] + ball_momentum_rate
        } else {
            self.m_5 * a_y
        };
        if vehicle {
            let g = &self.geometry;
            let e = [tractor_base(g.a), tractor_base(-g.b), trailer_base(g, g.l2)];
            for k in 0..3 {
                f[k] = tyre[1] * e[1][k] + tyre[2] * e[2][k] - a * self.p_base[k];
            }
        }
        let w5 = self.w_5;
        let kf = [self.kappa_fr, 1.0 - self.kappa_fr, -1.0];
        // The steer axle's tyre-force lever in th_u1 (F_1 r_t1 cos th_u1), for `finish_forces`.
        let lever_u1 = self.r_t[0] * uc[0].1;
        for i in 0..3 {
            let (ss, cs) = sc[i];
            let (su, cu) = uc[i];
            let (s, u) = (x[idx::S + i], x[idx::U + i]);
            let (sd, ud) = (x[idx::S_DOT + i], x[idx::U_DOT + i]);
            let susp = self.k_f[i] * (s - u) + self.c_f[i] * (sd - ud);
            // Rigid particles of body i, the kingpin's share on it, gravity and the lateral load.
            let kp = kf[i] * self.z_k[i] * (f_k * cs + w5 * ss);
            f[idx::S_DOT + i] += self.mz[i] * (G * ss + a * cs) + kp - susp;
            let kpu = kf[i] * self.z_u[i] * (f_k * cu + w5 * su);
            f[idx::U_DOT + i] += self.m_body[i] * self.z_u[i] * (G * su + a * cu) + kpu + susp
                - self.tyre_moment(i, u)
                - self.c_t[i] * ud;
            if i > 0 || !vehicle {
                f[idx::U_DOT + i] += tyre[i] * self.r_t[i] * cu;
            }
        }
        let (s1, s2, s3) = (x[idx::S], x[idx::S + 1], x[idx::S + 2]);
        f[idx::S_DOT] += self.k_tr * (s2 - s1);
        f[idx::S_DOT + 1] += -self.k_tr * (s2 - s1) + self.k_c * (s3 - s2);
        f[idx::S_DOT + 2] += -self.k_c * (s3 - s2);
        // Balls: their s3 moment (the rigid z-part is in m_body z_u3 via u3 only), the inertia
        // forces of their known accelerations, and theta rows: section 4's trammel pendulum in
        // the tank frame, whose specific force at the ball r is the base's (a_b, g) turned by
        // th_s3 plus the tank's centripetal -th_s3'^2 r (the load element's `path_balance`; the
        // accelerations' part is in M(q)).
        let (ss, cs) = roll;
        let f_tank = [0.0, a * cs + G * ss, G * cs - a * ss];
        let sd2 = x[idx::S_DOT + 2] * x[idx::S_DOT + 2];
        for (c, cp) in self.compartments.iter().enumerate() {
            let p = &cp.pendulum;
            if !cp.active {
                continue;
            }
            let (st, ct, ay, az) = ball[c];
            let (yb, zb) = (p.a_p * st, cp.b_centre - p.b_p * ct);
            let mp = p.pendulum_mass;
            let (_, wy, wz) = ball_partials([0.0; 3], cp, self.z_u[2], st, ct, roll);
            f[idx::S_DOT + 2] += mp * (G * (zb * ss - yb * cs) + a * (yb * ss + zb * cs))
                - mp * (wy[3] * ay + wz[3] * az);
            f[idx::U_DOT + 2] -= mp * wy[4] * ay;
            if vehicle {
                let base = trailer_base(&self.geometry, cp.xi);
                for k in 0..3 {
                    f[k] -= mp * base[k] * ay;
                }
            }
            let [_, t, n] = path(p.a_p, p.b_p, st, ct);
            let f_ball = [0.0, f_tank[1] - sd2 * yb, f_tank[2] - sd2 * zb];
            let (num, _) = path_balance(t, n, f_ball, x[idx::TH_DOT + c], cp.c_over_m);
            f[idx::TH_DOT + c] = -mp * num;
        }
        for j in 0..NU {
            if !self.active[j] {
                f[j] = 0.0;
            }
        }
        let v = &self.geometry;
        let slip = if vehicle {
            (x[idx::V1] + v.a * x[idx::R1]) * self.inv_speed
        } else {
            0.0
        };
        SteerFree {
            f,
            slip,
            lever_u1,
            u1: x[idx::U],
            schur: if self.sloshing {
                self.schur(&ball, roll)
            } else {
                Schur::default()
            },
        }
    }

    /// The steer axle's force per newton on its rows (vehicle mode): 1 on v_1, a on r_1 and the
    /// lever r_t1 cos th_u1 on th_u1.
    #[cfg(test)]
    fn steer_column(&self, lever_u1: f64) -> Speeds {
        let mut e = Speeds::zeros();
        if self.mode == Mode::Vehicle {
            e[0] = 1.0;
            e[1] = self.geometry.a;
            if self.active[idx::U_DOT] {
                e[idx::U_DOT] = lever_u1;
            }
        }
        e
    }

    /// M(q)^-1 f with the balls' exact partials, by the Schur complement on Y ([`SloshBlocks`]): y = M_XX^-1 f_X,
    /// (M_YY - T^T S0 T) u_Y = f_Y - T^T M0_YX y, u_X = y - (M_XX^-1 M0_XY) T u_Y. T is the
    /// identity but for each ball c: (T u)_c = ((W_Y,s3 - w_0,s3) / a_p) u_s3 + (W_Y,c / a_p) u_c
    /// (the ball's lateral partials W_Y = w_0 + (W_Y - w_0) in the coordinates of w_0; without
    /// roll (b_p (cos th - 1) / a_p) u_s3 + cos th u_c). Equal to the plain dense solve of
    /// [`Bodies::mass_matrix`] to round-off (test `sloshing_solve_is_the_dense_one`). `ball`
    /// holds each ball's sine and cosine first, `roll` the tank roll's ([`Bodies::tank_roll`]).
    #[inline(always)]
    pub fn solve_sloshing(
        &self,
        ball: &[(f64, f64, f64, f64); N_COMPARTMENTS],
        roll: (f64, f64),
        f: &Speeds,
    ) -> Speeds {
        self.solve_schur(&self.schur(ball, roll), f)
    }

    /// The state's part of [`Bodies::solve_sloshing`]: T and the Schur complement
    /// M_YY(theta) - T^T S0 T, which a steer change at a kept state reuses.
    #[inline(always)]
    pub fn schur(&self, ball: &[(f64, f64, f64, f64); N_COMPARTMENTS], roll: (f64, f64)) -> Schur {
        let bl = self
            .blocks
            .as_ref()
            .expect("sloshing bodies have their blocks");
        let vehicle = self.mode == Mode::Vehicle;
        let s3_active = self.active[idx::S_DOT + 2];
        // T: ts (on u_s3) and tt (on u_c) per ball.
        let (mut ts, mut tt) = ([0.0; N_COMPARTMENTS], [1.0; N_COMPARTMENTS]);
        // M_YY(theta).
        let mut yy = bl.yy;
        for (c, cp) in self.compartments.iter().enumerate() {
            if !cp.active {
                continue;
            }
            let (st, ct, _, _) = ball[c];
            let p = &cp.pendulum;
            let mp = p.pendulum_mass;
            let (ss, cs) = roll;
            // W_Y,c / a_p and (W_Y,s3 - w_0,s3) / a_p; without roll (tank mode) tt is cos th to
            // the bit.
            let ratio = p.b_p / p.a_p;
            tt[c] = ct * cs - ratio * st * ss;
            if s3_active {
                ts[c] = ratio * (ct * cs - 1.0) - st * ss + cp.b_centre * (1.0 - cs) / p.a_p;
            }
            let (_, wy, wz) = ball_partials([0.0; 3], cp, self.z_u[2], st, ct, roll);
            let w0 = [-(cp.b_centre - p.b_p), p.a_p];
            let (wy, wz) = ([wy[3], wy[5]], [wz[3], wz[5]]);
            let rows = [0, 1 + c];
            for (i, &ri) in rows.iter().enumerate() {
                if ri == 0 && !s3_active {
                    continue;
                }
                for (j, &rj) in rows.iter().enumerate() {
                    yy[(ri, rj)] += mp * ((wy[i] * wy[j] - w0[i] * w0[j]) + wz[i] * wz[j]);
                }
            }
            if vehicle {
                let g = self.g_k[idx::S_DOT + 2] * mp;
                yy[(0, 0)] -= g * (wy[0] - w0[0]);
                yy[(0, 1 + c)] -= g * (wy[1] - w0[1]);
            }
        }
        // S = M_YY - T^T S0 T.
        let mut a = bl.s0;
        for c in 0..N_COMPARTMENTS {
            for i in 0..5 {
                let v = a[(i, 1 + c)];
                a[(i, 0)] += ts[c] * v;
                a[(i, 1 + c)] = tt[c] * v;
            }
        }
        for c in 0..N_COMPARTMENTS {
            for j in 0..5 {
                let v = a[(1 + c, j)];
                a[(0, j)] += ts[c] * v;
                a[(1 + c, j)] = tt[c] * v;
            }
        }
        Schur { s: yy - a, ts, tt }
    }

    /// M(q)^-1 f from the state's [`Schur`] (the second part of [`Bodies::solve_sloshing`]).
    #[inline(always)]
    pub fn solve_schur(&self, sc: &Schur, f: &Speeds) -> Speeds {
        let bl = self
            .blocks
            .as_ref()
            .expect("sloshing bodies have their blocks");
        let (s, ts, tt) = (&sc.s, &sc.ts, &sc.tt);
        {
            let fx = nalgebra::SVector::<f64, 8>::from_fn(|i, _| f[X_SPEEDS[i]]);
            let y = mat_vec(&bl.xx_inv, &fx);
            let g = mat_vec(&bl.yx, &y);
            // f_Y - T^T g.
            let mut r = nalgebra::SVector::<f64, 5>::from_fn(|i, _| f[Y_SPEEDS[i]] - g[i]);
            for c in 0..N_COMPARTMENTS {
                r[0] -= ts[c] * g[1 + c];
                r[1 + c] = f[Y_SPEEDS[1 + c]] - tt[c] * g[1 + c];
            }
            let uy = solve5(s, r);
            let mut tu = uy;
            for c in 0..N_COMPARTMENTS {
                tu[1 + c] = ts[c] * uy[0] + tt[c] * uy[1 + c];
            }
            let ux = y - mat_vec(&bl.p0, &tu);
            let mut u = Speeds::zeros();
            for i in 0..8 {
                u[X_SPEEDS[i]] = ux[i];
            }
            for i in 0..5 {
                u[Y_SPEEDS[i]] = uy[i];
            }
            u
        }
    }

    /// The plain form of [`Bodies::solve_sloshing`]: M(q) assembled whole
    /// ([`Bodies::mass_matrix`]) and solved by LU with full pivoting.
    pub fn solve_dense(&self, x: &State, f: &Speeds) -> Speeds {
        let mut ball = [(0.0, 1.0, 0.0, 0.0); N_COMPARTMENTS];
        for (c, b) in ball.iter_mut().enumerate() {
            let (st, ct) = trig::sin_cos(x[idx::TH + c]);
            *b = (st, ct, 0.0, 0.0);
        }
        self.mass_matrix(&ball, self.tank_roll(x))
            .full_piv_lu()
            .solve(f)
            .unwrap_or_else(|| Speeds::from_element(f64::NAN))
    }

    /// Ball `c`'s acceleration in the road frame besides its base's (a_b and, in vehicle mode,
    /// the base speeds' part): lateral and vertical, from its partial velocities on th_s3',
    /// th_u3', theta_c' and their known part, at sine and cosine `st`, `ct` of its angle and
    /// `roll` of the tank's ([`Bodies::tank_roll`]), the state `x` and the accelerations `ud`.
    #[inline]
    pub fn ball_acceleration(
        &self,
        c: usize,
        x: &State,
        ud: &Speeds,
        (st, ct): (f64, f64),
        roll: (f64, f64),
    ) -> (f64, f64) {
        let cp = &self.compartments[c];
        let (_, wy, wz) = ball_partials([0.0; 3], cp, self.z_u[2], st, ct, roll);
        let speeds = [idx::S_DOT + 2, idx::U_DOT + 2, idx::TH_DOT + c];
        let (ay, az) = ball_velocity_terms(cp, st, ct, roll, x[idx::S_DOT + 2], x[idx::TH_DOT + c]);
        let (mut y, mut z) = (0.0, 0.0);
        for (i, &j) in speeds.iter().enumerate() {
            y += wy[3 + i] * ud[j];
            z += wz[3 + i] * ud[j];
        }
        (y + ay, z + az)
    }

    /// The sine and cosine of the tank's roll th_s3 that the balls' partials turn by
    /// ([`ball_partials`]): exact, or th_s3 and 1 with `roll_geometry = small_angle` (the same
    /// as the lever arms').
    #[inline(always)]
    pub fn tank_roll(&self, x: &State) -> (f64, f64) {
        let s = x[idx::S + 2];
        match self.roll_geometry {
            RollGeometry::Exact => trig::sin_cos(s),
            RollGeometry::SmallAngle => (s, 1.0),
        }
    }

    /// The mass matrix M(q) with the balls' exact partial velocities in theta and th_s3
    /// (docs/model.md section 8.2, item 5): [`Bodies::m`] plus, for each ball, m_p (W_Y W_Y^T -
    /// w_0 w_0^T + W_Z W_Z^T) on the active rows, and in vehicle mode the kingpin's -g_K m_p (W_Y
    /// - w_0)^T. `ball` holds each ball's sine and cosine first, `roll` the tank roll's.
    #[inline(always)]
    pub fn mass_matrix(
        &self,
        ball: &[(f64, f64, f64, f64); N_COMPARTMENTS],
        roll: (f64, f64),
    ) -> MassMatrix {
        let mut m = self.m;
        let vehicle = self.mode == Mode::Vehicle;
        for (c, cp) in self.compartments.iter().enumerate() {
            if !cp.active {
                continue;
            }
            let (st, ct, _, _) = ball[c];
            let mp = cp.pendulum.pendulum_mass;
            let base = trailer_base(&self.geometry, cp.xi);
            let (w0, wy, wz) = ball_partials(base, cp, self.z_u[2], st, ct, roll);
            let rows = [0, 1, 2, idx::S_DOT + 2, idx::U_DOT + 2, idx::TH_DOT + c];
            for (i, &ri) in rows.iter().enumerate() {
                if !self.active[ri] {
                    continue;
                }
                for (j, &rj) in rows.iter().enumerate() {
                    m[(ri, rj)] += mp * ((wy[i] * wy[j] - w0[i] * w0[j]) + wz[i] * wz[j]);
                }
            }
            if vehicle {
                let (ds, dt) = (mp * (wy[3] - w0[3]), mp * (wy[5] - w0[5]));
                for ri in idx::S_DOT..idx::TH_DOT {
                    m[(ri, idx::S_DOT + 2)] -= self.g_k[ri] * ds;
                    m[(ri, idx::TH_DOT + c)] -= self.g_k[ri] * dt;
                }
            }
        }
        m
    }

    /// The applied forces from a steer-free assembly and the road-wheel angle `delta`: the steer
    /// axle's tyre force added to its three rows (vehicle mode; in the other modes the tyre
    /// forces are the prescribed acceleration's and the steer has no effect).
    #[inline(always)]
    pub fn finish_forces(&self, a: &SteerFree, delta: f64) -> Speeds {
        let mut f = a.f;
        if self.mode == Mode::Vehicle {
            let f1 = match self.tyres.tyres {
                Tyres::Linear => self.cornering[0] * (delta - a.slip),
                Tyres::MagicFormula => self.axle_force(0, delta - a.slip, a.u1),
            };
            f[0] += f1;
            f[1] += f1 * self.geometry.a;
            if self.active[idx::U_DOT] {
                f[idx::U_DOT] += f1 * a.lever_u1;
            }
        }
        f
    }

    /// dx/dt and the accelerations u'.
    #[inline(always)]
    pub fn rhs(&self, x: &State, delta: f64, a_y: f64) -> (State, Speeds) {
        self.finish(&self.assemble(x, a_y), x, delta)
    }

    /// dx/dt at `x` for a_y and the road-wheel angle `delta`, leaving the steer-free assembly in
    /// `last` ([`Bodies::assemble`], then [`Bodies::finish`]).
    #[inline(always)]
    pub fn evaluate(&self, x: &State, a_y: f64, delta: f64, last: &mut SteerFree) -> State {
        *last = self.assemble(x, a_y);
        self.finish(last, x, delta).0
    }

    /// dx/dt and u' at `x` from its steer-free assembly `a` and the road-wheel angle `delta`
    /// (the same bits as [`Bodies::rhs`]).
    #[inline(always)]
    pub fn finish(&self, a: &SteerFree, x: &State, delta: f64) -> (State, Speeds) {
        let f = self.finish_forces(a, delta);
        let ud = if self.sloshing {
            self.solve_schur(&a.schur, &f)
        } else {
            mat_vec(&self.m_inv, &f)
        };
        let mut xd = State::zeros();
        for j in 0..NU {
            xd[j] = ud[j];
        }
        for j in 2..NU {
            xd[j + idx::Q_OFFSET] = if self.active[j] { x[j] } else { 0.0 };
        }
        (xd, ud)
    }
}

#[cfg(test)]
mod tests {
    //! The Schur solve against the plain dense one, in every mode, with empty and full
    //! compartments, at large pendulum angles.
    use super::*;
    use crate::articulated::{ArticulatedConfig, Inputs, Model};

    /// The balls' partial velocities and the known part of their accelerations
    /// ([`ball_partials`], [`ball_velocity_terms`], [`Bodies::ball_acceleration`]) against the
    /// ball's place written out, p(q) = (-z_u3 th_u3, 0) + R(th_s3) (a_p sin theta, B - b_p cos
    /// theta) (roll centre 3 with the partials of straight running, the ball exact in its own
    /// and the tank's angle), differentiated numerically along q(t) = q + u t + u' t^2 / 2:
    /// W . u = dp/dt and W . u' + a = d2p/dt2 at t = 0.
    #[test]
    fn ball_kinematics_are_the_derivatives_of_its_place() {
        let cfg = ArticulatedConfig {
            mode: Mode::RollPlane,
            ..ArticulatedConfig::default()
        };
        let b = Model::with_inputs(
            cfg,
            Inputs {
                fills: [0.6, 0.45, 0.75, 0.55],
                ..Inputs::default()
            },
        )
        .unwrap()
        .bodies()
        .clone();
        let zu3 = b.z_u[2];
        for (c, cp) in b.compartments.iter().enumerate() {
            let pp = &cp.pendulum;
            let place = |s: f64, u: f64, th: f64| {
                let (y, z) = (pp.a_p * th.sin(), cp.b_centre - pp.b_p * th.cos());
                (
                    -zu3 * u + y * s.cos() - z * s.sin(),
                    y * s.sin() + z * s.cos(),
                )
            };
            for k in 0..6 {
                let v = |j: usize| ((k * 7 + j * 5) % 11) as f64 / 5.0 - 1.0;
                // Angles (th_s3, th_u3, theta) up to 0.3, 0.05 and 1.2 rad, rates and
                // accelerations of a lively manoeuvre.
                let q = [0.3 * v(0), 0.05 * v(1), 1.2 * v(2)];
                let u = [0.8 * v(3), 0.4 * v(4), 3.0 * v(5)];
                let a = [5.0 * v(6), 2.0 * v(7), 20.0 * v(8)];
                let at = |t: f64| {
                    let g = |i: usize| q[i] + u[i] * t + 0.5 * a[i] * t * t;
                    place(g(0), g(1), g(2))
                };
                let h = 1e-4;
                let (p_m, p_0, p_p) = (at(-h), at(0.0), at(h));
                let vel = ((p_p.0 - p_m.0) / (2.0 * h), (p_p.1 - p_m.1) / (2.0 * h));
                let acc = (
                    (p_p.0 - 2.0 * p_0.0 + p_m.0) / (h * h),
                    (p_p.1 - 2.0 * p_0.1 + p_m.1) / (h * h),
                );
                let mut x = State::zeros();
                x[idx::S + 2] = q[0];
                x[idx::U + 2] = q[1];
                x[idx::TH + c] = q[2];
                x[idx::S_DOT + 2] = u[0];
                x[idx::U_DOT + 2] = u[1];
                x[idx::TH_DOT + c] = u[2];
                let mut ud = Speeds::zeros();
                ud[idx::S_DOT + 2] = a[0];
                ud[idx::U_DOT + 2] = a[1];
                ud[idx::TH_DOT + c] = a[2];
                let (st, ct) = trig::sin_cos(q[2]);
                let roll = b.tank_roll(&x);
                let (_, wy, wz) = ball_partials([0.0; 3], cp, zu3, st, ct, roll);
                let w_u = (
                    wy[3] * u[0] + wy[4] * u[1] + wy[5] * u[2],
                    wz[3] * u[0] + wz[4] * u[1] + wz[5] * u[2],
                );
                let (ay, az) = b.ball_acceleration(c, &x, &ud, (st, ct), roll);
                let scale_v = 1.0 + vel.0.abs().max(vel.1.abs());
                let scale_a = 1.0 + acc.0.abs().max(acc.1.abs());
                assert!(
                    (w_u.0 - vel.0).abs() < 1e-7 * scale_v
                        && (w_u.1 - vel.1).abs() < 1e-7 * scale_v,
                    "compartment {c}, case {k}: velocity {w_u:?} against {vel:?}"
                );
                assert!(
                    (ay - acc.0).abs() < 1e-5 * scale_a && (az - acc.1).abs() < 1e-5 * scale_a,
                    "compartment {c}, case {k}: acceleration ({ay}, {az}) against {acc:?}"
                );
            }
        }
    }

    #[test]
    fn sloshing_solve_is_the_dense_one() {
        let mut worst = 0.0f64;
        for mode in [Mode::Vehicle, Mode::RollPlane, Mode::Tank] {
            for fills in [[0.6; 4], [0.8, 0.0, 1.0, 0.45], [0.0, 0.3, 0.0, 0.0]] {
                let cfg = ArticulatedConfig {
                    mode,
                    ..ArticulatedConfig::default()
                };
                let inputs = Inputs {
                    fills,
                    ..Inputs::default()
                };
                let b = Model::with_inputs(cfg, inputs).unwrap().bodies().clone();
                assert!(b.sloshing);
                for k in 0..20 {
                    let mut x = State::zeros();
                    for j in 0..NX {
                        // A deterministic spread of rates and angles, pendulums up to 1.3 rad.
                        let v = ((k * 31 + j * 17) % 23) as f64 / 11.0 - 1.0;
                        x[j] = if j >= idx::TH { 1.3 * v } else { 0.2 * v };
                    }
                    let mut xr = x;
                    let model = Model::with_inputs(cfg, inputs).unwrap();
                    model.restrict(&mut xr);
                    let free = b.assemble(&xr, 1.5);
                    let dense = b.solve_dense(&xr, &b.finish_forces(&free, 0.01));
                    let (_, ud) = b.finish(&free, &xr, 0.01);
                    let scale = dense.amax().max(1.0);
                    let d = (ud - dense).amax() / scale;
                    // The steer axle's unit force alone (vehicle mode).
                    let e = b.steer_column(free.lever_u1);
                    let (dense_e, schur_e) =
                        (b.solve_dense(&xr, &e), b.solve_schur(&free.schur, &e));
                    let d_e = (schur_e - dense_e).amax() / dense_e.amax().max(1e-12);
                    assert!(
                        d < 1e-12 && d_e < 1e-12,
                        "{mode:?} {fills:?} {k}: {d:e} {d_e:e}"
                    );
                    worst = worst.max(d).max(d_e);
                }
            }
        }
        eprintln!("largest relative difference {worst:e}");
    }
}
