//! Tests of the linear sloshing modal solver (`src/modal.rs`, docs/model.md section 4 `modal`).
//!
//! Run the printing tests with `cargo test --test modal -- --nocapture`; the mesh-accuracy sweep
//! is `#[ignore]`d (about 8 s) and run by scripts/test.sh with `--release -- --ignored`.

use approx::assert_relative_eq;
use std::f64::consts::PI;
use tanker_slosh::modal::*;
use tanker_slosh::G;

fn mesh(n_surface: usize, n_depth: usize, order: u8, grading: f64) -> ModalOptions {
    ModalOptions {
        n_surface,
        n_depth,
        order,
        grading,
    }
}

/// `omega_1^2 R / g` of a circle of radius `r` at fill-height fraction `d`.
fn kappa(r: f64, d: f64, o: &ModalOptions) -> f64 {
    let m = ellipse_modes(r, r, d, o).unwrap();
    m.omega[0].powi(2) * r / G
}

/// Limit of `omega_1^2 R / g` for the half-full circle: Richardson extrapolation (ratio 16) of the
/// P2, grading-2 meshes 32 x 16 (1.3557273018) and 64 x 32 (1.3557269696). Independent
/// cross-checks: Rayleigh-Ritz with the polynomial basis y^(2i+1) z^k, i, k < 6 (an upper
/// bound), gives 1.3557271009; McIver (1989) and Budiansky (1960) give 1.3557.
const HALF_FULL_KAPPA: f64 = 1.355_726_947_5;

/// Analytic rectangle mode n (1-based): (omega_n^2, m_n / m).
fn rectangle_exact(w: f64, h: f64, n: usize) -> (f64, f64) {
    let j = (2 * n - 1) as f64;
    let k = j * PI / w;
    (
        k * G * (k * h).tanh(),
        8.0 * (k * h).tanh() / (j.powi(3) * PI.powi(3) * h / w),
    )
}

#[test]
fn rectangle_matches_analytic_frequencies_and_masses() {
    // Refined P2 mesh, uniform spacing (the rectangle solution is smooth).
    let o = mesh(32, 16, 2, 1.0);
    let w = 2.0;
    for &h in &[0.5, 1.5] {
        let m = rectangle_modes(w, h, &o).unwrap();
        assert_relative_eq!(m.area, w * h, max_relative = 1e-15);
        assert_relative_eq!(m.surface_half_width, 0.5 * w, max_relative = 1e-15);
        for n in 1..=2 {
            let (w2, mf) = rectangle_exact(w, h, n);
            let e_w = m.omega[n - 1].powi(2) / w2 - 1.0;
            let e_m = m.mass_fraction[n - 1] / mf - 1.0;
            eprintln!("rectangle w={w} h={h} mode {n}: omega^2 rel err {e_w:.2e}, m_n/m rel err {e_m:.2e}");
            // Measured: mode 1 4.0e-8 (h 0.5) and 6.3e-7 (h 1.5); mode 2 3.2e-6 and 2.7e-5.
            assert_relative_eq!(m.omega[n - 1].powi(2), w2, max_relative = 1e-4);
            // Measured mass-fraction errors equal the frequency errors to two digits.
            let tol = if n == 1 { 1e-5 } else { 1e-4 };
            assert_relative_eq!(m.mass_fraction[n - 1], mf, max_relative = tol);
        }
    }
}

#[test]
fn rectangle_default_mesh_first_mode() {
    let m = rectangle_modes(2.0, 0.5, &ModalOptions::default()).unwrap();
    let (w2, mf) = rectangle_exact(2.0, 0.5, 1);
    // Measured 2.0e-6 and 2.7e-6.
    assert_relative_eq!(m.omega[0].powi(2), w2, max_relative = 1e-5);
    assert_relative_eq!(m.mass_fraction[0], mf, max_relative = 1e-5);
}

