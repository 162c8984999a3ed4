#!/usr/bin/env bash
# The explorer in a real browser: scripts/check-explorer.mjs drives headless Chromium against
# `spheredrive explore` (moves a slider, checks the redraw against `simulate` of the saved
# file, a silent console). Installs Debian's `chromium` with apt-get when missing; when that
# fails, or Node is missing, it says so and skips (exit 0).
#   scripts/check-explorer.sh BIN PROBLEM SCREENSHOT.png
set -euo pipefail
[ $# -eq 3 ] || { echo "usage: check-explorer.sh BIN PROBLEM SCREENSHOT.png" >&2; exit 2; }
if ! command -v node >/dev/null 2>&1; then
  echo "check-explorer: SKIPPED: node is not installed" >&2; exit 0
fi
if ! command -v chromium >/dev/null 2>&1; then
  root=()
  [ "$(id -u)" -eq 0 ] || root=(sudo -n)
  echo "check-explorer: installing Debian's chromium with apt-get" >&2
  if ! { "${root[@]}" apt-get update -qq && "${root[@]}" apt-get install -y -qq chromium; } >/dev/null 2>&1 \
    || ! command -v chromium >/dev/null 2>&1; then
    echo "check-explorer: SKIPPED: chromium is not installed and apt-get could not install it" >&2
    exit 0
  fi
fi
exec node --experimental-websocket --no-warnings "$(dirname "$0")/check-explorer.mjs" "$@"
