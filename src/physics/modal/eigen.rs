//! Solution of the modal problem (docs/model.md section 4): the interior unknowns condensed out
//! (`S = K_ff - K_fi K_ii^-1 K_if`), `S phi = lambda M_f phi` through a Cholesky factor of `M_f` and
//! a dense symmetric eigen-decomposition, and each mode's participating mass under lateral
//! excitation.

use nalgebra::{DVector, SymmetricEigen};

use super::assembly::System;
use super::ModalError;

/// Circular frequencies [rad/s] (ascending) and mass fractions of the antisymmetric modes, for a
/// liquid segment of `area` whose surface unknowns lie at `surface_y`.
pub(super) fn modes(
    system: System,
    surface_y: &[f64],
    area: f64,
) -> Result<(Vec<f64>, Vec<f64>), ModalError> {
    // Static condensation S = K_ff - K_fi K_ii^-1 K_if, one column at a time.
    let System {
        k_interior: mut kii,
        k_surface: kff,
        k_coupling: kif,
        m_surface: mf,
        ..
    } = system;
    let n_int = kii.n;
    let n_surf = kff.nrows();
    kii.factor()?;
    let mut s_mat = kff;
    let mut col = vec![0.0; n_int];
    for c in 0..n_surf {
        col.iter_mut().for_each(|v| *v = 0.0);
        for &(r, v) in &kif[c] {
            col[r] += v;
        }
        kii.solve(&mut col);
        for (m, list) in kif.iter().enumerate() {
            let dot: f64 = list.iter().map(|&(r, v)| v * col[r]).sum();
            s_mat[(m, c)] -= dot;
        }
    }
    let s_mat = 0.5 * (&s_mat + s_mat.transpose());

    // Generalised eigenproblem S x = lambda M_f x via M_f = L L^T.
    let chol = mf.clone().cholesky().ok_or_else(|| {
        ModalError::new("free-surface mass matrix is not positive definite".to_string())
    })?;
    let lmat = chol.l();
    // C = L^-1 S L^-T.
    let y1 = lmat
        .solve_lower_triangular(&s_mat)
        .ok_or_else(|| ModalError::new("singular free-surface mass factor".to_string()))?;
    let c = lmat
        .solve_lower_triangular(&y1.transpose())
        .ok_or_else(|| ModalError::new("singular free-surface mass factor".to_string()))?;
    let c = 0.5 * (&c + c.transpose());
    let eig = SymmetricEigen::new(c);
    let mut order: Vec<usize> = (0..n_surf).collect();
    order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));

    let lt = lmat.transpose();
    let yv = DVector::from_column_slice(surface_y);
    let my = &mf * &yv;
    let mut omega = Vec::with_capacity(n_surf);
    let mut mass_fraction = Vec::with_capacity(n_surf);
    for &k in &order {
        let lam = eig.eigenvalues[k];
        if !lam.is_finite() || lam <= 0.0 {
            return Err(ModalError::new(format!(
                "non-positive sloshing eigenvalue omega^2/g = {lam:e}"
            )));
        }
        // phi = L^-T v, normalised so that int_0^l phi^2 dy = phi^T M_f phi = 1.
        let v = eig.eigenvectors.column(k).into_owned();
        let phi = lt
            .solve_upper_triangular(&v)
            .ok_or_else(|| ModalError::new("singular free-surface mass factor".to_string()))?;
        let cy = phi.dot(&my); // int_0^l phi y dy
                               // Full surface (odd phi): (int phi y)^2 / int phi^2 = (2 cy)^2 / 2.
        omega.push((lam * crate::G).sqrt());
        mass_fraction.push(2.0 * lam * cy * cy / area);
    }

    Ok((omega, mass_fraction))
}
