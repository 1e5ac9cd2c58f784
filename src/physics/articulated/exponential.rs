//! The articulated model's default stepper (docs/model.md section 8.8): the fourth-order exponential
//! time-differencing Runge-Kutta scheme ETDRK4 of Cox and Matthews (J. Comput. Phys. 176, 2002,
//! eqs 26-29) on the split x' = A x + N(x), where A is the Jacobian of the right-hand side at rest
//! (constant for one configuration and fill) and N(x) = f(x) - A x the rest (the inputs, the trig
//! of the lever arms, the pendulums' nonlinearity, the tyre lift-off limit).
//!
//! Why: the published suspension damping makes three unsprung roll modes stiff (about -275, -1026,
//! -1377 1/s at 20 m/s) while every other mode is slower than 60 rad/s; an explicit pair with error
//! control needs about 3.5 steps per millisecond to follow them. The dampers are linear, so A holds
//! the stiff part exactly and the phi-functions of h A integrate it exactly; the explicit stages
//! only see N, which is slow. Constant N is integrated exactly, so a steady state of the model is a
//! fixed point of the step.
//!
//! The matrices e^{hA/2}, e^{hA}, phi_1(hA/2) and phi_1..phi_3(hA) (on the speed columns, the only
//! ones N reaches) come from scaling and modified squaring (Skaflestad and Wright, Appl. Numer.
//! Math. 59, 2009; Higham, Functions of Matrices, SIAM 2008, section 10.7.4): Taylor polynomials
//! of phi_0..phi_3 at 2^-s hA, with s >= 1 and the degree chosen so that the truncation error is
//! below the unit roundoff in a diagonally weighted 1-norm ([`weighted_norm`], [`taylor_degree`]),
//! then s squarings phi_k(2X) = 2^-k [e^X phi_k(X) + sum_{j=1..k} phi_j(X) / (k-j)!], of which
//! the functions at h/2 are the stage before the last. All on fixed-size 24 x 24 and 24 x 13
//! matrices, no allocation; the coordinate rows of A are q' = u, so A's products need only its 13
//! speed rows. docs/model.md section 8.8 gives the cost and the agreement with the block-matrix
//! exponential of Higham's section 10.7.4 (the test below).

use nalgebra::{SMatrix, SVector};

use super::equations::{idx, mat_vec, Bodies, Speeds, State, NU, NX};

/// Longest internal step [s]: a communication interval is cut into equal steps no longer than
/// this (docs/model.md section 8.8 measures the error against it).
pub const MAX_STEP: f64 = 1e-3;

/// `h` rounded to 9 significant decimal digits (a decimal step such as 1e-3 is its own rounding).
pub fn canonical_step(h: f64) -> f64 {
    if !(h.is_finite() && h > 0.0) {
        return h;
    }
    let k = 8 - h.log10().floor() as i32;
    let scale = 10f64.powi(k);
    let c = (h * scale).round() / scale;
    if c > 0.0 && c.is_finite() {
        c
    } else {
        h
    }
}

/// A 24 x 24 matrix of the state.
pub type Square = SMatrix<f64, NX, NX>;
/// The columns of a 24 x 24 matrix that act on the speeds (N has no coordinate part).
pub type Wide = SMatrix<f64, NX, NU>;

/// The linear part A of one set of bodies and the ETDRK4 matrices of one step length h.
#[derive(Debug, Clone, PartialEq)]
pub struct Etdrk4 {
    /// Step length [s] the matrices below are for.
    pub h: f64,
    /// Rows of A for the speeds (the coordinate rows are q' = u exactly).
    pub a_u: SMatrix<f64, NU, NX>,
    /// e^{hA/2}.
    pub e_half: Square,
    /// e^{hA} (a product of its own: the 24 sums of a 24-row product stay in registers, a
    /// stacked 48-row one's do not).
    pub e_full: Square,
    /// Q = (h/2) phi_1(hA/2) on the speed columns.
    pub q: Wide,
    /// [e^{hA/2} Q - Q, 2 Q] side by side: the third stage c = e^{hA/2} a + Q (2 N_b - N_x)
    /// with a = e^{hA/2} x + Q N_x is e^{hA} x + [e^{hA/2} Q - Q, 2 Q] [N_x; N_b], one product
    /// with the stacked remainders instead of a 24 x 24 and a 24 x 13 one.
    pub c_stage: SMatrix<f64, NX, { 2 * NU }>,
    /// Cox-Matthews' [f_1, f_2, f_3] (each times h) on the speed columns, side by side: the final
    /// combination in one pass.
    pub f: SMatrix<f64, NX, { 3 * NU }>,
}

