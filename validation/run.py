#!/usr/bin/env python3
"""Validation harness: spheredrive's slip models against a MuJoCo rigid-body simulation.

For each case it exports the layout at one command with `spheredrive export mjcf` (dry and
viscous contact regimes), runs MuJoCo to steady state, measures the sphere's angular velocity
and the slip at every contact, and compares with `spheredrive simulate --json` for the same
roller speeds under `coulomb` and `least-squares`. It prints a table (also written to
validation/results.md) and fails if the dry regime is more than 2 % from `coulomb` on the
paper's patterns.

Run with `validation/run.sh` (it makes a virtual environment with MuJoCo from PyPI); `.ci/run`
runs it with the test build's binary.
"""
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import mujoco
import numpy as np

ROOT = Path(__file__).resolve().parent.parent
# SPHEREDRIVE_BIN picks a binary already built (CI uses the test build); else a release build.
BIN = Path(os.environ.get("SPHEREDRIVE_BIN", ROOT / "target" / "release" / "spheredrive"))
SETTLE = 1.0   # simulated seconds before measuring
MEASURE = 0.3  # simulated seconds averaged
SCALE = 0.1    # roller speeds x0.1: slips of a few cm/s, where MuJoCo's contacts behave


def spheredrive(*args):
    out = subprocess.run([str(BIN), *args], check=True, capture_output=True, text=True)
    return out.stdout


def predict(layout, speeds, slip):
    """ω from spheredrive simulate for explicit roller speeds under a slip model."""
    rollers = "\n".join(
        f"    - {{azimuth: {r['azimuth']}, elevation: {r['elevation']}, tilt: {r['tilt']}, kind: {r['kind']}, weight: {r['weight']}}}"
        for r in layout["rollers"])
    text = (f"sphere: {{radius: {layout['radius']}}}\nmodel: {{slip: {slip}}}\n"
            f"commands:\n  roller_speeds: [[{', '.join(repr(v) for v in speeds)}]]\n"
            f"layout:\n  rollers:\n{rollers}\n")
    with tempfile.NamedTemporaryFile("w", suffix=".yaml", delete=False) as f:
        f.write(text)
    doc = json.loads(spheredrive("simulate", f.name, "--json"))
    Path(f.name).unlink()
    c = doc["commands"][0]
    return np.array(c["omega"]), c.get("sticking")


def simulate_mujoco(xml):
    model = mujoco.MjModel.from_xml_string(xml)
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, 0)
    sphere = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "sphere")
    vel = np.zeros(6)
    steps = int(SETTLE / model.opt.timestep)
    for _ in range(steps):
        mujoco.mj_step(model, data)
    samples = []
    for _ in range(int(MEASURE / model.opt.timestep)):
        mujoco.mj_step(model, data)
        mujoco.mj_objectVelocity(model, data, mujoco.mjtObj.mjOBJ_BODY, sphere, vel, 0)
        samples.append(vel[:3].copy())
    rho = [model.geom_size[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, f"roller{n}")][0]
           for n in range(1, 1 + sum(1 for k in range(model.njnt) if model.joint(k).name.endswith("_spin")))]
    spins = [data.qvel[model.jnt_dofadr[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, f"roller{n}_spin")]]
             for n in range(1, len(rho) + 1)]
    achieved = [float(s * r) for s, r in zip(spins, rho)]
    return np.mean(samples, axis=0), np.std(samples, axis=0).max(), achieved


def frame(az, el, tilt):
    a, e, t = np.radians([az, el, tilt])
    q = np.array([np.cos(e) * np.cos(a), np.cos(e) * np.sin(a), np.sin(e)])
    east = np.array([-np.sin(a), np.cos(a), 0.0])
    north = np.array([-np.sin(e) * np.cos(a), -np.sin(e) * np.sin(a), np.cos(e)])
    eta = east * np.cos(t) + north * np.sin(t)
    return q, np.cross(q, eta)


