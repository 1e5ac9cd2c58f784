//! Packages `TankerSlosh.fmu` (FMI 2.0 Co-Simulation) and, with `--fmi3-out`, `TankerSlosh3.fmu`
//! (FMI 3.0 Co-Simulation) from the built shared library (one library exports both `fmi2*` and
//! `fmi3*`), with `modelDescription.xml` and `documentation/index.html` generated from the one
//! variable table.
//!
//! ```text
//! package_fmu --lib target/release/libtanker_slosh.so --out target/fmu/TankerSlosh.fmu \
//!             [--fmi3-out target/fmu/TankerSlosh3.fmu]
//! package_fmu --write-model-description [--root DIR]   # rewrites DIR/modelDescription/modelDescription.xml
//! ```

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use tanker_slosh::fmi2::{doc, model_description, MODEL_IDENTIFIER};
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, ZipWriter};

const USAGE: &str = "usage: package_fmu --lib PATH/libtanker_slosh.so --out PATH/TankerSlosh.fmu [--fmi3-out PATH/TankerSlosh3.fmu]\n       \
                     package_fmu --write-model-description [--root DIR]";

fn package(lib: &PathBuf, out: &PathBuf) -> Result<(), String> {
    let so = std::fs::read(lib).map_err(|e| format!("cannot read {}: {e}", lib.display()))?;
    if let Some(dir) = out.parent() {
        std::fs::create_dir_all(dir)
            .map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    }
    let file =
        std::fs::File::create(out).map_err(|e| format!("cannot write {}: {e}", out.display()))?;
    let mut zip = ZipWriter::new(file);
    let opts = SimpleFileOptions::default()
        .compression_method(CompressionMethod::Deflated)
        .unix_permissions(0o644);
    let entries: [(String, Vec<u8>); 3] = [
        (
            "modelDescription.xml".into(),
            model_description().into_bytes(),
        ),
        (format!("binaries/linux64/{MODEL_IDENTIFIER}.so"), so),
        (
            "documentation/index.html".into(),
            doc::index_html().into_bytes(),
        ),
    ];
    for (name, data) in entries {
        zip.start_file(name.as_str(), opts)
            .map_err(|e| format!("zip {name}: {e}"))?;
        zip.write_all(&data)
            .map_err(|e| format!("zip {name}: {e}"))?;
    }
    zip.finish().map_err(|e| format!("zip: {e}"))?;
    Ok(())
}

/// `TankerSlosh3.fmu`: the FMI 3.0 model description, the library under the FMI 3.0 platform tuple
/// `x86_64-linux`, the FMI 3.0 documentation (no terminalsAndIcons: the FMU has no terminals).
fn package_fmi3(lib: &PathBuf, out: &PathBuf) -> Result<(), String> {
    use tanker_slosh::fmi3;
    let so = std::fs::read(lib).map_err(|e| format!("cannot read {}: {e}", lib.display()))?;
    if let Some(dir) = out.parent() {
        std::fs::create_dir_all(dir)
            .map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    }
    let file =
        std::fs::File::create(out).map_err(|e| format!("cannot write {}: {e}", out.display()))?;
    let mut zip = ZipWriter::new(file);
    let opts = SimpleFileOptions::default()
        .compression_method(CompressionMethod::Deflated)
        .unix_permissions(0o644);
    let entries: [(String, Vec<u8>); 3] = [
        (
            "modelDescription.xml".into(),
            fmi3::model_description().into_bytes(),
        ),
        (
            format!("binaries/x86_64-linux/{}.so", fmi3::MODEL_IDENTIFIER),
            so,
        ),
        (
            "documentation/index.html".into(),
            fmi3::doc::index_html().into_bytes(),
        ),
    ];
    for (name, data) in entries {
        zip.start_file(name.as_str(), opts)
            .map_err(|e| format!("zip {name}: {e}"))?;
        zip.write_all(&data)
            .map_err(|e| format!("zip {name}: {e}"))?;
    }
    zip.finish().map_err(|e| format!("zip: {e}"))?;
    Ok(())
}

fn run() -> Result<(), String> {
    let mut args = std::env::args().skip(1);
    let (mut lib, mut out, mut root, mut write_md) = (None, None, PathBuf::from("."), false);
    let mut fmi3_out: Option<PathBuf> = None;
    while let Some(a) = args.next() {
        match a.as_str() {
            "--lib" => lib = Some(PathBuf::from(args.next().ok_or(USAGE)?)),
            "--out" => out = Some(PathBuf::from(args.next().ok_or(USAGE)?)),
            "--fmi3-out" => fmi3_out = Some(PathBuf::from(args.next().ok_or(USAGE)?)),
            "--root" => root = PathBuf::from(args.next().ok_or(USAGE)?),
            "--write-model-description" => write_md = true,
            "-h" | "--help" => {
                println!("{USAGE}");
                return Ok(());
            }
            other => return Err(format!("unknown argument '{other}'\n{USAGE}")),
        }
    }
    if write_md {
        let path = root.join("modelDescription").join("modelDescription.xml");
        std::fs::create_dir_all(path.parent().expect("has a parent")).map_err(|e| e.to_string())?;
        std::fs::write(&path, model_description())
            .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        println!("wrote {}", path.display());
    }
    match (lib, out) {
        (Some(lib), Some(out)) => {
            package(&lib, &out)?;
            println!("wrote {}", out.display());
            if let Some(out3) = fmi3_out {
                package_fmi3(&lib, &out3)?;
                println!("wrote {}", out3.display());
            }
            Ok(())
        }
        (None, None) if write_md => Ok(()),
        _ => Err(USAGE.to_string()),
    }
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("package_fmu: {e}");
            ExitCode::from(2)
        }
    }
}
