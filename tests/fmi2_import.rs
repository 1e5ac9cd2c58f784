//! Imports the packaged FMU with the `fmi` crate (an independent FMI 2.0 importer: it unzips the
//! archive, parses modelDescription.xml with its own schema and loads binaries/linux64/TankerSlosh.so
//! with libloading) and steps it.
//!
//! The FMU is packaged here by the `package_fmu` binary from the cdylib that this very `cargo test`
//! built (it sits next to the test executable), so the test never sees a stale FMU. Set
//! `TANKER_FMU=path/to/TankerSlosh.fmu` to import a given FMU instead (e.g. the release one from
//! scripts/build_fmu.sh).

use std::path::PathBuf;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common};
use fmi::fmi2::Fmi2Res;
use fmi::import;
use fmi::traits::{FmiImport, FmiStatus};
use tanker_slosh::{Inputs, Model, ModelConfig, Outputs};

fn fmu_path() -> PathBuf {
    if let Ok(p) = std::env::var("TANKER_FMU") {
        return PathBuf::from(p);
    }
    let exe = std::env::current_exe().unwrap();
    let deps = exe.parent().unwrap();
    let lib = deps.join("libtanker_slosh.so");
    assert!(
        lib.exists(),
        "{} missing: cargo builds the cdylib with the tests",
        lib.display()
    );
    let out = deps
        .join(format!("fmi2_import-{}", std::process::id()))
        .join("TankerSlosh.fmu");
    let st = std::process::Command::new(env!("CARGO_BIN_EXE_package_fmu"))
        .arg("--lib")
        .arg(&lib)
        .arg("--out")
        .arg(&out)
        .status()
        .unwrap();
    assert!(st.success(), "package_fmu failed");
    out
}

fn vr(imp: &Fmi2Import, name: &str) -> u32 {
    imp.model_description()
        .model_variable_by_name(name)
        .unwrap()
        .value_reference
}

#[test]
fn fmi_crate_imports_and_steps_the_packaged_fmu() {
    let path = fmu_path();
    let imp: Fmi2Import = import::from_path(&path).expect("the fmi crate imports the FMU");
    let md = imp.model_description();
    assert_eq!(md.fmi_version, "2.0");
    assert_eq!(md.model_name, "TankerSlosh");
    assert_eq!(md.guid, tanker_slosh::fmi2::guid());
    assert_eq!(
        md.co_simulation.as_ref().unwrap().model_identifier,
        "TankerSlosh"
    );
    assert!(md.model_exchange.is_none());
    assert_eq!(
        md.num_variables(),
        tanker_slosh::fmi2::variables::VARIABLES.len()
    );

    let (steer, ratio, fill) = (
        vr(&imp, "steer"),
        vr(&imp, "steering_ratio"),
        vr(&imp, "fill"),
    );
    let outs: Vec<u32> = Outputs::NAMES
        .iter()
        .filter(|n| **n != "wheel_lift")
        .map(|n| vr(&imp, n))
        .collect();

    let mut a = imp.instantiate_cs("a", false, true).expect("instantiate");
    assert_eq!(Common::get_version(&a), "2.0");
    assert!(matches!(
        a.setup_experiment(None, 0.0, None).unwrap(),
        Fmi2Res::OK
    ));
    a.set_real(&[steer, ratio, fill], &[0.08, 20.0, 0.75])
        .unwrap();
    Common::enter_initialization_mode(&mut a).unwrap();
    Common::exit_initialization_mode(&mut a).unwrap();

    // The core, driven the same way.
    let cfg = ModelConfig {
        steering_ratio: 20.0,
        ..ModelConfig::default()
    };
    let mut core = Model::with_inputs(
        cfg,
        Inputs {
            steer: 0.08,
            fill: 0.75,
            ..Inputs::default()
        },
    )
    .unwrap();

    let dt = 0.02;
    let mut t = 0.0;
    let mut got = vec![0.0; outs.len()];
    for k in 0..200 {
        assert!(
            matches!(a.do_step(t, dt, true).unwrap(), Fmi2Res::OK),
            "step {k}"
        );
        core.step(dt).unwrap();
        t += dt;
        a.get_real(&outs, &mut got).unwrap();
        let want: Vec<f64> = {
            let v = core.outputs().values();
            Outputs::NAMES
                .iter()
                .zip(v)
                .filter(|(n, _)| **n != "wheel_lift")
                .map(|(_, x)| x)
                .collect()
        };
        for (g, w) in got.iter().zip(want.iter()) {
            assert_eq!(g.to_bits(), w.to_bits(), "t = {t}");
        }
    }
    let roll = got[0];
    assert!(roll.abs() > 1e-3, "the truck rolls in the turn: {roll}");

    // Serialize in one instance, continue bit-for-bit in another.
    let s = a.get_fmu_state().unwrap();
    let bytes = a.serialize_fmu_state(&s).unwrap();
    let mut b = imp.instantiate_cs("b", false, true).expect("instantiate b");
    b.setup_experiment(None, 0.0, None).unwrap();
    Common::enter_initialization_mode(&mut b).unwrap();
    Common::exit_initialization_mode(&mut b).unwrap();
    let sb = b.deserialize_fmu_state(&bytes).unwrap();
    assert!(b.set_fmu_state(&sb).ok().is_ok());
    let (mut ya, mut yb) = (vec![0.0; outs.len()], vec![0.0; outs.len()]);
    for _ in 0..50 {
        a.do_step(t, dt, true).unwrap();
        b.do_step(t, dt, true).unwrap();
        t += dt;
        a.get_real(&outs, &mut ya).unwrap();
        b.get_real(&outs, &mut yb).unwrap();
        assert_eq!(
            ya.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
            yb.iter().map(|x| x.to_bits()).collect::<Vec<_>>()
        );
    }
    // A bad step is an error, not a crash.
    assert!(a.do_step(t, -1.0, true).is_err());
    assert!(Common::reset(&mut a).is_ok());
    Common::terminate(&mut b).unwrap();
    drop((a, b, imp));
    if std::env::var("TANKER_FMU").is_err() {
        let _ = std::fs::remove_dir_all(path.parent().unwrap());
    }
}
