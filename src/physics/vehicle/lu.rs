//! The solve of the single unit's M a = f (docs/model.md, appendix, "Solving M a = f"): Gaussian
//! elimination without pivoting and without a division on the way, and the solve from its
//! factors; with the test of the premise that makes pivoting unneeded (M is S diag(V, 1, 1, 1)
//! with S symmetric positive definite, section 5).

use std::ops::{Add, Div, Mul, Sub};

use super::equations::Real;

/// M's factors from Gaussian elimination without pivoting and without a division on the way: at
/// step k row i becomes p_k row i - m_ik row k (p_k the pivot), so that the only divisions, the
/// pivots' reciprocals, are independent of each other and come last (a shorter chain of waits
/// than dividing at each step). Holds the multipliers m_ik below the diagonal, the pivots on it,
/// U's rows divided by their pivots above it, and the reciprocals 1 / p_k. Without pivoting: the
/// single unit's M is S diag(V, 1, 1, 1) with S symmetric positive definite (docs/model.md
/// section 5, "Solving M a = f"), whose elimination needs none. Not finite when a pivot is zero.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct Factors<T> {
    lu: [[T; 4]; 4],
    inv: [T; 4],
}

/// The [`Factors`] of `m`.
#[inline(always)]
pub(crate) fn lu_factor<T: Real>(mut m: [[T; 4]; 4]) -> Factors<T>
where
    f64: Add<T, Output = T> + Sub<T, Output = T> + Mul<T, Output = T> + Div<T, Output = T>,
{
    for k in 0..4 {
        let p = m[k][k];
        for i in k + 1..4 {
            let l = m[i][k];
            for j in k + 1..4 {
                m[i][j] = p * m[i][j] - l * m[k][j];
            }
        }
    }
    let inv: [T; 4] = std::array::from_fn(|k| 1.0 / m[k][k]);
    for k in 0..4 {
        for j in k + 1..4 {
            m[k][j] = m[k][j] * inv[k];
        }
    }
    Factors { lu: m, inv }
}

/// Solves m x = r from the [`Factors`] of m: the elimination's operations on r, then back
/// substitution.
#[inline(always)]
pub(crate) fn lu_solve<T: Real>(f: &Factors<T>, mut r: [T; 4]) -> [T; 4]
where
    f64: Add<T, Output = T> + Sub<T, Output = T> + Mul<T, Output = T> + Div<T, Output = T>,
{
    let lu = &f.lu;
    for k in 0..4 {
        for i in k + 1..4 {
            r[i] = lu[k][k] * r[i] - lu[i][k] * r[k];
        }
    }
    for i in (0..4).rev() {
        r[i] = r[i] * f.inv[i];
        for j in i + 1..4 {
            r[i] = r[i] - lu[i][j] * r[j];
        }
    }
    r
}

#[cfg(test)]
mod tests {
    use crate::params::{LiquidModel, Mode, ModelConfig};
    use crate::vehicle::{Inputs, Model};

    /// The premise of the elimination without pivoting ([`lu_factor`], docs/model.md section 5,
    /// "Solving M a = f"): the M that [`Equations::system`] assembles is S diag(V, 1, 1, 1) with S
    /// symmetric positive definite (with 1 for V outside vehicle mode, where that column is an
    /// identity column), in every mode, sloshing and rigid, at random states up to large angles.
    /// A term that breaks this calls for a solve with pivoting.
    #[test]
    fn mass_matrix_is_a_column_scaled_symmetric_positive_definite_matrix() {
        use nalgebra::Matrix4;
        let mut bits = crate::physics::xorshift(4242);
        let mut rnd = move || (bits() % 2_000_001) as f64 / 1_000_000.0 - 1.0;
        for mode in Mode::ALL {
            for liquid in [LiquidModel::Sloshing, LiquidModel::Rigid] {
                for fill in [0.0, 0.3, 0.7, 1.0] {
                    let cfg = ModelConfig {
                        mode,
                        liquid,
                        ..ModelConfig::default()
                    };
                    let m = Model::with_inputs(
                        cfg,
                        Inputs {
                            fill,
                            ..Inputs::default()
                        },
                    )
                    .unwrap();
                    let v = if mode == Mode::Vehicle {
                        cfg.speed
                    } else {
                        1.0
                    };
                    for _ in 0..200 {
                        let x: [f64; 6] =
                            std::array::from_fn(|i| rnd() * if i == 4 { 3.0 } else { 0.5 });
                        let (_, mm, _, _) = m.motion().system(x, 2.0);
                        let s = Matrix4::from_fn(|i, j| mm[i][j] / if j == 0 { v } else { 1.0 });
                        let scale = s.abs().max();
                        assert!(
                            (s - s.transpose()).abs().max() <= 1e-15 * scale,
                            "{mode:?} {liquid:?} fill {fill}: {s}"
                        );
                        assert!(
                            s.cholesky().is_some(),
                            "{mode:?} {liquid:?} fill {fill}: {s}"
                        );
                    }
                }
            }
        }
    }
}
