//! The checked-in C header must be what cbindgen generates from src/capi/mod.rs now.

#[test]
fn checked_in_header_is_current() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/include/tanker_slosh.h");
    let checked_in = std::fs::read_to_string(path).expect("include/tanker_slosh.h");
    assert!(
        checked_in == tanker_slosh::GENERATED_C_HEADER,
        "include/tanker_slosh.h is stale: run scripts/update_header.sh and commit it"
    );
}