def slips(layout, speeds, omega):
    r = layout["radius"]
    out = []
    for ro, v in zip(layout["rollers"], speeds):
        q, e = frame(ro["azimuth"], ro["elevation"], ro["tilt"])
        out.append(np.linalg.norm(np.cross(omega, q * r) - v * e))
    return out


CASES = [  # (problem file, candidate, command index, counts for the 2 % gate)
    ("problems/paper-coulomb.yaml", "II", 1, True),
    ("problems/paper-coulomb.yaml", "III", 1, True),
    ("problems/paper-coulomb.yaml", "IV", 1, True),
    ("problems/paper-coulomb.yaml", "IV", 4, True),
    ("problems/holder-exact.yaml", None, 2, False),
    ("problems/dribbler-four.yaml", None, 3, False),
]


def main():
    if "SPHEREDRIVE_BIN" not in os.environ:
        subprocess.run(["cargo", "build", "--release", "--quiet"], cwd=ROOT, check=True)
    rows, failures = [], []
    for path, cand, k, gated in CASES:
        args = ["export", "mjcf", str(ROOT / path), "--command", str(k), "--speed-scale", str(SCALE)]
        if cand:
            args += ["--candidate", cand]
        sim = json.loads(spheredrive("simulate", str(ROOT / path), "--json"))
        obj = next(c for c in sim["candidates"] if c["name"] == cand) if cand else sim
        layout, speeds = obj["layout"], obj["commands"][k]["roller_speeds"]
        for regime in ["dry", "viscous"]:
            w_m, jitter, achieved = simulate_mujoco(spheredrive(*args, "--regime", regime))
            # Friction laws are homogeneous in speed: compare at the file's scale.
            w_m, jitter, achieved = w_m / SCALE, jitter / SCALE, [a / SCALE for a in achieved]
            # Predict from the roller speeds MuJoCo's velocity servos actually reached.
            lag = max(abs(a - v) for a, v in zip(achieved, speeds))
            speeds_run = achieved
            w_c, stick_c = predict(layout, speeds_run, "coulomb")
            w_l, _ = predict(layout, speeds_run, "least-squares")
            err_c = np.linalg.norm(w_m - w_c) / np.linalg.norm(w_c)
            err_l = np.linalg.norm(w_m - w_l) / np.linalg.norm(w_l)
            zeta = slips(layout, speeds_run, w_m)
            stuck = ["y" if z < 0.02 else "n" for z in zeta]
            name = f"{Path(path).stem} {cand or ''} #{k}".replace("  ", " ")
            rows.append((name, regime, np.linalg.norm(w_m) * layout["radius"], err_c, err_l, "".join(stuck),
                         "".join("y" if s else "n" for s in stick_c), jitter, lag))
            if gated and regime == "dry" and err_c > 0.02:
                failures.append(f"{name}: dry MuJoCo is {100 * err_c:.2f} % from coulomb")
    head = "| case | MuJoCo regime | r‖ω‖ (m/s) | vs coulomb | vs least squares | sticks (MuJoCo, < 2 cm/s at the file's speed) | sticks (coulomb) | ω jitter (rad/s) | servo lag (m/s) |"
    lines = [head, "|---|---|---|---|---|---|---|---|---|"]
    for n, reg, speed, ec, el, st, sc, j, lag in rows:
        lines.append(f"| {n} | {reg} | {speed:.4f} | {100 * ec:.2f} % | {100 * el:.2f} % | {st} | {sc} | {j:.1e} | {lag:.1e} |")
    table = "\n".join(lines)
    print(table)
    (ROOT / "validation" / "results.md").write_text(
        f"MuJoCo {mujoco.__version__}, roller speeds x{SCALE}, settle {SETTLE} s, average over {MEASURE} s; "
        f"values at the file's speed (divided by {SCALE}).\n\n{table}\n")
    if failures:
        print("\n".join(failures), file=sys.stderr)
        sys.exit(1)


if __name__ == "__main__":
    main()
