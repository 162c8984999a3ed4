#!/usr/bin/env bash
# Makes validation/.venv with MuJoCo and NumPy from PyPI (once), then runs the harness.
# With VALIDATION_INSTALL_OPTIONAL=1 (CI) a failed install (no network, PyPI down) skips the
# harness with a notice instead of failing; a harness that runs and misses still fails.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
if [ ! -x "$here/.venv/bin/python" ] || ! "$here/.venv/bin/python" -c "import mujoco, numpy" 2>/dev/null; then
  if ! { python3 -m venv "$here/.venv" && "$here/.venv/bin/pip" install --quiet "mujoco==4.0.1" "numpy==2.4.6"; }; then
    rm -rf "$here/.venv"
    if [ "${VALIDATION_INSTALL_OPTIONAL:-0}" = 1 ]; then
      echo "validation: SKIPPED: could not install MuJoCo from PyPI" >&2
      exit 0
    fi
    echo "validation: could not install MuJoCo from PyPI" >&2
    exit 1
  fi
fi
exec "$here/.venv/bin/python" "$here/run.py" "$@"
