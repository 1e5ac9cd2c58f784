//! Forward-mode automatic differentiation for the equations of motion of docs/model.md section 5
//! (no paper equation of its own): a [`Scalar`] is what the right-hand side and the outputs are
//! written over, `f64` for simulation and [`Dual`] (a value with one tangent) for exact directional
//! derivatives of the same code. For `f64` every operation is the plain one, so the generic
//! right-hand side compiles to the same machine code as before.

use std::ops::{Add, Div, Mul, Neg, Sub};

/// The number type of the generic right-hand side: field operations with itself and with `f64`
/// constants (the model's parameters), and the sine and cosine of [`crate::trig`].
pub trait Scalar:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Add<f64, Output = Self>
    + Sub<f64, Output = Self>
    + Mul<f64, Output = Self>
    + Div<f64, Output = Self>
{
    /// A constant (tangent 0).
    fn cst(v: f64) -> Self;
    /// The value (without the tangent).
    fn value(self) -> f64;
    /// (sin x, cos x), as [`crate::trig::sin_cos`] for the value.
    fn sin_cos(self) -> (Self, Self);
    /// (sin, cos) of two values at once: [`Scalar::sin_cos`] of each (for `f64`
    /// [`crate::trig::sin_cos2`], the same bits with the two polynomials side by side).
    #[inline(always)]
    fn sin_cos_pair(a: Self, b: Self) -> ((Self, Self), (Self, Self)) {
        (a.sin_cos(), b.sin_cos())
    }
}

impl Scalar for f64 {
    #[inline(always)]
    fn cst(v: f64) -> Self {
        v
    }
    #[inline(always)]
    fn value(self) -> f64 {
        self
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        crate::trig::sin_cos(self)
    }
    #[inline(always)]
    fn sin_cos_pair(a: Self, b: Self) -> ((Self, Self), (Self, Self)) {
        crate::trig::sin_cos2(a, b)
    }
}

/// A dual number v + d eps (eps^2 = 0): the value of an expression and its derivative along one
/// direction.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Dual {
    pub v: f64,
    pub d: f64,
}

impl Dual {
    /// A variable with tangent `d` (1 for the variable differentiated by, 0 for the others).
    pub const fn new(v: f64, d: f64) -> Self {
        Self { v, d }
    }
}

impl Scalar for Dual {
    #[inline(always)]
    fn cst(v: f64) -> Self {
        Self { v, d: 0.0 }
    }
    #[inline(always)]
    fn value(self) -> f64 {
        self.v
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        let (s, c) = crate::trig::sin_cos(self.v);
        (
            Self {
                v: s,
                d: c * self.d,
            },
            Self {
                v: c,
                d: -s * self.d,
            },
        )
    }
}

impl Add for Dual {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        Self {
            v: self.v + o.v,
            d: self.d + o.d,
        }
    }
}
impl Sub for Dual {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        Self {
            v: self.v - o.v,
            d: self.d - o.d,
        }
    }
}
impl Mul for Dual {
    type Output = Self;
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        Self {
            v: self.v * o.v,
            d: self.d * o.v + self.v * o.d,
        }
    }
}
impl Div for Dual {
    type Output = Self;
    #[inline(always)]
    fn div(self, o: Self) -> Self {
        let q = self.v / o.v;
        Self {
            v: q,
            d: (self.d - q * o.d) / o.v,
        }
    }
}
impl Neg for Dual {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        Self {
            v: -self.v,
            d: -self.d,
        }
    }
}
impl Add<f64> for Dual {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: f64) -> Self {
        Self {
            v: self.v + o,
            d: self.d,
        }
    }
}
impl Sub<f64> for Dual {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: f64) -> Self {
        Self {
            v: self.v - o,
            d: self.d,
        }
    }
}
impl Mul<f64> for Dual {
    type Output = Self;
    #[inline(always)]
    fn mul(self, o: f64) -> Self {
        Self {
            v: self.v * o,
            d: self.d * o,
        }
    }
}
impl Div<f64> for Dual {
    type Output = Self;
    #[inline(always)]
    fn div(self, o: f64) -> Self {
        Self {
            v: self.v / o,
            d: self.d / o,
        }
    }
}
impl Add<Dual> for f64 {
    type Output = Dual;
    #[inline(always)]
    fn add(self, o: Dual) -> Dual {
        Dual {
            v: self + o.v,
            d: o.d,
        }
    }
}
impl Sub<Dual> for f64 {
    type Output = Dual;
    #[inline(always)]
    fn sub(self, o: Dual) -> Dual {
        Dual {
            v: self - o.v,
            d: -o.d,
        }
    }
}
impl Div<Dual> for f64 {
    type Output = Dual;
    #[inline(always)]
    fn div(self, o: Dual) -> Dual {
        let q = self / o.v;
        Dual {
            v: q,
            d: -q * o.d / o.v,
        }
    }
}
impl Mul<Dual> for f64 {
    type Output = Dual;
    #[inline(always)]
    fn mul(self, o: Dual) -> Dual {
        Dual {
            v: self * o.v,
            d: self * o.d,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// d/dx of x sin(x) / (1 + x^2) against its closed form.
    #[test]
    fn derivative_of_a_quotient_with_sine() {
        for x in [-0.7, 0.1, 0.5] {
            let d = Dual::new(x, 1.0);
            let (s, _) = d.sin_cos();
            let f = d * s / (1.0 + d * d);
            let want = ((x.sin() + x * x.cos()) * (1.0 + x * x) - x * x.sin() * 2.0 * x)
                / (1.0 + x * x).powi(2);
            assert!((f.d - want).abs() < 1e-15, "{x}: {} {want}", f.d);
        }
    }
}
