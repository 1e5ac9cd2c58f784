#!/usr/bin/env bash
# Creates .venv with the Python test tools (fmpy, pytest, numpy, ...) if it is missing or incomplete.
set -euo pipefail
cd "$(dirname "$0")/.."
PY=${PYTHON:-python3}
if [ ! -x .venv/bin/python ]; then
  "$PY" -m venv .venv
fi
if ! .venv/bin/python -c 'import fmpy, pytest, numpy, scipy, dask.distributed' 2>/dev/null; then
  .venv/bin/python -m pip install --quiet --disable-pip-version-check -r scripts/requirements.txt
fi
