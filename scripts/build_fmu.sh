#!/usr/bin/env bash
# Builds the shared library in release and packages target/fmu/TankerSlosh.fmu (FMI 2.0 CS):
# modelDescription.xml, binaries/linux64/TankerSlosh.so, documentation/index.html; and from the same
# library target/fmu/TankerSlosh3.fmu (FMI 3.0 CS): binaries/x86_64-linux/TankerSlosh.so.
# Honours CARGO_TARGET_DIR for the build; the FMU always lands in <repo>/target/fmu/.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet --lib --bin package_fmu
tdir=$(cargo metadata --format-version 1 --no-deps | python3 -c 'import json,sys; print(json.load(sys.stdin)["target_directory"])')
mkdir -p target/fmu
"$tdir/release/package_fmu" --lib "$tdir/release/libtanker_slosh.so" --out target/fmu/TankerSlosh.fmu \
  --fmi3-out target/fmu/TankerSlosh3.fmu