/// The Jacobian rows of the speeds at rest, zero inputs (central differences; A need not be exact:
/// N takes whatever A leaves out).
pub fn linear_part(bodies: &Bodies) -> SMatrix<f64, NU, NX> {
    let mut a = SMatrix::<f64, NU, NX>::zeros();
    let zero = State::zeros();
    for k in 0..NX {
        let h = 1e-6;
        let (mut xp, mut xm) = (zero, zero);
        xp[k] = h;
        xm[k] = -h;
        let (fp, fm) = (bodies.rhs(&xp, 0.0, 0.0).1, bodies.rhs(&xm, 0.0, 0.0).1);
        for i in 0..NU {
            a[(i, k)] = (fp[i] - fm[i]) / (2.0 * h);
        }
    }
    a
}

/// Speed columns (the first [`NU`]) of phi_0 = e^{zA}, phi_1, phi_2 and phi_3 of one zA, side by
/// side: ETDRK4 needs no more, and the coordinate columns of e^{zA} follow from them
/// ([`full_exponential`]).
type Columns = SMatrix<f64, NX, { 4 * NU }>;

/// The speed rows of zA on the coordinate columns.
type Stiffness = SMatrix<f64, NU, { NX - NU }>;

/// Unit roundoff of f64, 2^-53: the bound on the Taylor truncation error.
const UNIT_ROUNDOFF: f64 = f64::EPSILON / 2.0;

/// Largest weighted norm theta of the scaled argument 2^-s h A at which the Taylor polynomials are
/// evaluated (the degree follows from theta, [`taylor_degree`]).
pub const THETA_MAX: f64 = 2.0;

/// Column-major product a b (fixed sizes; each column of the product is summed in a local array
/// that the compiler keeps in registers, the inner loop runs down a column of a and vectorises).
#[inline]
fn mul<const R: usize, const K: usize, const C: usize>(
    a: &SMatrix<f64, R, K>,
    b: &SMatrix<f64, K, C>,
) -> SMatrix<f64, R, C> {
    let mut out = SMatrix::<f64, R, C>::zeros();
    let (ad, bd) = (a.as_slice(), b.as_slice());
    for (j, oc) in out.as_mut_slice().chunks_exact_mut(R).enumerate() {
        let mut acc = [0.0; R];
        for k in 0..K {
            let bkj = bd[j * K + k];
            let ac = &ad[k * R..(k + 1) * R];
            for i in 0..R {
                acc[i] += ac[i] * bkj;
            }
        }
        oc.copy_from_slice(&acc);
    }
    out
}

/// Rows of the speed part of zA padded from 13 to 16 (the three extra rows zero), so that the
/// products' inner loop runs over a multiple of the vector width.
const PAD: usize = 16;
type Padded = SMatrix<f64, PAD, NX>;

/// The weighted 1-norm ||D^-1 h A D||_1, D = diag(1 on the speeds, d on the coordinates),
/// minimised over d = 2^0 .. 2^-16. It is a norm of h A, so the truncation bound holds in it;
/// and a power-of-two D changes no rounding, so the computation in the original coordinates is
/// the computation in the balanced ones. Much smaller than the plain 1-norm (about 1.6 against 11
/// for hA at 1 ms, paper preset at 20 m/s): the stiffness columns of A (spring and tyre rates over
/// inertias, up to about 1e4 1/s^2) meet the unit rows q' = u.
pub fn weighted_norm(a_u: &SMatrix<f64, NU, NX>, active: &[bool; NU], h: f64) -> f64 {
    let sums: [f64; NX] =
        std::array::from_fn(|k| a_u.column(k).iter().map(|v| v.abs()).sum::<f64>());
    let best = (0..=16)
        .map(|p| {
            let d = 0.5f64.powi(p);
            let speeds = (0..NU).map(|k| {
                let unit = if k >= 2 && active[k] { 1.0 / d } else { 0.0 };
                sums[k] + unit
            });
            let coordinates = (NU..NX).map(|k| sums[k] * d);
            speeds.chain(coordinates).fold(0.0, f64::max)
        })
        .fold(f64::INFINITY, f64::min);
    best * h
}

