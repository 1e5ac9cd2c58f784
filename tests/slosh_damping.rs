//! Slosh damping (issue 19): the free slosh of the tank mode decays as the damped linear
//! oscillator the damping ratio describes (docs/model.md section 5, "Damping":
//! c_theta = 2 zeta omega m_p a_p^2).
//!
//! Independent fact: a linear oscillator theta'' + 2 zeta omega theta' + omega^2 theta = 0 has
//! successive maxima in the ratio exp(delta) with the logarithmic decrement
//! delta = 2 pi zeta / sqrt(1 - zeta^2), and a damped period 2 pi / (omega sqrt(1 - zeta^2)). At a
//! release angle of 1e-3 rad the trammel pendulum's nonlinearity changes both by about 1e-7.

use tanker_slosh::vehicle::ModelState;
use tanker_slosh::{Inputs, Mode, Model, ModelConfig, PendulumSource, SolverSettings, TankPreset};

/// Maxima (time, value) of the free slosh released at theta0, by parabolic interpolation of the
/// samples around each sampled maximum.
fn maxima(
    tank: TankPreset,
    source: PendulumSource,
    zeta: f64,
    theta0: f64,
    n: usize,
) -> (Vec<(f64, f64)>, f64) {
    let cfg = ModelConfig {
        mode: Mode::Tank,
        tank: tank.section(),
        pendulum_source: source,
        slosh_damping_ratio: zeta,
        solver: SolverSettings {
            tolerance: 1e-12,
            ..SolverSettings::default()
        },
        ..ModelConfig::default()
    };
    let mut m = Model::with_inputs(
        cfg,
        Inputs {
            fill: 0.5,
            ..Inputs::default()
        },
    )
    .unwrap();
    let omega = m.pendulum().omega;
    m.set_state(&ModelState {
        time: 0.0,
        x: [0.0, 0.0, 0.0, 0.0, theta0, 0.0],
        h_next: 0.0,
        inputs: m.inputs(),
    })
    .unwrap();
    let period = 2.0 * std::f64::consts::PI / omega;
    let dt = period / 400.0;
    let mut s = vec![(0.0, theta0)];
    let mut peaks = Vec::new();
    while peaks.len() < n {
        m.step(dt).unwrap();
        s.push((m.time(), m.outputs().pendulum_angle));
        let k = s.len() - 2;
        if k >= 1 && s[k].1 > s[k - 1].1 && s[k].1 >= s[k + 1].1 {
            let (y0, y1, y2) = (s[k - 1].1, s[k].1, s[k + 1].1);
            let u = 0.5 * (y0 - y2) / (y0 - 2.0 * y1 + y2);
            peaks.push((s[k].0 + u * dt, y1 - 0.25 * (y0 - y2) * u));
        }
        assert!(m.time() < 100.0 * period, "no maxima");
    }
    (peaks, omega)
}

/// The logarithmic decrement of the free slosh in tank mode equals 2 pi zeta / sqrt(1 - zeta^2)
/// (to 1e-6 relative) and the damped period 2 pi / (omega sqrt(1 - zeta^2)) (to 1e-6), for zeta
/// 0.02, 0.1, 0.3 and 0.6, tanks T1, T3 and T5 at height fill 0.5, both pendulum sources.
#[test]
fn logarithmic_decrement_equals_damping_ratio() {
    let mut worst = (0.0f64, 0.0f64);
    for source in [PendulumSource::Paper, PendulumSource::Modal] {
        for tank in [TankPreset::T1, TankPreset::T3, TankPreset::T5] {
            for zeta in [0.02, 0.1, 0.3, 0.6] {
                let n = if zeta > 0.4 { 3 } else { 4 };
                let (p, omega) = maxima(tank, source, zeta, 1e-3, n);
                let want = 2.0 * std::f64::consts::PI * zeta / (1.0 - zeta * zeta).sqrt();
                let got = (p[0].1 / p[n - 1].1).ln() / (n - 1) as f64;
                assert!(
                    (got - want).abs() <= 1e-6 * want,
                    "{source:?} {tank:?} zeta {zeta}: decrement {got} vs 2 pi zeta / sqrt(1 - zeta^2) = {want}"
                );
                worst.0 = worst.0.max((got - want).abs() / want);
                let td = (p[n - 1].0 - p[0].0) / (n - 1) as f64;
                let want_td = 2.0 * std::f64::consts::PI / (omega * (1.0 - zeta * zeta).sqrt());
                worst.1 = worst.1.max((td - want_td).abs() / want_td);
                assert!(
                    (td - want_td).abs() <= 1e-6 * want_td,
                    "{source:?} {tank:?} zeta {zeta}: period {td} vs {want_td}"
                );
            }
        }
    }
    eprintln!(
        "largest relative error: decrement {:.1e}, damped period {:.1e}",
        worst.0, worst.1
    );
}

/// Without damping (the paper's zeta = 0) successive maxima keep their height (decrement below
/// 1e-6 per cycle over 10 cycles).
#[test]
fn undamped_slosh_does_not_decay() {
    let (p, _) = maxima(TankPreset::T3, PendulumSource::Paper, 0.0, 1e-3, 11);
    let d = (p[0].1 / p[10].1).ln() / 10.0;
    assert!(d.abs() < 1e-6, "decrement {d}");
}
