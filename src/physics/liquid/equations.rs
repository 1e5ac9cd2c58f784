//! The load element's equations (docs/model.md section 10.2): one compartment's trammel pendulum
//! (section 4) driven by the tank's motion in the tank frame T, and the liquid's wrench on the tank.
//! Written once over [`Real`] (`f64` to simulate, [`crate::dual::Dual`] for the exact directional
//! derivatives the FMUs publish).
//!
//! Positions are in T relative to the host's point O. For the ball on its elliptic path
//! r_b = (x_k, a_p sin th, b - b_p cos th) - r_O, with t = dr_b/dth = (0, a_p cos th, b_p sin th) and
//! n = d2r_b/dth2 = (0, -a_p sin th, b_p cos th), Newton along the path reads
//! m_p t . [f(r_b) + th'' t + th'^2 n] = -c_th th', where f(r) = f_O + alpha x r + omega x (omega x r)
//! is the specific force at r (the Coriolis term 2 omega x th' t is normal to t).

use crate::vehicle::Real;
use std::ops::{Add, Div, Mul, Sub};

/// A vector in the tank frame T.
pub type Vec3<T> = [T; 3];

/// The tank's motion at O, resolved in T: specific force f_O [m/s^2], angular velocity omega
/// [rad/s] and angular acceleration alpha [rad/s^2].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Motion<T = f64> {
    pub specific_force: Vec3<T>,
    pub angular_velocity: Vec3<T>,
    pub angular_acceleration: Vec3<T>,
}

/// The liquid's force [N] and moment about O [N m] on the tank, resolved in T.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Wrench<T = f64> {
    pub force: Vec3<T>,
    pub moment: Vec3<T>,
}

impl<T: Real> Wrench<T>
where
    f64: Add<T, Output = T> + Sub<T, Output = T> + Mul<T, Output = T> + Div<T, Output = T>,
{
    /// The zero wrench.
    pub fn zero() -> Self {
        let z = T::cst(0.0);
        Self {
            force: [z; 3],
            moment: [z; 3],
        }
    }

    /// The sum of two wrenches (about the same point).
    pub fn plus(self, o: Self) -> Self {
        Self {
            force: add(self.force, o.force),
            moment: add(self.moment, o.moment),
        }
    }

    /// The difference of two wrenches (about the same point).
    pub fn minus(self, o: Self) -> Self {
        Self {
            force: sub(self.force, o.force),
            moment: sub(self.moment, o.moment),
        }
    }

    /// The six components: force x, y, z, moment x, y, z.
    pub fn components(&self) -> [T; 6] {
        let (f, m) = (self.force, self.moment);
        [f[0], f[1], f[2], m[0], m[1], m[2]]
    }
}

/// One compartment as the equations see it: its pendulum's parameters and the points of its
/// liquid in T relative to O [m].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CompartmentBodies {
    /// Ball mass m_p [kg] (0: no slosh degree of freedom).
    pub m_p: f64,
    /// Fixed mass m_f [kg].
    pub m_f: f64,
    /// The ellipse's semi-axes a_p, b_p [m].
    pub a_p: f64,
    pub b_p: f64,
    /// Slosh damping c_th [N m s/rad].
    pub c_th: f64,
    /// The ball path's centre (x_k, 0, b) relative to O.
    pub centre: Vec3<f64>,
    /// The fixed mass (x_k, 0, h_f) relative to O.
    pub fixed: Vec3<f64>,
    /// The static centroid r_G0 = (x_k, 0, h_cg0) relative to O.
    pub centroid: Vec3<f64>,
    /// Pitch and yaw inertia of the liquid about its centroid, m L_k^2 / 12 [kg m^2].
    pub line_inertia: f64,
}

