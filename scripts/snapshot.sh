#!/usr/bin/env bash
# Saves the `--json` output of `simulate`, `inverse`, `compare`, `tolerance`, `optimize` and
# `paper` for every shipped problem into DIR, so that a change can be checked number by number:
#   scripts/snapshot.sh BIN DIR            (BIN: a spheredrive binary, DIR: created)
#   scripts/compare-snapshots.py OLD NEW   (agree to 1e-12 relative, field by field)
# A command that exits non-zero (design-only files, roller speeds under `inverse`, layouts
# under `optimize`) records its exit code and the stderr line instead of JSON.
set -u
bin=${1:?usage: snapshot.sh BIN DIR}
dir=${2:?usage: snapshot.sh BIN DIR}
cd "$(dirname "$0")/.."
mkdir -p "$dir"
for f in problems/*.yaml; do
  stem=$(basename "$f" .yaml)
  for c in simulate inverse compare tolerance optimize; do
    out="$dir/$c-$stem"
    if "$bin" "$c" "$f" --json >"$out.json" 2>"$out.stderr"; then
      rm -f "$out.stderr"
    else
      echo "exit $?" >>"$out.stderr"; rm -f "$out.json"
    fi
  done
done
"$bin" paper --json >"$dir/paper.json"