/// The degree N of the Taylor polynomial of phi_0 (that of phi_k is N - k) at weighted norm
/// `theta`: the smallest N >= 4 with k! sum_{i>N} theta^{i-k} / i! <= 2^-53 for k = 0..3, i.e.
/// every phi_k(X) = sum_j X^j / (j+k)! truncated with an error (in the weighted norm) at most the
/// unit roundoff relative to phi_k(0) = 1/k!. The sum is bounded by its first term over
/// 1 - theta / (N + 2).
pub fn taylor_degree(theta: f64) -> usize {
    if !(theta > 0.0) {
        return 4;
    }
    let mut n = 4;
    loop {
        let tail = 1.0 / (1.0 - theta / (n as f64 + 2.0));
        // theta^{N+1} / (N+1)!
        let lead = (1..=n + 1).fold(1.0, |acc, i| acc * theta / i as f64);
        let worst = [1.0, 1.0, 2.0, 6.0]
            .iter()
            .enumerate()
            .map(|(k, fact)| lead / theta.powi(k as i32) * fact)
            .fold(0.0, f64::max);
        if (tail > 0.0 && worst * tail <= UNIT_ROUNDOFF) || n >= 64 {
            return n;
        }
        n += 1;
    }
}

/// zA y + c I's speed columns, for a 24 x 13 y: the speed rows from `za` (zA's speed rows,
/// padded), the coordinate rows from q' = u (row j + Q_OFFSET of zA y is z times row j of y, for
/// an active speed j >= 2).
#[inline]
fn times_a_plus(za: &Padded, active: &[bool; NU], z: f64, y: &Wide, c: f64) -> Wide {
    let mut out = Wide::zeros();
    let (ad, yd) = (za.as_slice(), y.as_slice());
    for j in 0..NU {
        let mut acc = [0.0; PAD];
        for k in 0..NX {
            let b = yd[j * NX + k];
            let col = &ad[k * PAD..(k + 1) * PAD];
            for i in 0..PAD {
                acc[i] += col[i] * b;
            }
        }
        acc[j] += c;
        let oc = &mut out.as_mut_slice()[j * NX..(j + 1) * NX];
        oc[..NU].copy_from_slice(&acc[..NU]);
        for r in 2..NU {
            if active[r] {
                oc[r + idx::Q_OFFSET] = yd[j * NX + r] * z;
            }
        }
    }
    out
}

/// The speed columns of phi_k(zA), k = 0..3, from their Taylor polynomials of degree N - k:
/// phi_3 by Horner, then phi_{k-1} = I / (k-1)! + zA phi_k (exact identities, so that the four are
/// the Taylor polynomials of one another).
fn taylor(za: &Padded, active: &[bool; NU], z: f64, n: usize) -> Columns {
    let inv_fact = |i: usize| 1.0 / (1..=i).fold(1.0, |acc, j| acc * j as f64);
    let mut y = Wide::from_fn(|i, k| if i == k { inv_fact(n) } else { 0.0 });
    for i in (3..n).rev() {
        y = times_a_plus(za, active, z, &y, inv_fact(i));
    }
    let mut c = Columns::zeros();
    c.fixed_columns_mut::<NU>(3 * NU).copy_from(&y);
    for (k, diag) in [(2, 0.5), (1, 1.0), (0, 1.0)] {
        y = times_a_plus(za, active, z, &y, diag);
        c.fixed_columns_mut::<NU>(k * NU).copy_from(&y);
    }
    c
}

/// phi_k's speed columns out of [`Columns`].
#[inline]
fn part(c: &Columns, k: usize) -> Wide {
    c.fixed_columns::<NU>(k * NU).into_owned()
}

