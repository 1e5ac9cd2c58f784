#!/usr/bin/env bash
# usage: scripts/cross_check.sh [--interfaces cs me]   (default: every interface the FMU declares)
# Writes target/cross-check/fmus/2.0/{cs,me}/{linux64,win64}/tanker-slosh/<version>/<Model>/ by the
# rules of modelica/fmi-cross-check (scripts/cross_check.py says what is in each directory; the me
# directories appear once modelDescription.xml has <ModelExchange>). Builds the FMU, the tanker CLI
# and the Python venv (fmpy) when needed. tests/python/test_cross_check.py validates the layout with
# fmpy and runs fmpy's cross-check of every Linux case.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build_fmu.sh >/dev/null
cargo build --release --quiet --bin tanker
bash scripts/setup_venv.sh
tdir=$(cargo metadata --format-version 1 --no-deps | python3 -c 'import json,sys; print(json.load(sys.stdin)["target_directory"])')
version=$(cargo metadata --format-version 1 --no-deps | python3 -c 'import json,sys; print(json.load(sys.stdin)["packages"][0]["version"])')
.venv/bin/python scripts/cross_check.py --fmu target/fmu/TankerSlosh.fmu --tanker "$tdir/release/tanker" \
  --version "$version" --out target/cross-check "$@"
