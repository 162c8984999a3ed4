#!/usr/bin/env bash
# Builds the Python package into python/.venv and runs its tests (python/tests).
#
# Makes python/.venv, installs maturin, NumPy and pytest from PyPI, then builds and installs
# ./python with that maturin (`--no-build-isolation`, so that the build itself needs no network)
# and runs pytest. With PYTHON_INSTALL_OPTIONAL=1 (CI) a failed install from PyPI (no network)
# skips with a notice; a build or a test that fails still fails.
# SPHEREDRIVE_BIN picks the CLI the tests compare with (default target/release/spheredrive,
# built if missing). CARGO_TARGET_DIR is honoured (default python/target).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
venv="$here/.venv"
if [ ! -x "$venv/bin/python" ] || ! "$venv/bin/python" -c "import maturin, numpy, pytest" 2>/dev/null; then
  if ! { python3 -m venv "$venv" && "$venv/bin/pip" install --quiet "maturin>=1.9.4,<2" numpy pytest; }; then
    rm -rf "$venv"
    if [ "${PYTHON_INSTALL_OPTIONAL:-0}" = 1 ]; then
      echo "python: SKIPPED: could not install maturin, NumPy and pytest from PyPI" >&2
      exit 0
    fi
    echo "python: could not install maturin, NumPy and pytest from PyPI" >&2
    exit 1
  fi
fi
start=$(date +%s)
# maturin's build backend runs the `maturin` program of the environment: put it on PATH.
PATH="$venv/bin:$PATH" "$venv/bin/pip" install --quiet --no-build-isolation --no-deps --force-reinstall "$here"
echo "python: built and installed ./python in $(( $(date +%s) - start )) s" >&2
cd "$here/.."
exec "$venv/bin/python" -m pytest -q python/tests "$@"
