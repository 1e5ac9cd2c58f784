//! The `modal` pendulum source end to end: agreement with eq (39) inside its box, the fill table the
//! dynamic model interpolates, the model and the CLI.

use tanker_slosh::pendulum::{inside_fit_box, modal_ratios, paper_fit, ModalTable};
use tanker_slosh::tank::volume_fraction;
use tanker_slosh::{
    Inputs, LiquidModel, Mode, Model, ModelConfig, PendulumParams, PendulumSource, TankPreset,
};

#[test]
fn modal_bp_agrees_with_eq39_inside_its_box() {
    let mut worst: f64 = 0.0;
    for tank in TankPreset::ALL {
        let sec = tank.section();
        for i in 0..=10 {
            let d = 0.4 + 0.05 * i as f64;
            assert!(inside_fit_box(d, sec.aspect_ratio()));
            let (bp_modal, _) = modal_ratios(&sec, d).unwrap();
            let (bp_paper, _) = paper_fit(d, sec.aspect_ratio());
            worst = worst.max((bp_modal - bp_paper).abs());
        }
    }
    eprintln!("largest |b_p/b modal - eq 39| inside the box: {worst:.4}");
    assert!(worst < 0.03, "{worst}");
}

#[test]
fn fill_table_interpolates_the_direct_solve() {
    let mut worst: (f64, f64) = (0.0, 0.0);
    for tank in [TankPreset::T1, TankPreset::T5] {
        let sec = tank.section();
        let table = ModalTable::new(sec);
        // Points between the grid nodes, up to 0.985 (the grid ends at 0.99).
        for k in (0..98).step_by(3) {
            let d = 0.01 + 0.01 * (k as f64 + 0.5);
            let (bt, mt) = table.ratios(d).unwrap();
            let (bd, md) = modal_ratios(&sec, d).unwrap();
            worst.0 = worst.0.max((bt - bd).abs());
            worst.1 = worst.1.max((mt - md).abs());
        }
    }
    eprintln!(
        "table interpolation error: b_p/b {:.2e}, m_p/m {:.2e}",
        worst.0, worst.1
    );
    assert!(worst.0 < 1e-6 && worst.1 < 1e-6, "{worst:?}");
}

#[test]
fn model_runs_with_the_modal_source() {
    let cfg = ModelConfig {
        mode: Mode::Tank,
        pendulum_source: PendulumSource::Modal,
        slosh_damping_ratio: 0.2,
        ..ModelConfig::default()
    };
    let mut m = Model::with_inputs(
        cfg,
        Inputs {
            a_y: 1.0,
            fill: 0.6,
            ..Inputs::default()
        },
    )
    .unwrap();
    let direct = PendulumParams::new(
        cfg.tank,
        5.3,
        1000.0,
        0.6,
        PendulumSource::Modal,
        LiquidModel::Sloshing,
    )
    .unwrap();
    let p = *m.pendulum();
    assert!((p.omega - direct.omega).abs() < 1e-5 * direct.omega);
    assert!((p.pendulum_mass - direct.pendulum_mass).abs() < 1e-4 * direct.mass);
    for _ in 0..100 {
        m.step(0.5).unwrap();
    }
    let out = m.outputs();
    assert!((out.pendulum_angle.tan() + p.a_p / (tanker_slosh::G * p.b_p)).abs() < 1e-6);
    // The fill may change between steps: the table is reused, no new solves.
    m.set_inputs(Inputs {
        a_y: 1.0,
        fill: volume_fraction(0.3),
        ..Inputs::default()
    })
    .unwrap();
    m.step(0.1).unwrap();
    assert!(m.pendulum().has_slosh());
}

#[test]
fn cli_pendulum_modal_json() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_tanker"))
        .args([
            "pendulum", "--tank", "T1", "--fill", "0.5", "--source", "modal", "--json",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for key in [
        "a",
        "b",
        "mass",
        "pendulum_mass",
        "fixed_mass",
        "a_p",
        "b_p",
        "h_f",
        "frequency_hz",
        "source",
        "mesh",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert_eq!(v["source"], "modal");
    assert!(v["mesh"]["nodes"].as_u64().unwrap() > 0);
    // Half-full circle: omega^2 R / g = 1.3557, so f = sqrt(1.3557 g / R) / (2 pi).
    let r = v["a"].as_f64().unwrap();
    let f = (1.3557 * tanker_slosh::G / r).sqrt() / (2.0 * std::f64::consts::PI);
    assert!((v["frequency_hz"].as_f64().unwrap() - f).abs() < 1e-4 * f);
}

#[test]
fn cli_simulate_with_the_modal_source() {
    let run = |args: &[&str]| {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_tanker"))
            .args(args)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        String::from_utf8(out.stdout).unwrap()
    };
    let csv = run(&[
        "simulate",
        "--source",
        "modal",
        "--tank",
        "T5",
        "--fill",
        "0.5",
        "--duration",
        "1",
    ]);
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = header.iter().position(|h| *h == "slosh_frequency").unwrap();
    let f_sim: f64 = csv
        .lines()
        .last()
        .unwrap()
        .split(',')
        .nth(col)
        .unwrap()
        .parse()
        .unwrap();
    let v: serde_json::Value = serde_json::from_str(&run(&[
        "pendulum", "--source", "modal", "--tank", "T5", "--fill", "0.5", "--json",
    ]))
    .unwrap();
    let f_direct = v["frequency_hz"].as_f64().unwrap();
    // The simulation interpolates the modal fill table (error below 1e-7 in b_p/b).
    assert!(
        (f_sim - f_direct).abs() < 1e-6 * f_direct,
        "{f_sim} vs {f_direct}"
    );
    let paper = run(&[
        "simulate",
        "--tank",
        "T5",
        "--fill",
        "0.5",
        "--duration",
        "1",
    ]);
    let f_paper: f64 = paper
        .lines()
        .last()
        .unwrap()
        .split(',')
        .nth(col)
        .unwrap()
        .parse()
        .unwrap();
    assert!(f_paper != f_sim, "the source must matter");
}
