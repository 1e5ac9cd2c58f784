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

use nalgebra::{DMatrix, SMatrix, SVector};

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
    /// [e^{hA/2}; e^{hA}] stacked: both products with the state in one pass.
    pub e_both: SMatrix<f64, { 2 * NX }, NX>,
    /// Q = (h/2) phi_1(hA/2) on the speed columns.
    pub q: Wide,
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

/// e^{tA} and phi_1..phi_3 of tA from one exponential of the block matrix
/// [[tA, I, 0, 0], [0, 0, I, 0], [0, 0, 0, I], [0, 0, 0, 0]] (its first block row is
/// [e^{tA}, phi_1, phi_2, phi_3]; Higham, Functions of Matrices, 2008, section 10.7.4).
fn phi_functions(a: &DMatrix<f64>, t: f64) -> [DMatrix<f64>; 4] {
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

fn square(m: &DMatrix<f64>) -> Square {
    Square::from_fn(|i, k| m[(i, k)])
}

fn wide(m: &DMatrix<f64>, scale: f64) -> Wide {
    Wide::from_fn(|i, k| scale * m[(i, k)])
}

/// The first and second halves of a stacked 48-vector.
#[inline(always)]
fn halves(v: &SVector<f64, { 2 * NX }>) -> (State, State) {
    (
        State::from_fn(|i, _| v[i]),
        State::from_fn(|i, _| v[NX + i]),
    )
}

impl Etdrk4 {
    /// The matrices for `bodies` and internal step `h` [s].
    pub fn new(bodies: &Bodies, h: f64) -> Self {
        let a_u = linear_part(bodies);
        let a = full_matrix(bodies, &a_u);
        let [e_full, p1, p2, p3] = phi_functions(&a, h);
        let [e_half, p1_half, _, _] = phi_functions(&a, 0.5 * h);
        let f1 = &p1 - 3.0 * &p2 + 4.0 * &p3;
        let f2 = &p2 - 2.0 * &p3;
        let f3 = -&p2 + 4.0 * &p3;
        // phi_1 is kept for the consistency f1 + 4 f2 + f3 = phi_1 (a steady state stays put).
        debug_assert!((&f1 + 4.0 * &f2 + &f3 - &p1).amax() < 1e-9);
        let e_both = SMatrix::<f64, { 2 * NX }, NX>::from_fn(|i, k| {
            if i < NX {
                e_half[(i, k)]
            } else {
                e_full[(i - NX, k)]
            }
        });
        let f = SMatrix::<f64, NX, { 3 * NU }>::from_fn(|i, k| {
            h * [&f1, &f2, &f3][k / NU][(i, k % NU)]
        });
        Self {
            h,
            a_u,
            e_half: square(&e_half),
            e_both,
            q: wide(&p1_half, 0.5 * h),
            f,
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
        let (ex, e2x) = halves(&mat_vec(&self.e_both, x));
        let a = ex + mat_vec(&self.q, &n_x);
        let fa = rhs(&a);
        let n_a = self.remainder(&fa, &a);
        let b = ex + mat_vec(&self.q, &n_a);
        let fb = rhs(&b);
        let n_b = self.remainder(&fb, &b);
        let c = mat_vec(&self.e_half, &a) + mat_vec(&self.q, &(2.0 * n_b - n_x));
        let fc = rhs(&c);
        let n_c = self.remainder(&fc, &c);
        let n_ab = 2.0 * (n_a + n_b);
        let stacked = SVector::<f64, { 3 * NU }>::from_fn(|i, _| match i / NU {
            0 => n_x[i],
            1 => n_ab[i - NU],
            _ => n_c[i - 2 * NU],
        });
        let x_new = e2x + mat_vec(&self.f, &stacked);
        let f_new = rhs(&x_new);
        if x_new.iter().chain(f_new.iter()).all(|v| v.is_finite()) {
            Some((x_new, f_new))
        } else {
            None
        }
    }
}
