#!/usr/bin/env bash
# Runs every test the project has: Rust (unit, integration, CLI), Python (fmpy), the Windows DLL under
# wine and C hosts. Installs what the tests need (a Python venv with fmpy, a C compiler, valgrind, the
# mingw-w64 cross toolchain and wine, fmusim built against Debian's SUNDIALS) when missing.
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/install_libclang.sh   # the fmi importer crate (a dev-dependency) needs libclang
echo "== Format and lints (cargo fmt, clippy with warnings as errors)"
cargo fmt --check
cargo clippy --release --all-targets -- -D warnings
echo "== Rust tests"
cargo test --release --all-targets
echo "== Soak (10^6 FMI steps; free-pendulum energy)"
cargo test --release --test soak -- --ignored --test-threads 1
echo "== Modal solver: the default mesh's accuracy as docs quote it (16 fine-mesh solves)"
cargo test --release --test modal -- --ignored sweep_default_mesh_accuracy

echo "== FMU build"
bash scripts/build_fmu.sh
echo "== Python tests (fmpy, libcosim, fmusim)"
bash scripts/setup_venv.sh
bash scripts/install_fmusim.sh >/dev/null   # builds fmusim from third_party/fmusim, checked on LiquidLoad.fmu
.venv/bin/python -m pytest -q tests/python

echo "== Windows (wine)"
bash scripts/test_windows.sh

echo "== C hosts"
bash scripts/test_c.sh
echo "== all tests passed"
