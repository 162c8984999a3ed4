#!/usr/bin/env python3
"""Compares two folders written by scripts/snapshot.sh: the same files, the same JSON
structure and field names, every number equal to 1e-12 relative (numbers at round-off level,
below 1e-15 of the largest magnitude in the file, compare absolutely), every string and boolean
equal; `elapsed_s` is skipped. Exit 0 when they agree, 1 with a list of
differences otherwise. It also prints the largest relative difference of any number.

  compare-snapshots.py OLD NEW [--rel TOL] [--added-ok]

--rel TOL sets the relative tolerance (a change of solver agrees to its tolerance, not to
round-off); --added-ok accepts fields that only NEW has (JSON fields are added, never renamed).
"""
import json
import math
import pathlib
import sys

REL = 1e-12
ADDED_OK = False
# The largest relative difference seen: (relative, path, old, new).
LARGEST = [0.0, "", None, None]


def walk(a, b, path, scale, out):
    if isinstance(a, dict) and isinstance(b, dict):
        if a.keys() != b.keys() and not (ADDED_OK and a.keys() <= b.keys()):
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
        if math.isfinite(a) and math.isfinite(b) and a != b:
            rel = abs(a - b) / (max(abs(a), abs(b)) + 1e-15 * scale)
            if rel > LARGEST[0]:
                LARGEST[:] = [rel, path, a, b]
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
    global REL, ADDED_OK
    args = sys.argv[1:]
    if "--added-ok" in args:
        args.remove("--added-ok")
        ADDED_OK = True
    if "--rel" in args:
        k = args.index("--rel")
        REL = float(args[k + 1])
        del args[k : k + 2]
    old, new = (pathlib.Path(p) for p in args[:2])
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
    print(f"{len(names)} files, {len(problems)} differences (relative tolerance {REL:g})")
    rel, path, a, b = LARGEST
    print(f"largest relative difference {rel:.3g}" + (f" at {path}: {a!r} vs {b!r}" if path else ""))
    sys.exit(1 if problems else 0)


if __name__ == "__main__":
    main()
