#!/usr/bin/env bash
# Builds the FMU's Linux library and prints its path (<target dir>/fmu-lib/release/libtanker_slosh.so,
# unstripped): the cdylib alone, without the command line's crates (--no-default-features), in a
# target dir of its own. Built together with the rlib (what `cargo build --lib` does), every
# function of the library is a default-visibility symbol and each call between its parts goes
# through the GOT; built alone, they are hidden and the calls direct, which saves about 15 ns of a
# 400 ns fmi2SetReal + fmi2DoStep + fmi2GetReal cycle (docs/benchmarks.md). Its own target dir, so
# that it and `cargo build` do not rebuild the library for each other.
set -euo pipefail
cd "$(dirname "$0")/.."
tdir=$(cargo metadata --format-version 1 --no-deps | python3 -c 'import json,sys; print(json.load(sys.stdin)["target_directory"])')
cargo rustc --release --quiet --lib --crate-type cdylib --no-default-features --target-dir "$tdir/fmu-lib" >&2
echo "$tdir/fmu-lib/release/libtanker_slosh.so"
