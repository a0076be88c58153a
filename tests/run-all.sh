#!/usr/bin/env bash
# Runs every test of the project: the Rust unit and integration tests of all
# crates (release profile: the physics tests are numerical), then the fmpy
# checks of the FMUs and of hail-dask in a Python virtual environment (.venv,
# created and filled with the pinned fmpy, dask and ./python on first use).
#
# Usage (from anywhere):  bash tests/run-all.sh
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"

echo "== cargo build (release, all crates and FMU libraries)"
cargo build --release --workspace --locked

# Tests that need the built FMU libraries fail (instead of skipping) when
# they are missing.
export HAIL_REQUIRE_FMUS=1

echo "== cargo test (release)"
cargo test --release --workspace --locked

echo "== Python environment for fmpy and hail-dask"
venv="$root/.venv"
if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv"
fi
"$venv/bin/python" -m pip install --quiet --disable-pip-version-check -r tests/python/requirements.txt
# hail-dask (python/, brings dask[distributed]): tests/python/test_hail_dask.py
"$venv/bin/python" -m pip install --quiet --disable-pip-version-check ./python

echo "== pytest (fmpy checks, hail-dask)"
"$venv/bin/python" -m pytest -q tests/python