#[test]
fn half_full_circle_matches_mciver() {
    for o in [ModalOptions::default(), mesh(32, 16, 2, 2.0)] {
        let k = kappa(0.874, 0.5, &o);
        eprintln!(
            "half-full circle {}x{}: omega^2 R/g = {k:.8}",
            o.n_surface, o.n_depth
        );
        assert!((k - 1.3557).abs() < 1e-3, "omega^2 R/g = {k}");
        // The default-mesh error claimed in the module documentation (measured 4.1e-6).
        assert_relative_eq!(k, HALF_FULL_KAPPA, max_relative = 1e-5);
    }
}

/// Rayleigh-Ritz value of `omega_1^2 R / g` at fill-height fraction 0.05 (h = 0.1 R) with the
/// polynomial basis y^(2i+1) z^k, i, k < 5 and < 6 (both 1.0209190159, an upper bound).
const LOW_FILL_KAPPA: f64 = 1.020_919_015_9;

#[test]
fn circle_low_fill_tends_to_simple_pendulum() {
    let o = ModalOptions::default();
    // At 5 % fill height the first frequency is NOT within 1e-2 of the pendulum limit: it is
    // 1.0209, independently confirmed by Rayleigh-Ritz, because omega^2 R / g - 1 ~ h / (5 R).
    let k5 = kappa(1.0, 0.05, &o);
    eprintln!("5% fill height: omega^2 R/g = {k5:.9}");
    assert_relative_eq!(k5, LOW_FILL_KAPPA, max_relative = 1e-6);
    // The limit itself: omega^2 R / g -> 1 linearly in h / R, with slope 1/5.
    let mut prev = k5;
    for &d in &[0.025, 0.01, 0.002] {
        let k = kappa(1.0, d, &o);
        let slope = (k - 1.0) / (2.0 * d);
        eprintln!("fill height {d}: omega^2 R/g = {k:.9}, (k - 1)/(h/R) = {slope:.5}");
        assert!(
            k > 1.0 && k < prev,
            "not decreasing toward 1: {k} after {prev}"
        );
        assert!((slope - 0.2).abs() < 0.006, "slope {slope}");
        prev = k;
    }
    assert!((kappa(1.0, 0.01, &o) - 1.0).abs() < 1e-2);
    assert!((kappa(1.0, 0.002, &o) - 1.0).abs() < 1e-3);
    // Almost all of a thin layer sloshes.
    let m = ellipse_modes(1.0, 1.0, 0.002, &o).unwrap();
    assert!(m.mass_fraction[0] > 0.99 && m.mass_fraction[0] < 1.0);
}

#[test]
fn sum_rule_holds_for_the_discrete_modes() {
    // sum_n (m_n/m) g / omega_n^2 = (2 l^3 / 3) / area. Exact for the discrete problem: y is in
    // the surface finite-element space and the M_f-orthonormal eigenvectors are complete, so
    // only round-off remains (measured <= 2e-15); 1e-11 leaves room for ill-conditioned M_f.
    let cases: Vec<(SloshModes, &str)> = vec![
        (
            ellipse_modes(1.0, 1.0, 0.5, &ModalOptions::default()).unwrap(),
            "circle 0.5",
        ),
        (
            ellipse_modes(1.2361, 0.618, 0.05, &ModalOptions::default()).unwrap(),
            "a/b 2 0.05",
        ),
        (
            ellipse_modes(1.0705, 0.7137, 0.93, &mesh(10, 7, 1, 1.3)).unwrap(),
            "a/b 1.5 0.93 P1",
        ),
        (
            rectangle_modes(2.0, 0.5, &mesh(12, 5, 2, 1.0)).unwrap(),
            "rectangle",
        ),
    ];
    for (m, name) in &cases {
        let sum: f64 = m
            .omega
            .iter()
            .zip(&m.mass_fraction)
            .map(|(w, f)| f * G / (w * w))
            .sum();
        let l = m.surface_half_width;
        let exact = 2.0 * l.powi(3) / 3.0 / m.area;
        eprintln!(
            "sum rule {name}: {sum:.15} vs {exact:.15} ({} modes)",
            m.omega.len()
        );
        assert_relative_eq!(sum, exact, max_relative = 1e-11);
        assert_eq!(m.omega.len(), m.mesh.surface_nodes);
        assert!(m.omega.windows(2).all(|p| p[0] <= p[1]), "not ascending");
        assert!(m.mass_fraction.iter().all(|&f| f >= 0.0));
    }
}

