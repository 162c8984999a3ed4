"""The exported MJCF in MuJoCo against `Problem.simulate()`.

For a few layouts at one command each: export the MuJoCo model (`export_mjcf`, roller speeds
×0.1 where MuJoCo's contacts behave, as the validation harness does), run MuJoCo to steady
state, average the sphere's angular velocity, and compare it (scaled back) with spheredrive's:
the dry regime with `coulomb`, the viscous regime with `least-squares`, both from
`Problem.simulate()` of the file and for the roller speeds MuJoCo's velocity servos reached.
Needs `pip install mujoco`. Exits 1 when a dry case of the paper's patterns is more than 2 %
from `coulomb` (the harness's gate, validation/run.py). MuJoCo's viscous regime acts like least
squares only while its soft contacts stay below the friction limit, so it is shown, not gated
(docs/physics.md).
"""
import sys
from pathlib import Path

import mujoco
import numpy as np

import spheredrive as sd

ROOT = Path(__file__).resolve().parents[2]
SCALE = 0.1  # roller speeds x0.1: slips of a few cm/s
SETTLE, MEASURE = 1.0, 0.3  # simulated seconds


def run_mujoco(xml):
    """Mean ω of the sphere over MEASURE s after SETTLE s, and the roller surface speeds reached."""
    model = mujoco.MjModel.from_xml_string(xml)
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, 0)
    sphere = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "sphere")
    for _ in range(int(SETTLE / model.opt.timestep)):
        mujoco.mj_step(model, data)
    vel, samples = np.zeros(6), []
    for _ in range(int(MEASURE / model.opt.timestep)):
        mujoco.mj_step(model, data)
        mujoco.mj_objectVelocity(model, data, mujoco.mjtObj.mjOBJ_BODY, sphere, vel, 0)
        samples.append(vel[:3].copy())
    speeds = []
    for n in range(1, model.nu // 2 + 1):
        joint = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, f"roller{n}_spin")
        rho = model.geom_size[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, f"roller{n}")][0]
        speeds.append(float(data.qvel[model.jnt_dofadr[joint]] * rho))
    return np.mean(samples, axis=0), np.array(speeds)


def predicted(layout, speeds, slip):
    """spheredrive's ω for explicit roller speeds under a slip model (a problem built in memory)."""
    rollers = "".join(
        f"\n    - {{azimuth: {r['azimuth']}, elevation: {r['elevation']}, tilt: {r['tilt']}, kind: {r['kind']}, weight: {r['weight']}}}"
        for r in layout["rollers"]
    )
    text = (
        f"sphere: {{radius: {layout['radius']}}}\nmodel: {{slip: {slip}}}\n"
        f"commands: {{roller_speeds: [[{', '.join(repr(float(v)) for v in speeds)}]]}}\n"
        f"layout:\n  rollers:{rollers}\n"
    )
    return sd.Problem.from_yaml(text).simulate()["commands"]["omega"][0]


CASES = [  # (problem file, candidate, command, gated)
    ("paper-coulomb.yaml", "II", 1, True),
    ("paper-coulomb.yaml", "IV", 1, True),
    ("paper-coulomb.yaml", "IV", 4, True),
    ("holder-exact.yaml", None, 2, False),
]


def main():
    failures = []
    print(f"MuJoCo {mujoco.__version__}, spheredrive {sd.__version__}; ω errors relative to ‖ω‖")
    print(f"{'case':28} {'regime':8} {'vs simulate()':>14} {'vs reached speeds':>18}")
    for path, candidate, k, gated in CASES:
        problem = sd.Problem.from_file(ROOT / "problems" / path)
        doc = problem.simulate()
        sim = next(c for c in doc["candidates"] if c["name"] == candidate) if candidate else doc
        for regime, slip in (("dry", "coulomb"), ("viscous", "least-squares")):
            xml = sd.export_mjcf(problem, k, candidate, regime, speed_scale=SCALE)
            omega, reached = run_mujoco(xml)
            omega, reached = omega / SCALE, reached / SCALE  # the laws are homogeneous in speed
            # simulate() of the file under its own model (coulomb for paper-coulomb.yaml) and,
            # under the regime's law, for the speeds the servos actually reached.
            file_omega = sim["commands"]["omega"][k] if sim["model"]["slip"] == slip else predicted(
                sim["layout"], sim["commands"]["roller_speeds"][k], slip)
            want = predicted(sim["layout"], reached, slip)
            err_file = np.linalg.norm(omega - file_omega) / np.linalg.norm(file_omega)
            err = np.linalg.norm(omega - want) / np.linalg.norm(want)
            name = f"{path} {candidate or ''} #{k}"
            print(f"{name:28} {regime:8} {100 * err_file:13.2f}% {100 * err:17.2f}%")
            if gated and regime == "dry" and err > 0.02:
                failures.append(f"{name}: dry MuJoCo is {100 * err:.2f} % from coulomb")
    if failures:
        print("\n".join(failures), file=sys.stderr)
        sys.exit(1)


if __name__ == "__main__":
    main()
