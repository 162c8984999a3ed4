#!/usr/bin/env bash
# Opens DIR/report.html in headless Chromium (Debian's `chromium`, not installed by CI) and
# fails if the page logs a console error or if fewer <svg> elements reach the DOM than the
# file has. Also writes DIR/report-screenshot.png to look at.
#   apt-get install -y chromium && scripts/check-report-html.sh /tmp/report
set -euo pipefail
dir=${1:?usage: check-report-html.sh DIR}
page="$(cd "$dir" && pwd)/report.html"
flags=(--headless --no-sandbox --disable-gpu --disable-quic --no-first-run
  --disable-background-networking --disable-component-update --disable-sync
  --user-data-dir="$(mktemp -d)" --enable-logging=stderr --v=0)
log=$(mktemp)
dom=$(chromium "${flags[@]}" --dump-dom "file://$page" 2>"$log")
chromium "${flags[@]}" --window-size=1200,3000 --screenshot="$dir/report-screenshot.png" "file://$page" 2>>"$log" >/dev/null
want=$(grep -o '<svg' "$page" | wc -l)
got=$(grep -o '<svg' <<<"$dom" | wc -l)
if grep -E 'CONSOLE.*(ERROR|Uncaught)|:ERROR:CONSOLE' "$log"; then
  echo "report.html: console errors (above)" >&2; exit 1
fi
if [ "$got" -ne "$want" ] || [ "$want" -eq 0 ]; then
  echo "report.html: $got of $want <svg> elements in the rendered DOM" >&2; exit 1
fi
echo "report.html renders: $got inline plots, no console errors; screenshot $dir/report-screenshot.png"