#[test]
fn half_full_circle_mesh_convergence() {
    // P1, uniform: expected O(h^2) -> error ratio about 4 per halving.
    // P2, grading 2: expected O(h^4) -> ratio about 16 per halving.
    for &(order, grading, min_ratio, start) in &[(1u8, 1.0, 3.0, 8usize), (2, 2.0, 12.0, 4)] {
        let mut errs = Vec::new();
        for r in 0..4 {
            let ns = start << r;
            let k = kappa(1.0, 0.5, &mesh(ns, ns / 2, order, grading));
            errs.push((ns, (k - HALF_FULL_KAPPA) / HALF_FULL_KAPPA));
        }
        for w in errs.windows(2) {
            let ratio = w[0].1 / w[1].1;
            eprintln!(
                "P{order} grading {grading}: {}x{} err {:.3e} -> {}x{} err {:.3e}, ratio {ratio:.2}",
                w[0].0,
                w[0].0 / 2,
                w[0].1,
                w[1].0,
                w[1].0 / 2,
                w[1].1
            );
            assert!(w[1].1 > 0.0, "conforming FE should approach from above");
            assert!(ratio > min_ratio, "ratio {ratio} <= {min_ratio}");
        }
    }
}

#[test]
fn frequencies_scale_with_size_and_ellipse_reduces_to_circle_shape() {
    let o = ModalOptions::default();
    // Geometric similarity: omega^2 scales as 1 / length, mass fractions are invariant.
    let m1 = ellipse_modes(1.0705, 0.7137, 0.7, &o).unwrap();
    let m2 = ellipse_modes(2.0 * 1.0705, 2.0 * 0.7137, 0.7, &o).unwrap();
    assert_relative_eq!(
        m1.omega[0].powi(2),
        2.0 * m2.omega[0].powi(2),
        max_relative = 1e-12
    );
    assert_relative_eq!(
        m1.mass_fraction[0],
        m2.mass_fraction[0],
        max_relative = 1e-12
    );
    assert_relative_eq!(m2.area, 4.0 * m1.area, max_relative = 1e-12);
    // Exact segment geometry.
    let alpha = (1.0f64 - 1.4).acos();
    assert_relative_eq!(
        m1.surface_half_width,
        1.0705 * alpha.sin(),
        max_relative = 1e-14
    );
    assert_relative_eq!(
        m1.area,
        1.0705 * 0.7137 * (alpha - alpha.sin() * alpha.cos()),
        max_relative = 1e-14
    );
    // A wider tank at the same fill height sloshes more slowly.
    let wide = ellipse_modes(1.4274, 0.7137, 0.7, &o).unwrap();
    assert!(wide.omega[0] < m1.omega[0]);
    // Mesh info of the default mesh: P2 16 x 8, fan column at the corner.
    assert_eq!(m1.mesh.order, 2);
    assert_eq!(m1.mesh.surface_nodes, 32);
    assert_eq!(m1.mesh.elements, 2 * 15 * 8 + 8);
    assert_eq!(m1.mesh.nodes, 33 * 17 - 16 - 8);
}

/// Sum rule of the discrete modes (see `sum_rule_holds_for_the_discrete_modes`):
/// sum_n (m_n/m) g / omega_n^2 = (2 l^3 / 3) / area.
fn sum_rule_error(m: &SloshModes) -> f64 {
    let sum: f64 = m
        .omega
        .iter()
        .zip(&m.mass_fraction)
        .map(|(w, f)| f * G / (w * w))
        .sum();
    let exact = 2.0 * m.surface_half_width.powi(3) / 3.0 / m.area;
    (sum - exact).abs() / exact
}

