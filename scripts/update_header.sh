#!/usr/bin/env bash
# Regenerates include/tanker_slosh.h from src/capi/mod.rs (cbindgen, via build.rs).
set -euo pipefail
cd "$(dirname "$0")/.."
TANKER_UPDATE_HEADER=1 cargo build --lib --quiet
echo "wrote include/tanker_slosh.h"
