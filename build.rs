//! Generates the C header from src/capi/mod.rs (and its submodules in src/capi/) with cbindgen
//! into OUT_DIR; a test compares it with the checked-in include/tanker_slosh.h.
//! `TANKER_UPDATE_HEADER=1 cargo build` also rewrites that file.

use std::path::PathBuf;

fn main() {
    // The whole directory: every submodule's items are in the header (articulated.rs and
    // semitrailer.rs were missing from a list of files, so an incremental build kept a stale one).
    println!("cargo:rerun-if-changed=src/capi");
    println!("cargo:rerun-if-changed=cbindgen.toml");
    println!("cargo:rerun-if-env-changed=TANKER_UPDATE_HEADER");
    let dir = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").unwrap());
    let out = PathBuf::from(std::env::var("OUT_DIR").unwrap()).join("tanker_slosh.h");
    let config = cbindgen::Config::from_file(dir.join("cbindgen.toml")).expect("cbindgen.toml");
    cbindgen::Builder::new()
        .with_config(config)
        .with_src(dir.join("src/capi/mod.rs"))
        .generate()
        .expect("cbindgen could not generate the header")
        .write_to_file(&out);
    if std::env::var_os("TANKER_UPDATE_HEADER").is_some() {
        std::fs::copy(&out, dir.join("include/tanker_slosh.h"))
            .expect("write include/tanker_slosh.h");
    }
}