/// The full e^{zA} from the speed columns of phi_0 and phi_1: e^{zA} = I + phi_1(zA) zA, and the
/// coordinate columns of zA are zero outside the speed rows (q' = u does not depend on q), so the
/// coordinate columns of e^{zA} are I + phi_1(zA)'s speed columns times `za_uq`.
fn full_exponential(c: &Columns, za_uq: &Stiffness) -> Square {
    let mut e = Square::zeros();
    e.fixed_columns_mut::<NU>(0)
        .copy_from(&c.fixed_columns::<NU>(0));
    e.fixed_columns_mut::<{ NX - NU }>(NU)
        .copy_from(&mul(&part(c, 1), za_uq));
    for i in NU..NX {
        e[(i, i)] += 1.0;
    }
    e
}

/// One modified squaring, zA to 2zA (Skaflestad and Wright 2009; Higham, Functions of Matrices,
/// section 10.7.4): phi_k(2zA) = 2^-k [e^{zA} phi_k(zA) + sum_{j=1..k} phi_j(zA) / (k-j)!].
fn double(e: &Square, c: &Columns) -> Columns {
    let mut p = mul(e, c);
    let (pd, cd) = (p.as_mut_slice(), c.as_slice());
    let w = NX * NU;
    for i in 0..w {
        let (c1, c2, c3) = (cd[w + i], cd[2 * w + i], cd[3 * w + i]);
        pd[w + i] = (pd[w + i] + c1) * 0.5;
        pd[2 * w + i] = (pd[2 * w + i] + c1 + c2) * 0.25;
        pd[3 * w + i] = (pd[3 * w + i] + c1 * 0.5 + c2 + c3) * 0.125;
    }
    p
}

/// The number of squarings s >= 1 for weighted norm `norm` of hA: the least with
/// norm / 2^s <= [`THETA_MAX`].
pub fn squarings(norm: f64) -> i32 {
    let mut s = 1;
    while norm * 0.5f64.powi(s) > THETA_MAX && s < 60 {
        s += 1;
    }
    s
}

/// Vectors of speeds one above the other (M = K NU).
#[inline(always)]
fn stack<const K: usize, const M: usize>(parts: &[&Speeds; K]) -> SVector<f64, M> {
    debug_assert_eq!(M, K * NU);
    let mut v = SVector::<f64, M>::zeros();
    for (k, p) in parts.iter().enumerate() {
        v.as_mut_slice()[k * NU..(k + 1) * NU].copy_from_slice(p.as_slice());
    }
    v
}

impl Etdrk4 {
    /// The matrices for `bodies` and internal step `h` [s].
    pub fn new(bodies: &Bodies, h: f64) -> Self {
        let mut e = Self {
            h,
            a_u: SMatrix::zeros(),
            e_half: Square::zeros(),
            e_full: Square::zeros(),
            q: Wide::zeros(),
            c_stage: SMatrix::zeros(),
            f: SMatrix::zeros(),
        };
        e.rebuild(bodies, h);
        e
    }