/// The coarsest meshes (one or two cells) solve, and even their few modes satisfy the discrete sum
/// rule to round-off (it is exact for any mesh: y lies in the surface element space).
#[test]
fn coarsest_meshes_solve() {
    for o in [mesh(1, 1, 1, 1.0), mesh(1, 1, 2, 1.0), mesh(2, 1, 1, 4.0)] {
        let m = ellipse_modes(1.0, 1.0, 0.5, &o).unwrap();
        assert!(m.omega.iter().all(|w| w.is_finite() && *w > 0.0));
        assert!(
            sum_rule_error(&m) <= 1e-11,
            "{o:?}: ellipse sum rule {:e}",
            sum_rule_error(&m)
        );
        let r = rectangle_modes(1.0, 1.0, &o).unwrap();
        assert!(r.omega.iter().all(|w| w.is_finite() && *w > 0.0));
        assert!(
            sum_rule_error(&r) <= 1e-11,
            "{o:?}: rectangle sum rule {:e}",
            sum_rule_error(&r)
        );
    }
}

#[test]
fn invalid_inputs_give_errors_not_panics() {
    let o = ModalOptions::default();
    let bad_ellipse: &[(f64, f64, f64, &str)] = &[
        (1.0, 1.0, 1.2, "height_fraction = 1.2 is outside (0, 1)"),
        (1.0, 1.0, 0.0, "height_fraction = 0 is outside (0, 1)"),
        (1.0, 1.0, 1.0, "height_fraction = 1 is outside (0, 1)"),
        (1.0, 1.0, -0.3, "height_fraction = -0.3"),
        (1.0, 1.0, f64::NAN, "height_fraction = NaN"),
        (0.0, 1.0, 0.5, "a = 0 must be finite and > 0"),
        (-1.0, 1.0, 0.5, "a = -1"),
        (1.0, f64::INFINITY, 0.5, "b = inf"),
        (1.0, f64::NAN, 0.5, "b = NaN"),
        (1.0, 1.0, 1e-20, "too close to 0 or 1"),
    ];
    for &(a, b, d, msg) in bad_ellipse {
        let e = ellipse_modes(a, b, d, &o).unwrap_err();
        assert!(
            e.message.contains(msg),
            "{:?} does not contain {msg:?}",
            e.message
        );
        assert_eq!(e.to_string(), e.message);
    }
    for &(w, h, msg) in &[
        (0.0, 1.0, "width = 0"),
        (1.0, -2.0, "depth = -2"),
        (f64::NAN, 1.0, "width = NaN"),
    ] {
        let e = rectangle_modes(w, h, &o).unwrap_err();
        assert!(
            e.message.contains(msg),
            "{:?} does not contain {msg:?}",
            e.message
        );
    }
    let bad_opts = [
        (mesh(0, 8, 2, 2.0), "n_surface = 0"),
        (mesh(8, 0, 2, 2.0), "n_depth = 0"),
        (mesh(8, 4, 3, 2.0), "order = 3 must be 1 or 2"),
        (mesh(8, 4, 2, 0.5), "grading = 0.5 is outside [1, 4]"),
        (mesh(8, 4, 2, f64::NAN), "grading = NaN"),
        (mesh(100_000, 100_000, 2, 1.0), "too large"),
    ];
    for (opts, msg) in &bad_opts {
        let e = ellipse_modes(1.0, 1.0, 0.5, opts).unwrap_err();
        assert!(
            e.message.contains(msg),
            "{:?} does not contain {msg:?}",
            e.message
        );
        let e = rectangle_modes(1.0, 1.0, opts).unwrap_err();
        assert!(
            e.message.contains(msg),
            "{:?} does not contain {msg:?}",
            e.message
        );
    }
    // Extreme but valid inputs must not panic either (result or error both acceptable).
    for &(a, b, d) in &[
        (1e-6, 1e6, 0.5),
        (1e6, 1e-6, 0.5),
        (1.0, 1.0, 1.0 - 1e-15),
        (1.0, 1.0, 1e-15),
    ] {
        if let Ok(m) = ellipse_modes(a, b, d, &o) {
            assert!(m.omega.iter().all(|w| w.is_finite() && *w > 0.0));
        }
    }
}