#[inline(always)]
fn add<T: Real>(a: Vec3<T>, b: Vec3<T>) -> Vec3<T>
where
    f64: Add<T, Output = T> + Sub<T, Output = T> + Mul<T, Output = T> + Div<T, Output = T>,
{
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

#[inline(always)]
pub fn sub<T: Real>(a: Vec3<T>, b: Vec3<T>) -> Vec3<T>
where
    f64: Add<T, Output = T> + Sub<T, Output = T> + Mul<T, Output = T> + Div<T, Output = T>,
{
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

#[inline(always)]
fn scale<T: Real>(s: T, a: Vec3<T>) -> Vec3<T>
where
    f64: Add<T, Output = T> + Sub<T, Output = T> + Mul<T, Output = T> + Div<T, Output = T>,
{
    [s * a[0], s * a[1], s * a[2]]
}

/// a . b.
#[inline(always)]
pub fn dot<T: Real>(a: Vec3<T>, b: Vec3<T>) -> T
where
    f64: Add<T, Output = T> + Sub<T, Output = T> + Mul<T, Output = T> + Div<T, Output = T>,
{
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// a x b.
#[inline(always)]
pub fn cross<T: Real>(a: Vec3<T>, b: Vec3<T>) -> Vec3<T>
where
    f64: Add<T, Output = T> + Sub<T, Output = T> + Mul<T, Output = T> + Div<T, Output = T>,
{
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

#[inline(always)]
fn constant<T: Real>(v: Vec3<f64>) -> Vec3<T>
where
    f64: Add<T, Output = T> + Sub<T, Output = T> + Mul<T, Output = T> + Div<T, Output = T>,
{
    v.map(T::cst)
}

impl<T: Real> Motion<T>
where
    f64: Add<T, Output = T> + Sub<T, Output = T> + Mul<T, Output = T> + Div<T, Output = T>,
{
    /// The specific force over the tank under this motion ([`Field`]).
    #[inline(always)]
    pub fn field(&self) -> Field<T> {
        let (w, a) = (self.angular_velocity, self.angular_acceleration);
        let zero = T::cst(0.0);
        let w2 = dot(w, w);
        // Column j of A: alpha x e_j + omega omega_j - |omega|^2 e_j.
        let column = |j: usize, alpha_x_e: Vec3<T>| {
            let mut c = add(alpha_x_e, scale(w[j], w));
            c[j] = c[j] - w2;
            c
        };
        Field {
            f_o: self.specific_force,
            columns: [
                column(0, [zero, a[2], -a[1]]),
                column(1, [-a[2], zero, a[0]]),
                column(2, [a[1], -a[0], zero]),
            ],
            angular_velocity: w,
            angular_acceleration: a,
        }
    }

    /// The specific force at the point `r` (relative to O): f_O + alpha x r + omega x (omega x r)
    /// ([`Field::at`]).
    pub fn specific_force_at(&self, r: Vec3<T>) -> Vec3<T> {
        self.field().at(r)
    }
}

/// The specific force over the tank under one motion, affine in the point (docs/model.md section
/// 10.1): f(r) = f_O + A r with A r = alpha x r + omega x (omega x r), that is
/// A = [alpha]x + omega omega^T - |omega|^2 I. Built once for a held motion and read at every point
/// and stage; at rest (omega = alpha = 0) A is 0 and every point reads f_O exactly.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Field<T = f64> {
    /// f_O [m/s^2].
    pub f_o: Vec3<T>,
    /// A's columns A e_x, A e_y, A e_z [1/s^2].
    pub columns: [Vec3<T>; 3],
    /// omega [rad/s] (the Coriolis terms and the line mass's inertia need it besides A).
    pub angular_velocity: Vec3<T>,
    /// alpha [rad/s^2].
    pub angular_acceleration: Vec3<T>,
}

impl<T: Real> Field<T>
where
    f64: Add<T, Output = T> + Sub<T, Output = T> + Mul<T, Output = T> + Div<T, Output = T>,
{
    /// A r.
    #[inline(always)]
    pub fn apply(&self, r: Vec3<T>) -> Vec3<T> {
        let [cx, cy, cz] = self.columns;
        add(add(scale(r[0], cx), scale(r[1], cy)), scale(r[2], cz))
    }

    /// f(r) = f_O + A r.
    #[inline(always)]
    pub fn at(&self, r: Vec3<T>) -> Vec3<T> {
        add(self.f_o, self.apply(r))
    }
}

/// The ball at one angle and rate: its place on the path from the path's centre, the path's
/// tangent t and second derivative n, A times that place, th'^2, and th''.
struct BallState<T> {
    from_centre: Vec3<T>,
    t: Vec3<T>,
    n: Vec3<T>,
    a_offset: Vec3<T>,
    td2: T,
    theta_ddot: T,
}

/// The trammel pendulum's path at the angle whose sine and cosine are `s`, `c` (section 4): the
/// ball from the path's centre (0, a_p s, -b_p c), its tangent t = dr/dth = (0, a_p c, b_p s) and
/// n = d2r/dth2 = (0, -a_p s, b_p c), all in the tank frame.
#[inline(always)]
pub fn path<T: Real>(a_p: f64, b_p: f64, s: T, c: T) -> [Vec3<T>; 3]
where
    f64: Add<T, Output = T> + Sub<T, Output = T> + Mul<T, Output = T> + Div<T, Output = T>,
{
    let zero = T::cst(0.0);
    [
        [zero, a_p * s, -(b_p * c)],
        [zero, a_p * c, b_p * s],
        [zero, -(a_p * s), b_p * c],
    ]
}

/// Newton along the path (docs/model.md section 10.2), the one place the pendulum's equation of
/// motion is written, for every model that carries the trammel pendulum (the load element, and
/// the tractor-semitrailer's compartments, section 8.2): with t and n of [`path`], `f` the
/// specific force at the ball, `theta_dot` its rate and `c_over_m` = c_th / m_p,
/// m_p t . [f + th'' t + th'^2 n] = -c_th th' is th'' = -`num` / `den` with
/// num = t . f + th'^2 t . n + (c_th / m_p) th' and den = t . t, returned as (num, den).
#[inline(always)]
pub fn path_balance<T: Real>(
    t: Vec3<T>,
    n: Vec3<T>,
    f: Vec3<T>,
    theta_dot: T,
    c_over_m: f64,
) -> (T, T)
where
    f64: Add<T, Output = T> + Sub<T, Output = T> + Mul<T, Output = T> + Div<T, Output = T>,
{
    let td2 = theta_dot * theta_dot;
    (
        dot(t, f) + td2 * dot(t, n) + theta_dot * c_over_m,
        dot(t, t),
    )
}

/// One compartment's terms that a held motion fixes, shared by every stage of a step
/// ([`CompartmentBodies::held`]): the specific force at the ball path's centre (the ball's
/// f(r_b) = f(centre) + A (r_b - centre)), the force offset and lever of the ball's share of the
/// wrench, and the fixed mass's wrench (with the line mass's inertia moment in "full" mode).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Held<T = f64> {
    f_centre: Vec3<T>,
    /// "increment": f(centre) - f(r_G0) = A (centre - r_G0); "full": f(centre).
    f_offset: Vec3<T>,
    /// "increment": centre - r_G0 (the ball's moment is taken about r_G0 and moved to O at
    /// the end); "full": the centre (relative to O).
    lever: Vec3<f64>,
    /// The fixed mass's force and moment (about r_G0 in "increment" mode).
    fixed: Wrench<T>,
    increment: bool,
}

impl CompartmentBodies {
    /// The terms that the held motion `field` fixes, for the "increment" (`increment` true) or
    /// the "full" wrench.
    ///
    /// The increment is written so that its at-rest terms cancel exactly (at rest A = 0, so every
    /// point has the specific force f_O and every lever from r_G0 is vertical): F_inc = sum -m_i
    /// (f_i - f_G) with f_i - f_G = A (r_i - r_G0), and M_inc = sum (r_i - r_G) x F_i + r_G x F_inc,
    /// which is sum r_i x F_i - r_G x F_rigid (test `increment_is_full_minus_rigid`).
    #[inline(always)]
    pub fn held<T: Real>(&self, field: &Field<T>, increment: bool) -> Held<T>
    where
        f64: Add<T, Output = T> + Sub<T, Output = T> + Mul<T, Output = T> + Div<T, Output = T>,
    {
        let f_centre = field.at(constant(self.centre));
        let r_f = constant(self.fixed);
        let force_f = scale(T::cst(-self.m_f), field.at(r_f));
        let (f_offset, lever, fixed) = if increment {
            let from_g = |r: Vec3<f64>| sub::<f64>(r, self.centroid);
            (
                field.apply(constant(from_g(self.centre))),
                from_g(self.centre),
                Wrench {
                    force: scale(T::cst(-self.m_f), field.apply(constant(from_g(self.fixed)))),
                    moment: cross(constant(from_g(self.fixed)), force_f),
                },
            )
        } else {
            (
                f_centre,
                self.centre,
                Wrench {
                    force: force_f,
                    moment: add(cross(r_f, force_f), self.line_inertia_moment(field)),
                },
            )
        };
        Held {
            f_centre,
            f_offset,
            lever,
            fixed,
            increment,
        }
    }

    /// The ball under the held terms `h` of `field`: [`path`], A times its place, and th'' by
    /// [`path_balance`] with f(r_b) = f(centre) + A (r_b - centre).
    #[inline(always)]
    fn ball<T: Real>(&self, field: &Field<T>, h: &Held<T>, theta: T, theta_dot: T) -> BallState<T>
    where
        f64: Add<T, Output = T> + Sub<T, Output = T> + Mul<T, Output = T> + Div<T, Output = T>,
    {
        let (s, c) = theta.sin_cos();
        let [from_centre, t, n] = path(self.a_p, self.b_p, s, c);
        // The place's x part is 0: A's first column drops out.
        let [_, cy, cz] = field.columns;
        let a_offset = add(scale(from_centre[1], cy), scale(from_centre[2], cz));
        let f = add(h.f_centre, a_offset);
        let td2 = theta_dot * theta_dot;
        let (num, den) = path_balance(t, n, f, theta_dot, self.damping_per_mass());
        BallState {
            from_centre,
            t,
            n,
            a_offset,
            td2,
            theta_ddot: -num / den,
        }
    }

    /// th'' at pendulum angle `theta` and rate `theta_dot` under the held terms `h` of `field`
    /// (0 without a slosh degree of freedom): what the state derivative needs, without the wrench.
    #[inline(always)]
    pub fn theta_ddot_held<T: Real>(
        &self,
        field: &Field<T>,
        h: &Held<T>,
        theta: T,
        theta_dot: T,
    ) -> T
    where
        f64: Add<T, Output = T> + Sub<T, Output = T> + Mul<T, Output = T> + Div<T, Output = T>,
    {
        if self.m_p > 0.0 {
            self.ball(field, h, theta, theta_dot).theta_ddot
        } else {
            T::cst(0.0)
        }
    }

    /// th'' at pendulum angle `theta` and rate `theta_dot` under `motion` ([`Self::held`] and
    /// [`Self::theta_ddot_held`]).
    pub fn theta_ddot<T: Real>(&self, theta: T, theta_dot: T, motion: &Motion<T>) -> T
    where
        f64: Add<T, Output = T> + Sub<T, Output = T> + Mul<T, Output = T> + Div<T, Output = T>,
    {
        let field = motion.field();
        self.theta_ddot_held(&field, &self.held(&field, true), theta, theta_dot)
    }

    /// The whole liquid's mass m = m_f + m_p [kg].
    pub fn mass(&self) -> f64 {
        self.m_f + self.m_p
    }

    /// c_th / m_p [m^2/s] (the equations are written per unit ball mass).
    fn damping_per_mass(&self) -> f64 {
        self.c_th / self.m_p
    }

    /// th'', the liquid's wrench about O and the ball's lateral place a_p sin(theta) (what the
    /// surge's bays move with, [`SurgeBodies::wrench`]) at pendulum angle `theta` and rate
    /// `theta_dot` under the held terms `h` of `field`: the "increment" over the rigid payload or
    /// the "full" one (point masses plus [`CompartmentBodies::line_inertia_moment`]), as `h` was
    /// built. Without a slosh degree of freedom (m_p = 0) th'' and the place are 0 and the liquid
    /// is the fixed mass.
    #[inline(always)]
    pub fn wrench_held<T: Real>(
        &self,
        field: &Field<T>,
        h: &Held<T>,
        theta: T,
        theta_dot: T,
    ) -> (T, Wrench<T>, T)
    where
        f64: Add<T, Output = T> + Sub<T, Output = T> + Mul<T, Output = T> + Div<T, Output = T>,
    {
        let (mut force, mut moment) = (h.fixed.force, h.fixed.moment);
        let (mut theta_ddot, mut ball_y) = (T::cst(0.0), T::cst(0.0));
        if self.m_p > 0.0 {
            let ball = self.ball(field, h, theta, theta_dot);
            let (t, n, td2) = (ball.t, ball.n, ball.td2);
            theta_ddot = ball.theta_ddot;
            ball_y = ball.from_centre[1];
            // The ball's specific-force balance: f(r_b) + 2 omega x th' t + th'' t + th'^2 n.
            let coriolis = scale(T::cst(2.0) * theta_dot, cross(field.angular_velocity, t));
            let rel = add(add(coriolis, scale(theta_ddot, t)), scale(td2, n));
            let m = T::cst(-self.m_p);
            let force_b = scale(m, add(add(h.f_centre, ball.a_offset), rel));
            force = add(force, scale(m, add(add(h.f_offset, ball.a_offset), rel)));
            let lever = add(constant(h.lever), ball.from_centre);
            moment = add(moment, cross(lever, force_b));
        }
        if h.increment {
            moment = add(moment, cross(constant(self.centroid), force));
        }
        (theta_ddot, Wrench { force, moment }, ball_y)
    }

    /// th'' and the liquid's wrench about O under `motion` ([`Self::held`] and
    /// [`Self::wrench_held`]).
    pub fn wrench<T: Real>(
        &self,
        theta: T,
        theta_dot: T,
        motion: &Motion<T>,
        increment: bool,
    ) -> (T, Wrench<T>)
    where
        f64: Add<T, Output = T> + Sub<T, Output = T> + Mul<T, Output = T> + Div<T, Output = T>,
    {
        let field = motion.field();
        let (theta_ddot, w, _) =
            self.wrench_held(&field, &self.held(&field, increment), theta, theta_dot);
        (theta_ddot, w)
    }

    /// The rigid payload's wrench about O: the whole liquid as a point mass at r_G0 (without the
    /// line mass's inertia), F_rigid = -m f(r_G0), M_rigid = r_G0 x F_rigid.
    pub fn rigid_wrench<T: Real>(&self, motion: &Motion<T>) -> Wrench<T>
    where
        f64: Add<T, Output = T> + Sub<T, Output = T> + Mul<T, Output = T> + Div<T, Output = T>,
    {
        let r_g = constant(self.centroid);
        let force = scale(T::cst(-self.mass()), motion.specific_force_at(r_g));
        Wrench {
            force,
            moment: cross(r_g, force),
        }
    }

    /// The moment of the liquid's pitch and yaw inertia about its centroid (a line mass along x,
    /// inertia diag(0, I, I)): -(I alpha + omega x (I omega)), what "full" mode adds to the point
    /// masses' wrench so that "full" = "increment" + the rigid payload the host carries
    /// ([`CompartmentBodies::rigid_wrench`] and this).
    #[inline]
    pub fn line_inertia_moment<T: Real>(&self, field: &Field<T>) -> Vec3<T>
    where
        f64: Add<T, Output = T> + Sub<T, Output = T> + Mul<T, Output = T> + Div<T, Output = T>,
    {
        let i = self.line_inertia;
        let (w, a) = (field.angular_velocity, field.angular_acceleration);
        let zero = T::cst(0.0);
        let iw = [zero, i * w[1], i * w[2]];
        let ia = [zero, i * a[1], i * a[2]];
        let g = cross(w, iw);
        [-(ia[0] + g[0]), -(ia[1] + g[1]), -(ia[2] + g[2])]
    }
}

/// Largest number of bays per compartment (`baffles_per_compartment` at most 7).
pub const MAX_BAYS: usize = 8;

/// One compartment's longitudinal slosh (docs/model.md section 13): per bay a mass m_x on a
/// spring along x at height h_x, driven by the specific force f_x at the bay's centre
/// (x_j, 0, h_x); its place in the wrench is laterally that of the transverse ball.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurgeBodies {
    /// Number of bays (0: no longitudinal slosh).
    pub bays: usize,
    /// Surge mass per bay m_x [kg] (0: none).
    pub m_x: f64,
    /// Natural circular frequency omega_x [rad/s].
    pub omega: f64,
    /// Damping ratio [-].
    pub zeta: f64,
    /// Each bay's centre (x_j, 0, h_x) relative to O.
    pub centres: [Vec3<f64>; MAX_BAYS],
}

impl SurgeBodies {
    /// No longitudinal slosh.
    pub const NONE: SurgeBodies = SurgeBodies {
        bays: 0,
        m_x: 0.0,
        omega: 0.0,
        zeta: 0.0,
        centres: [[0.0; 3]; MAX_BAYS],
    };

    /// omega_x^2 and 2 zeta omega_x (per unit mass).
    fn coefficients(&self) -> (f64, f64) {
        (self.omega * self.omega, 2.0 * self.zeta * self.omega)
    }

    /// True when the bays carry a surge degree of freedom.
    pub fn active(&self) -> bool {
        self.bays > 0 && self.m_x > 0.0
    }

    /// u'' of bay `j` at displacement `u` and rate `ud`: Newton along x for the mass at
    /// r_j + u e_x, m_x e_x . [f(r_j + u e_x) + u'' e_x] = -k_x u - c_x u' (the Coriolis term
    /// 2 omega x u' e_x is normal to e_x).
    #[inline(always)]
    pub fn surge_ddot<T: Real>(&self, j: usize, u: T, ud: T, field: &Field<T>) -> T
    where
        f64: Add<T, Output = T> + Sub<T, Output = T> + Mul<T, Output = T> + Div<T, Output = T>,
    {
        let r = constant(self.centres[j]);
        let zero = T::cst(0.0);
        let f = field.at(add(r, [u, zero, zero]));
        let (stiff, damp) = self.coefficients();
        -(f[0] + stiff * u + damp * ud)
    }

    /// The surge's wrench about O over the rigid liquid that the transverse bodies already count
    /// (0 at u = u' = u'' = 0), in both load modes: per bay the mass at r_s = r_j' + u e_x (r_j'
    /// the bay's centre moved laterally by the ball's `ball_y`) with force
    /// F_s = -m_x [f(r_s) + 2 omega x u' e_x + u'' e_x], less the same mass rigid at r_j'.
    #[inline]
    pub fn wrench<T: Real>(&self, ball_y: T, uv: &[T], field: &Field<T>) -> Wrench<T>
    where
        f64: Add<T, Output = T> + Sub<T, Output = T> + Mul<T, Output = T> + Div<T, Output = T>,
    {
        let zero = T::cst(0.0);
        let mut w = Wrench::zero();
        if !self.active() {
            return w;
        }
        let m = T::cst(-self.m_x);
        let om = field.angular_velocity;
        // 2 omega x e_x and A e_x.
        let (coriolis, a_x) = (
            [zero, T::cst(2.0) * om[2], -(T::cst(2.0) * om[1])],
            field.columns[0],
        );
        for j in 0..self.bays {
            let (u, ud) = (uv[2 * j], uv[2 * j + 1]);
            let udd = self.surge_ddot(j, u, ud, field);
            let c = self.centres[j];
            let r0 = [T::cst(c[0]), T::cst(c[1]) + ball_y, T::cst(c[2])];
            let du = [u, zero, zero];
            // f(r_s) - f(r0) = A du (f is affine in r), besides 2 omega x u' e_x + u'' e_x.
            let rel = add(scale(u, a_x), add(scale(ud, coriolis), [udd, zero, zero]));
            let df = scale(m, rel);
            let f_s = add(scale(m, field.at(r0)), df);
            // r_s x F_s - r0 x F_0 = r0 x dF + du x F_s.
            let dm = add(cross(r0, df), cross(du, f_s));
            w = w.plus(Wrench {
                force: df,
                moment: dm,
            });
        }
        w
    }

    /// Advances every bay's (u, u') over `h` [s] with `motion` held: the linear system
    /// u'' + 2 zeta omega_x u' + (omega_x^2 - w_y^2 - w_z^2) u = -f_x(r_j) is solved exactly
    /// (its 2 x 2 exponential and integral by a Taylor series with scaling and squaring).
    pub fn advance(&self, uv: &mut [f64], field: &Field, h: f64) {
        if !self.active() {
            return;
        }
        let om = field.angular_velocity;
        let w = self.omega;
        let kappa = w * w - om[1] * om[1] - om[2] * om[2];
        let c = 2.0 * self.zeta * w;
        let (e, phi) = exp_and_integral([[0.0, 1.0], [-kappa, -c]], h);
        for j in 0..self.bays {
            let (u, ud) = (uv[2 * j], uv[2 * j + 1]);
            let f0 = field.at(self.centres[j])[0];
            // x(h) = E x0 + Phi (0, -f0).
            uv[2 * j] = e[0][0] * u + e[0][1] * ud - phi[0][1] * f0;
            uv[2 * j + 1] = e[1][0] * u + e[1][1] * ud - phi[1][1] * f0;
        }
    }
}

type M2 = [[f64; 2]; 2];

fn mul2(a: M2, b: M2) -> M2 {
    let mut c = [[0.0; 2]; 2];
    for i in 0..2 {
        for j in 0..2 {
            c[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j];
        }
    }
    c
}

/// e^(A h) and int_0^h e^(A s) ds of a 2 x 2 matrix.
fn exp_and_integral(a: M2, h: f64) -> (M2, M2) {
    let norm = a.iter().flatten().map(|v| v.abs()).fold(0.0, f64::max) * 2.0 * h;
    let mut squarings = 0;
    let mut hs = h;
    while norm / f64::from(1u32 << squarings.min(30)) > 0.5 && squarings < 60 {
        squarings += 1;
        hs *= 0.5;
    }
    // Taylor: E = sum M^k / k!, Phi = hs sum M^k / (k + 1)! with M = A hs. By Cayley-Hamilton
    // (M^2 = tr M M - det M I) every power is M^k = p_k M + r_k I with p_0 = 0, r_0 = 1,
    // p_(k+1) = tr M p_k + r_k, r_(k+1) = -det M p_k: the series is two scalar ones.
    let m = [[a[0][0] * hs, a[0][1] * hs], [a[1][0] * hs, a[1][1] * hs]];
    let (tr, det) = (m[0][0] + m[1][1], m[0][0] * m[1][1] - m[0][1] * m[1][0]);
    let m_max = m.iter().flatten().map(|v| v.abs()).fold(0.0, f64::max);
    let (mut p_k, mut r_k) = (0.0, 1.0);
    // 1/k! and 1/(k+1)!, and the sums of p_k and r_k weighted by them.
    let (mut inv_fact, mut inv_fact1) = (1.0, 1.0);
    let (mut e_m, mut e_i, mut p_m, mut p_i) = (0.0, 1.0, 0.0, 1.0);
    // Until the terms no longer change E (entries of order 1): the remainder of a series whose
    // ratio is at most |A hs| <= 1/2 is below the last term, whose entries are at most
    // (|p_k| max|M| + |r_k|) / k!. 16 terms at most (|A hs| = 1/2).
    for k in 1..=16 {
        (p_k, r_k) = (tr * p_k + r_k, -det * p_k);
        inv_fact /= k as f64;
        inv_fact1 /= (k + 1) as f64;
        e_m += p_k * inv_fact;
        e_i += r_k * inv_fact;
        p_m += p_k * inv_fact1;
        p_i += r_k * inv_fact1;
        if (p_k.abs() * m_max + r_k.abs()) * inv_fact < 1e-18 {
            break;
        }
    }
    let combine = |cm: f64, ci: f64, s: f64| {
        [
            [s * (cm * m[0][0] + ci), s * (cm * m[0][1])],
            [s * (cm * m[1][0]), s * (cm * m[1][1] + ci)],
        ]
    };
    let mut e = combine(e_m, e_i, 1.0);
    let mut p = combine(p_m, p_i, hs);
    for _ in 0..squarings {
        // Phi(2s) = Phi(s) + E(s) Phi(s), E(2s) = E(s)^2.
        let ep = mul2(e, p);
        for i in 0..2 {
            for j in 0..2 {
                p[i][j] += ep[i][j];
            }
        }
        e = mul2(e, e);
    }
    (e, p)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The undamped oscillator's exponential and its integral against their closed forms, for a
    /// step that needs no scaling and for one that needs squarings; and a damped one against
    /// the same series summed term by term on the matrices.
    #[test]
    fn exponential_and_integral_match_closed_forms() {
        for (w, h) in [(3.0_f64, 1e-3), (3.0, 0.1), (3.0, 2.0), (0.5, 7.0)] {
            let (e, p) = exp_and_integral([[0.0, 1.0], [-w * w, 0.0]], h);
            let (s, c) = (w * h).sin_cos();
            let want_e = [[c, s / w], [-w * s, c]];
            let want_p = [[s / w, (1.0 - c) / (w * w)], [c - 1.0, s / w]];
            for i in 0..2 {
                for j in 0..2 {
                    assert!(
                        (e[i][j] - want_e[i][j]).abs() <= 1e-13 * w.max(1.0),
                        "E {w} {h}"
                    );
                    assert!(
                        (p[i][j] - want_p[i][j]).abs() <= 1e-13 * h.max(1.0),
                        "Phi {w} {h}"
                    );
                }
            }
        }
        let a = [[0.0, 1.0], [-9.0, -1.2]];
        let h = 0.3;
        let (e, p) = exp_and_integral(a, h);
        let ah = [[0.0, 0.3], [-2.7, -0.36]];
        let (mut term, mut want_e, mut want_p) = (
            [[1.0, 0.0], [0.0, 1.0]],
            [[1.0, 0.0], [0.0, 1.0]],
            [[h, 0.0], [0.0, h]],
        );
        for k in 1..40 {
            term = mul2(term, ah);
            for i in 0..2 {
                for j in 0..2 {
                    term[i][j] /= k as f64;
                    want_e[i][j] += term[i][j];
                    want_p[i][j] += h * term[i][j] / (k + 1) as f64;
                }
            }
        }
        for i in 0..2 {
            for j in 0..2 {
                assert!((e[i][j] - want_e[i][j]).abs() <= 1e-14, "damped E");
                assert!((p[i][j] - want_p[i][j]).abs() <= 1e-14, "damped Phi");
            }
        }
    }

    /// The increment, written to cancel exactly at rest, is the full point-mass wrench less the
    /// rigid payload's (to rounding), and "full" is that plus the line mass's inertia moment.
    #[test]
    fn increment_is_full_minus_rigid() {
        let b = CompartmentBodies {
            m_p: 3000.0,
            m_f: 5000.0,
            a_p: 0.6,
            b_p: 0.4,
            c_th: 800.0,
            centre: [1.2, -0.3, 0.9],
            fixed: [1.2, -0.3, 0.5],
            centroid: [1.2, -0.3, 0.6],
            line_inertia: 12000.0,
        };
        let motion = Motion {
            specific_force: [0.5, 2.5, 9.7],
            angular_velocity: [0.1, -0.05, 0.3],
            angular_acceleration: [0.6, 0.2, -0.4],
        };
        let (th, thd) = (0.35, -0.8);
        let (a1, inc) = b.wrench(th, thd, &motion, true);
        let (a2, full) = b.wrench(th, thd, &motion, false);
        assert_eq!(a1, a2);
        assert_eq!(a1, b.theta_ddot(th, thd, &motion));
        let rigid = b.rigid_wrench(&motion);
        let line = b.line_inertia_moment(&motion.field());
        let points = Wrench {
            force: full.force,
            moment: sub(full.moment, line),
        };
        let want = points.minus(rigid);
        for (x, y) in inc.components().iter().zip(want.components()) {
            assert!((x - y).abs() <= 1e-9 * 8000.0 * 9.81, "{x} against {y}");
        }
    }
}
