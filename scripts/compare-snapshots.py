#!/usr/bin/env python3
"""Compares two folders written by scripts/snapshot.sh: the same files, the same JSON
structure and field names, every number equal to 1e-12 relative (numbers at round-off level,
below 1e-15 of the largest magnitude in the file, compare absolutely), every string and boolean
equal; `elapsed_s` is skipped. Exit 0 when they agree, 1 with a list of
differences otherwise."""
import json
import math
import pathlib
import sys

REL = 1e-12


def walk(a, b, path, scale, out):
    if isinstance(a, dict) and isinstance(b, dict):
        if a.keys() != b.keys():
            out.append(f"{path}: keys {sorted(a.keys() ^ b.keys())} differ")
        for k in a.keys() & b.keys():
            if k != "elapsed_s":
                walk(a[k], b[k], f"{path}.{k}", scale, out)
    elif isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            out.append(f"{path}: length {len(a)} vs {len(b)}")
        for i, (x, y) in enumerate(zip(a, b)):
            walk(x, y, f"{path}[{i}]", scale, out)
    elif isinstance(a, bool) or isinstance(b, bool) or isinstance(a, str) or a is None or b is None:
        if a != b:
            out.append(f"{path}: {a!r} vs {b!r}")
    elif isinstance(a, (int, float)) and isinstance(b, (int, float)):
        tol = REL * max(abs(a), abs(b)) + 1e-15 * scale
        if not (math.isfinite(a) and math.isfinite(b)) or abs(a - b) > tol:
            out.append(f"{path}: {a!r} vs {b!r}")
    elif a != b:
        out.append(f"{path}: {a!r} vs {b!r}")


def magnitude(v):
    """Largest finite magnitude in a document: differences below 1e-12 of it are round-off."""
    if isinstance(v, dict):
        return max((magnitude(x) for x in v.values()), default=0.0)
    if isinstance(v, list):
        return max((magnitude(x) for x in v), default=0.0)
    if isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v):
        return abs(v) if abs(v) < 1e200 else 0.0
    return 0.0


def main():
    old, new = (pathlib.Path(p) for p in sys.argv[1:3])
    names = sorted({p.name for p in old.iterdir()} | {p.name for p in new.iterdir()})
    problems = []
    for name in names:
        a, b = old / name, new / name
        if not (a.exists() and b.exists()):
            problems.append(f"{name}: only in {'old' if a.exists() else 'new'}")
            continue
        if name.endswith(".stderr"):
            if a.read_text().splitlines()[-1:] != b.read_text().splitlines()[-1:]:
                problems.append(f"{name}: exit codes differ")
            continue
        da, db = json.loads(a.read_text()), json.loads(b.read_text())
        out = []
        walk(da, db, name, magnitude(da), out)
        problems.extend(out[:20])
    for p in problems:
        print(p)
    print(f"{len(names)} files, {len(problems)} differences")
    sys.exit(1 if problems else 0)


if __name__ == "__main__":
    main()