/// The accuracy of the default mesh that `src/physics/modal.rs` quotes ("Default mesh, accuracy and
/// cost"), against the finest mesh of the sweep (P2 64 x 32, grading 2), asserted to the quoted two
/// digits: relative error of omega_1^2 at most 2.0e-4 for a/b = 1 and 2 at fill heights 0.02-0.95
/// (7.5e-4 at 0.98), of the first-mode mass fraction at most 7.6e-5 (1.8e-4 at 0.98), and 4.1e-6
/// for omega_1^2 of the half-full circle. Ignored in the default run (16 fine solves, about 8 s on
/// 2 cores); scripts/test.sh runs it:
/// `cargo test --release --test modal -- --ignored sweep_default_mesh_accuracy`.
/// (The solve time the docs quote is measured by the criterion bench `modal/ellipse_default_mesh`
/// in benches/studies.rs, scripts/bench.sh.)
#[test]
#[ignore]
fn sweep_default_mesh_accuracy() {
    let fills = [0.02, 0.05, 0.2, 0.5, 0.8, 0.9, 0.95, 0.98];
    let fine = mesh(64, 32, 2, 2.0);
    let sweep = |(a, b): (f64, f64)| {
        let mut worst = [0.0f64; 4];
        for &d in &fills {
            let r = ellipse_modes(a, b, d, &fine).unwrap();
            let m = ellipse_modes(a, b, d, &ModalOptions::default()).unwrap();
            let e_w = ((m.omega[0] / r.omega[0]).powi(2) - 1.0).abs();
            let e_m = (m.mass_fraction[0] / r.mass_fraction[0] - 1.0).abs();
            eprintln!(
                "a/b = {:.2}, D_h {d}: omega^2 {e_w:.2e}, m_1/m {e_m:.2e}",
                a / b
            );
            let j = if d > 0.96 { 2 } else { 0 };
            worst[j] = worst[j].max(e_w);
            worst[j + 1] = worst[j + 1].max(e_m);
            if a == b && d == 0.5 {
                assert!(
                    e_w < 4.15e-6,
                    "half-full circle omega^2 error {e_w:.3e} (docs: 4.1e-6)"
                );
            }
        }
        worst
    };
    let worst: Vec<[f64; 4]> = std::thread::scope(|s| {
        let h: Vec<_> = [(1.0, 1.0), (1.2361, 0.618)]
            .into_iter()
            .map(|ab| s.spawn(move || sweep(ab)))
            .collect();
        h.into_iter().map(|h| h.join().unwrap()).collect()
    });
    let w = |k: usize| worst.iter().map(|x| x[k]).fold(0.0, f64::max);
    eprintln!(
        "largest: omega^2 {:.2e} (0.98: {:.2e}), m_1/m {:.2e} (0.98: {:.2e})",
        w(0),
        w(2),
        w(1),
        w(3)
    );
    assert!(
        w(0) < 2.05e-4,
        "omega^2 error {:.3e} over 0.02-0.95 (docs: 2.0e-4)",
        w(0)
    );
    assert!(
        w(2) < 7.55e-4,
        "omega^2 error {:.3e} at 0.98 (docs: 7.5e-4)",
        w(2)
    );
    assert!(
        w(1) < 7.65e-5,
        "m_1/m error {:.3e} over 0.02-0.95 (docs: 7.6e-5)",
        w(1)
    );
    assert!(
        w(3) < 1.85e-4,
        "m_1/m error {:.3e} at 0.98 (docs: 1.8e-4)",
        w(3)
    );
}