    /// Recomputes every matrix in place for `bodies` and `h` [s] (no allocation): A, then
    /// e^{hA/2}, e^{hA} and the speed columns of phi_1(hA/2) and phi_1..phi_3(hA) by scaling and
    /// modified squaring (the Taylor polynomials at 2^-s hA, weighted norm at most
    /// [`THETA_MAX`], then s >= 1 squarings; the functions at h/2 are those before the last).
    pub fn rebuild(&mut self, bodies: &Bodies, h: f64) {
        let active = &bodies.active;
        self.h = h;
        self.a_u = linear_part(bodies);
        let a_u = &self.a_u;
        let norm = weighted_norm(a_u, active, h);
        let s = squarings(norm);
        let z0 = h * 0.5f64.powi(s);
        let n = taylor_degree(norm * 0.5f64.powi(s));
        let stiffness = |z: f64| -> Stiffness { a_u.fixed_columns::<{ NX - NU }>(NU) * z };
        let za = Padded::from_fn(|i, k| if i < NU { a_u[(i, k)] * z0 } else { 0.0 });
        let mut c = taylor(&za, active, z0, n);
        let mut z = z0;
        for _ in 1..s {
            c = double(&full_exponential(&c, &stiffness(z)), &c);
            z *= 2.0;
        }
        // z = h/2 here (exactly: powers of two).
        self.e_half = full_exponential(&c, &stiffness(z));
        self.q = part(&c, 1) * (0.5 * h);
        let eq = mul(&self.e_half, &self.q);
        self.c_stage
            .fixed_columns_mut::<NU>(0)
            .copy_from(&(eq - self.q));
        self.c_stage
            .fixed_columns_mut::<NU>(NU)
            .copy_from(&(self.q * 2.0));
        let c = double(&self.e_half, &c);
        let e_full = full_exponential(&c, &stiffness(h));
        self.e_full = e_full;
        // Cox and Matthews' f_1, f_2, f_3 (eq. 29, times h) from phi_1..phi_3(hA): f1 + 4 f2 + f3
        // = phi_1, so that a constant N is integrated exactly (a steady state stays put).
        let (cd, w) = (c.as_slice(), NX * NU);
        let fd = self.f.as_mut_slice();
        for i in 0..w {
            let (p1, p2, p3) = (cd[w + i], cd[2 * w + i], cd[3 * w + i]);
            fd[i] = h * (p1 - 3.0 * p2 + 4.0 * p3);
            fd[w + i] = h * (p2 - 2.0 * p3);
            fd[2 * w + i] = h * (4.0 * p3 - p2);
        }
    }

    /// N(y) = f(y) - A y from the right-hand side f(y) (its speed part: the coordinate part of N is
    /// zero, q' = u being linear and in A exactly).
    #[inline(always)]
    pub fn remainder(&self, f: &State, y: &State) -> Speeds {
        f.fixed_rows::<NU>(0) - mat_vec(&self.a_u, y)
    }

    /// One step of length `self.h` from `x` with f(x) = `fx`, the right-hand side `rhs`; returns
    /// the new state and f there (for the next step and the outputs), or None when a stage is not
    /// finite.
    #[inline(always)]
    pub fn step(
        &self,
        x: &State,
        fx: &State,
        mut rhs: impl FnMut(&State) -> State,
    ) -> Option<(State, State)> {
        let n_x = self.remainder(fx, x);
        let (ex, e2x) = (mat_vec(&self.e_half, x), mat_vec(&self.e_full, x));
        let a = ex + mat_vec(&self.q, &n_x);
        let fa = rhs(&a);
        let n_a = self.remainder(&fa, &a);
        let b = ex + mat_vec(&self.q, &n_a);
        let fb = rhs(&b);
        let n_b = self.remainder(&fb, &b);
        let c = e2x + mat_vec(&self.c_stage, &stack(&[&n_x, &n_b]));
        let fc = rhs(&c);
        let n_c = self.remainder(&fc, &c);
        let n_ab = 2.0 * (n_a + n_b);
        let x_new = e2x + mat_vec(&self.f, &stack(&[&n_x, &n_ab, &n_c]));
        let f_new = rhs(&x_new);
        if x_new.iter().chain(f_new.iter()).all(|v| v.is_finite()) {
            Some((x_new, f_new))
        } else {
            None
        }
    }
}

#[cfg(test)]
mod tests {
    //! The scaling and modified squaring against an independent computation of the same matrices:
    //! nalgebra's `DMatrix::exp` (Pade with scaling and squaring) of the 96 x 96 block matrix
    //! [[tA, I, 0, 0], [0, 0, I, 0], [0, 0, 0, I], [0, 0, 0, 0]], whose first block row is
    //! [e^{tA}, phi_1, phi_2, phi_3] (Higham, Functions of Matrices, 2008, section 10.7.4): the
    //! construction the stepper used before.
    use super::*;
    use crate::articulated::{ArticulatedConfig, Inputs, Model};
    use crate::params::{LiquidModel, Mode, PendulumSource};
    use crate::physics::articulated::RollGeometry;
    use crate::TankPreset;
    use nalgebra::DMatrix;

    /// The full A: the speed rows, and q' = u for the active coordinates.
    fn full_matrix(bodies: &Bodies, a_u: &SMatrix<f64, NU, NX>) -> DMatrix<f64> {
        let mut a = DMatrix::zeros(NX, NX);
        for i in 0..NU {
            for k in 0..NX {
                a[(i, k)] = a_u[(i, k)];
            }
        }
        for j in 2..NU {
            if bodies.active[j] {
                a[(j + idx::Q_OFFSET, j)] = 1.0;
            }
        }
        a
    }

