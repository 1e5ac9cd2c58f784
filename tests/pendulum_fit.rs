//! The paper's eq (39) fit pinned at typed values (issue 19).
//!
//! Independent fact: the values below were computed by hand (outside this crate) from the
//! polynomial coefficients as the specification prints them (docs/model.md section 4, with the
//! repaired digits 0.7844 and 0.08043), and typed here as literals:
//!
//! b_p/b = 1.07 + 0.6999 D - 0.1407 z - 0.9291 D^2 - 1.17 z D + 0.05495 z^2 - 0.03353 D^3
//!         + 0.5404 z D^2 + 0.151 z^2 D
//! m_p/m = 0.7844 - 1.729 D + 0.3351 z + 1.156 D^2 + 0.7256 z D - 0.1254 z^2 - 0.3219 D^3
//!         - 0.9152 z D^2 + 0.08043 z^2 D
//!
//! For the half-full tank (D = 0.5, volume fraction 0.5) the level centroid is closed form,
//! h_cg0 = b (1 - 4 / (3 pi)), so the fixed mass's height from the moment balance (eq 36) is
//! h_f / b = (1 - 4/(3 pi) - (m_p/m)(1 - b_p/b)) / (1 - m_p/m), also typed.

use tanker_slosh::pendulum::paper_fit;
use tanker_slosh::{LiquidModel, PendulumParams, PendulumSource, TankPreset, G};

/// (D, a/b, b_p/b, m_p/m), by hand from the printed coefficients.
const POINTS: [(f64, f64, f64, f64); 6] = [
    (0.4, 1.0, 0.792272080000, 0.642838400000),
    (0.5, 1.5, 0.591096250000, 0.680646250000),
    (0.6, 2.0, 0.434109520000, 0.667037600000),
    (0.9, 1.25, 0.276128755000, 0.155697087500),
    (0.75, 1.75, 0.323379531250, 0.440673593750),
    (0.9, 2.0, 0.174343630000, 0.211598900000),
];

/// Eq (39) at six (D, a/b) points of its fitted box, corners and inside, equals the typed values
/// to 1e-12 (both b_p/b and m_p/m).
#[test]
fn eq39_at_typed_points() {
    for (d, z, bp, mp) in POINTS {
        let (got_bp, got_mp) = paper_fit(d, z);
        assert!(
            (got_bp - bp).abs() <= 1e-12,
            "b_p/b at D {d}, a/b {z}: {got_bp} vs {bp}"
        );
        assert!(
            (got_mp - mp).abs() <= 1e-12,
            "m_p/m at D {d}, a/b {z}: {got_mp} vs {mp}"
        );
    }
}

/// The `paper` source for T3 (a/b = 1.5) half full: m_p/m = 0.68064625, b_p/b = 0.59109625,
/// a_p = 1.5 b_p (eq 23), omega^2 = g b_p / a_p^2 (eq 30) and h_f / b = 0.930842410253 (eq 36 with
/// the closed-form centroid of the half-full ellipse).
#[test]
fn paper_source_half_full_t3() {
    let sec = TankPreset::T3.section();
    let p = PendulumParams::new(
        sec,
        5.3,
        1000.0,
        0.5,
        PendulumSource::Paper,
        LiquidModel::Sloshing,
    )
    .unwrap();
    assert!((p.level.height_fraction - 0.5).abs() < 1e-12);
    assert!(
        (p.pendulum_mass / p.mass - 0.68064625).abs() <= 1e-12,
        "m_p/m {}",
        p.pendulum_mass / p.mass
    );
    assert!(
        (p.b_p / sec.b - 0.59109625).abs() <= 1e-12,
        "b_p/b {}",
        p.b_p / sec.b
    );
    assert!((p.a_p / p.b_p - 1.5).abs() <= 1e-12);
    assert!(
        (p.h_f / sec.b - 0.930842410253).abs() <= 1e-11,
        "h_f/b {}",
        p.h_f / sec.b
    );
    let omega = (G * 0.59109625 * sec.b).sqrt() / (1.5 * 0.59109625 * sec.b);
    assert!(
        (p.omega - omega).abs() <= 1e-12 * omega,
        "omega {} vs {omega}",
        p.omega
    );
    // T3's b from docs/model.md section 2: equal area A = 2.4 m^2, b = sqrt(A / (pi a/b)).
    assert!(
        (sec.b - (2.4 / (std::f64::consts::PI * 1.5)).sqrt()).abs() < 1e-12,
        "b {}",
        sec.b
    );
}
