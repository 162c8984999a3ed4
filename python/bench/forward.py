"""Timing of `Kinematics.forward` on 10⁶ rows (ω and every slip, 3 rollers), against the
Rust work it wraps (`cargo bench --bench forward`: `Kinematics::forward_rows` on the same rows,
output buffers allocated per call) and against the NumPy implementation of the tests
(python/tests/reference.py). Not a test: a script that prints medians.

    python python/bench/forward.py            # binding and NumPy
    python python/bench/forward.py --rust     # also runs the criterion bench (release build)
"""
import json
import os
import platform
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

import spheredrive as sd

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "python" / "tests"))
from reference import numpy_forward  # noqa: E402

ROWS = 1_000_000
RADIUS = 0.1
ROLLERS = [{"azimuth": a, "elevation": 30.0} for a in (30.0, 150.0, 270.0)]  # Pattern IV


def median_time(f, repeat):
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        f()
        times.append(time.perf_counter() - start)
    return statistics.median(times), min(times)


def rust_medians():
    """Runs the criterion bench and reads its medians (seconds): fresh buffers, reused buffers."""
    subprocess.run(["cargo", "bench", "--bench", "forward", "--", "--noplot"], cwd=ROOT, check=True)
    target = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    group = target / "criterion" / "forward rows"
    names = ["1e6 rows x 3 rollers_ omega + slips", "1e6 rows x 3 rollers_ omega + slips into reused buffers"]
    return [json.loads((group / n / "new" / "estimates.json").read_text())["median"]["point_estimate"] * 1e-9 for n in names]


def main():
    # The same speeds as benches/forward.rs: v[k, i] = sin(k + 2i).
    k = np.arange(ROWS, dtype=float)[:, None]
    v = np.sin(k + 2.0 * np.arange(3)[None, :])
    kin = sd.Kinematics(sd.Layout(RADIUS, ROLLERS))
    omega, slip = kin.forward(v)
    want_omega, want_slip = numpy_forward(RADIUS, ROLLERS, v)
    assert np.abs(omega - want_omega).max() < 1e-12 and np.abs(slip - want_slip).max() < 1e-12
    binding, binding_min = median_time(lambda: kin.forward(v), 21)
    out = (np.empty((ROWS, 3)), np.empty((ROWS, 3, 3)))
    into, into_min = median_time(lambda: kin.forward(v, out=out), 21)
    numpy, numpy_min = median_time(lambda: numpy_forward(RADIUS, ROLLERS, v), 7)
    cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), platform.processor())
    print(f"machine: {cpu}, {os.cpu_count()} cores, load average {os.getloadavg()[0]:.1f}; "
          f"Python {platform.python_version()}, NumPy {np.__version__}")
    print(f"Kinematics.forward, 1e6 rows x 3 rollers: median {1e3 * binding:.1f} ms (min {1e3 * binding_min:.1f})")
    print(f"Kinematics.forward(v, out=...) into reused arrays: median {1e3 * into:.1f} ms (min {1e3 * into_min:.1f})")
    print(f"NumPy implementation (tests/reference.py): median {1e3 * numpy:.1f} ms (min {1e3 * numpy_min:.1f})"
          f" -> binding {numpy / binding:.1f}x faster (min/min {numpy_min / binding_min:.1f}x; out=: {numpy / into:.1f}x)")
    if "--rust" in sys.argv:
        rust, rust_into = rust_medians()
        print(f"Rust forward_rows (cargo bench --bench forward): median {1e3 * rust:.1f} ms"
              f" -> binding / Rust = {binding / rust:.2f}")
        print(f"Rust forward_rows into reused buffers: median {1e3 * rust_into:.1f} ms"
              f" -> binding out= / Rust = {into / rust_into:.2f}")


if __name__ == "__main__":
    main()
