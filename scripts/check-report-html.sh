#!/usr/bin/env bash
# Opens DIR/report.html of each DIR in headless Chromium and fails if the page logs anything
# to the console (the report has no script, so any console message is an error: a parse error,
# a blocked resource) or if fewer <svg> elements reach the DOM than the file has. Writes
# DIR/report-screenshot.png to look at. Installs Debian's `chromium` with apt-get when it is
# missing; when that fails too, it says so and skips (exit 0).
#   scripts/check-report-html.sh DIR...
set -euo pipefail
[ $# -ge 1 ] || { echo "usage: check-report-html.sh DIR..." >&2; exit 2; }
if ! command -v chromium >/dev/null 2>&1; then
  root=()
  [ "$(id -u)" -eq 0 ] || root=(sudo -n)
  echo "check-report-html: installing Debian's chromium with apt-get" >&2
  if ! { "${root[@]}" apt-get update -qq && "${root[@]}" apt-get install -y -qq chromium; } >/dev/null 2>&1 \
    || ! command -v chromium >/dev/null 2>&1; then
    echo "check-report-html: SKIPPED: chromium is not installed and apt-get could not install it" >&2
    exit 0
  fi
fi
profile=$(mktemp -d)
log=$(mktemp)
trap 'rm -rf "$profile" "$log"' EXIT
flags=(--headless --no-sandbox --disable-gpu --disable-quic --no-first-run
  --disable-background-networking --disable-component-update --disable-sync
  --user-data-dir="$profile" --enable-logging=stderr --v=0)
for dir in "$@"; do
  page="$(cd "$dir" && pwd)/report.html"
  [ -f "$page" ] || { echo "$page: no such report" >&2; exit 1; }
  dom=$(chromium "${flags[@]}" --dump-dom "file://$page" 2>"$log")
  chromium "${flags[@]}" --window-size=1200,3000 --screenshot="$dir/report-screenshot.png" "file://$page" \
    2>>"$log" >/dev/null
  want=$(grep -o '<svg' "$page" | wc -l)
  got=$(grep -o '<svg' <<<"$dom" | wc -l)
  if grep -E ':CONSOLE[:(]' "$log"; then
    echo "$page: console messages (above)" >&2; exit 1
  fi
  if [ "$got" -ne "$want" ] || [ "$want" -eq 0 ]; then
    echo "$page: $got of $want <svg> elements in the rendered DOM" >&2; exit 1
  fi
  echo "$page renders: $got inline plots, no console message; screenshot $dir/report-screenshot.png"
done