    /// e^{tA}, phi_1, phi_2, phi_3 of tA from one exponential of the block matrix.
    fn block_phi(a: &DMatrix<f64>, t: f64) -> [DMatrix<f64>; 4] {
        let n = NX;
        let mut big = DMatrix::zeros(4 * n, 4 * n);
        for i in 0..n {
            for k in 0..n {
                big[(i, k)] = t * a[(i, k)];
            }
            for b in 0..3 {
                big[(b * n + i, (b + 1) * n + i)] = 1.0;
            }
        }
        let e = big.exp();
        std::array::from_fn(|b| e.view((0, b * n), (n, n)).into_owned())
    }

    /// The stepper's matrices as they were built before: two block exponentials.
    struct Reference {
        e_half: DMatrix<f64>,
        e_full: DMatrix<f64>,
        q: DMatrix<f64>,
        f: [DMatrix<f64>; 3],
        phi1_h: DMatrix<f64>,
    }

    fn reference(bodies: &Bodies, h: f64) -> Reference {
        let a = full_matrix(bodies, &linear_part(bodies));
        let [e_full, p1, p2, p3] = block_phi(&a, h);
        let [e_half, p1_half, _, _] = block_phi(&a, 0.5 * h);
        let f1 = &p1 - 3.0 * &p2 + 4.0 * &p3;
        let f2 = &p2 - 2.0 * &p3;
        let f3 = -&p2 + 4.0 * &p3;
        let speeds = |m: &DMatrix<f64>, s: f64| m.columns(0, NU) * s;
        Reference {
            e_half,
            e_full,
            q: speeds(&p1_half, 0.5 * h),
            f: [speeds(&f1, h), speeds(&f2, h), speeds(&f3, h)],
            phi1_h: speeds(&p1, h),
        }
    }

