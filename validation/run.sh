#!/usr/bin/env bash
# Makes validation/.venv with MuJoCo and NumPy from PyPI (once), then runs the harness.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
if [ ! -x "$here/.venv/bin/python" ]; then
  python3 -m venv "$here/.venv"
  "$here/.venv/bin/pip" install --quiet mujoco numpy
fi
exec "$here/.venv/bin/python" "$here/run.py" "$@"