    fn dynamic<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>) -> DMatrix<f64> {
        DMatrix::from_fn(R, C, |i, k| m[(i, k)])
    }

    /// max |new - reference| / max |reference|.
    fn relative(new: &DMatrix<f64>, reference: &DMatrix<f64>) -> f64 {
        (new - reference).amax() / reference.amax()
    }

    /// The largest relative difference over the stepper's matrices, and that of f1 + 4 f2 + f3
    /// against h phi_1(hA) (the reference's).
    fn compare(bodies: &Bodies, h: f64) -> (f64, f64) {
        let new = Etdrk4::new(bodies, h);
        let r = reference(bodies, h);
        let f = |b: usize| dynamic(&new.f.fixed_columns::<NU>(b * NU).into_owned());
        // The third stage's [e^{hA/2} Q - Q, 2 Q] from the reference's factors.
        let mut c_stage = DMatrix::zeros(NX, 2 * NU);
        let eq = &r.e_half * &r.q;
        c_stage.columns_mut(0, NU).copy_from(&(&eq - &r.q));
        c_stage.columns_mut(NU, NU).copy_from(&(&r.q * 2.0));
        let d = [
            relative(&dynamic(&new.e_half), &r.e_half),
            relative(&dynamic(&new.e_full), &r.e_full),
            relative(&dynamic(&new.c_stage), &c_stage),
            relative(&dynamic(&new.q), &r.q),
            relative(&f(0), &r.f[0]),
            relative(&f(1), &r.f[1]),
            relative(&f(2), &r.f[2]),
        ];
        let sum = f(0) + 4.0 * f(1) + f(2);
        (d.into_iter().fold(0.0, f64::max), relative(&sum, &r.phi1_h))
    }

    fn bodies(cfg: ArticulatedConfig, fill: f64) -> Bodies {
        let inputs = Inputs {
            fills: [fill; 4],
            ..Inputs::default()
        };
        Model::with_inputs(cfg, inputs).unwrap().bodies().clone()
    }

    #[test]
    fn squaring_matches_the_block_exponential() {
        let mut cases = Vec::new();
        for mode in [Mode::Vehicle, Mode::RollPlane, Mode::Tank] {
            for liquid in LiquidModel::ALL {
                let speeds: &[f64] = if mode == Mode::Vehicle {
                    &[0.5, 5.0, 20.0, 35.0, 40.0]
                } else {
                    &[20.0]
                };
                for &speed in speeds {
                    for fill in [0.0, 0.3, 0.6, 1.0] {
                        let cfg = ArticulatedConfig {
                            mode,
                            liquid,
                            speed,
                            ..ArticulatedConfig::default()
                        };
                        cases.push((cfg, fill));
                    }
                }
            }
        }
        // The other settings the tests use: the modal pendulum, small-angle lever arms, slosh
        // damping, the smallest and largest tank.
        let d = ArticulatedConfig::default();
        for cfg in [
            ArticulatedConfig {
                pendulum_source: PendulumSource::Modal,
                ..d
            },
            ArticulatedConfig {
                roll_geometry: RollGeometry::SmallAngle,
                ..d
            },
            ArticulatedConfig {
                slosh_damping_ratio: 0.5,
                ..d
            },
            ArticulatedConfig {
                tank: TankPreset::T1.section(),
                ..d
            },
            ArticulatedConfig {
                tank: TankPreset::T5.section(),
                slosh_damping_ratio: 0.05,
                ..d
            },
        ] {
            for fill in [0.3, 0.6, 0.9] {
                cases.push((cfg, fill));
            }
        }
        let (mut worst, mut worst_sum) = (0.0f64, 0.0f64);
        for (cfg, fill) in cases {
            let b = bodies(cfg, fill);
            for h in [1e-3, 2.5e-4, 1e-4, 1e-6] {
                let (diff, sum) = compare(&b, h);
                assert!(
                    diff < 1e-13 && sum < 1e-13,
                    "{:?} {:?} V {} fill {fill} h {h}: matrices {diff:e}, f1 + 4 f2 + f3 {sum:e}",
                    cfg.mode,
                    cfg.liquid,
                    cfg.speed
                );
                worst = worst.max(diff);
                worst_sum = worst_sum.max(sum);
            }
        }
        eprintln!("largest relative difference {worst:e}, f1 + 4 f2 + f3 - phi_1: {worst_sum:e}");
    }
}

#[cfg(test)]
mod rebuild_tests {
    //! The in-place rebuild gives the matrices of a new build, and a model's clone that shares them
    //! keeps its own when the other rebuilds.
    use super::*;
    use crate::articulated::{ArticulatedConfig, Inputs, Model};

    #[test]
    fn rebuild_in_place_is_a_new_build() {
        let a = Model::new(ArticulatedConfig::default()).unwrap();
        let inputs = Inputs {
            fills: [0.3, 0.0, 1.0, 0.45],
            ..Inputs::default()
        };
        let b = Model::with_inputs(ArticulatedConfig::default(), inputs).unwrap();
        let mut e = Etdrk4::new(a.bodies(), 1e-3);
        e.rebuild(b.bodies(), 2.5e-4);
        assert!(e == Etdrk4::new(b.bodies(), 2.5e-4));
    }

    #[test]
    fn a_clone_keeps_its_matrices() {
        let inputs = Inputs {
            steer: 0.02,
            ..Inputs::default()
        };
        let fresh = || Model::with_inputs(ArticulatedConfig::default(), inputs).unwrap();
        let mut m = fresh();
        m.step(1e-3).unwrap();
        let mut twin = m.clone();
        // m needs matrices for a new step length while twin shares the 1 ms ones: a new Arc.
        m.step(5e-4).unwrap();
        m.set_fill(1, 0.4).unwrap();
        m.step(1e-3).unwrap();
        twin.step(1e-3).unwrap();
        let mut reference = fresh();
        reference.step(1e-3).unwrap();
        reference.step(1e-3).unwrap();
        assert_eq!(twin.state(), reference.state());
        // The same steps without a clone rebuild in place, to the same result.
        let mut other = fresh();
        other.step(1e-3).unwrap();
        other.step(5e-4).unwrap();
        other.set_fill(1, 0.4).unwrap();
        other.step(1e-3).unwrap();
        assert_eq!(m.state(), other.state());
    }
}
