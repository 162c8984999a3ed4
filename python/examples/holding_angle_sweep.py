"""Peak slip against the holding angle: the paper's trade-off between holding and slipping.

Three constraint rollers at azimuths 30°, 150°, 270° hold a 0.1 m sphere at a common holding
angle (elevation) θ2; the machine drives it at 1 m/s in every heading with the tangent drive
(the paper's inputs). The higher the rollers sit, the better they hold the sphere and the more
they slip. Run it as a script (`python python/examples/holding_angle_sweep.py [out.png]`) or
cell by cell (`# %%`) in Jupyter or VS Code; it writes a PNG and needs no display.
"""
# %% Setup
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # headless: write files, open no window
import matplotlib.pyplot as plt
import numpy as np

import spheredrive as sd

OUT = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).with_name("holding_angle_sweep.png")
ANGLES = np.arange(0.0, 62.0, 2.0)  # holding angle θ2, degrees
RADIUS = 0.1


def problem(elevation, slip):
    """A problem file's text: Pattern-like layout at one holding angle, 360 headings at 1 m/s."""
    return f"""
name: holding angle {elevation}
sphere: {{radius: {RADIUS}}}
model: {{slip: {slip}}}
commands: {{speed: 1.0, headings: all}}
layout: {{symmetric: {{count: 3, azimuth: 30, elevation: {elevation}}}}}
"""


# %% The whole problem, as `spheredrive simulate` runs it: least squares and dry friction
peak = {}
for slip in ("least-squares", "coulomb"):
    peak[slip] = np.array(
        [sd.Problem.from_yaml(problem(a, slip)).simulate()["summary"]["peak_slip"] for a in ANGLES]
    )

# %% The same least-squares sweep with the batched kinematics, every 0.1° of heading at once
headings = np.radians(np.arange(0.0, 360.0, 0.1))
# The wanted rotation for travel at 1 m/s towards φ: ω_d = (1/r)(−sin φ, cos φ, 0).
omega_d = np.stack([-np.sin(headings), np.cos(headings), np.zeros_like(headings)], axis=1) / RADIUS
batched = []
for a in ANGLES:
    kin = sd.Kinematics(sd.Layout.symmetric(RADIUS, 3, azimuth=30, elevation=a))
    v = kin.tangent_speeds(omega_d)  # v_i = −r⟨η_i, ω_d⟩
    omega, slip = kin.forward(v)  # ω = K v, slips Π_i ζ_i
    batched.append(np.linalg.norm(slip, axis=2).max())
batched = np.array(batched)

# Closed form for three symmetric rollers with ψ = 0 (docs/models.md): peak slip s/(1+s²), s = sin θ2.
s = np.sin(np.radians(ANGLES))
closed = s / (1 + s**2)
assert np.allclose(peak["least-squares"], closed, atol=1e-12), "simulate() disagrees with the closed form"
assert np.allclose(batched, closed, atol=1e-6), "the batched sweep disagrees with the closed form"

# %% Plot
fig, ax = plt.subplots(figsize=(6.4, 4.0), dpi=120)
ax.plot(ANGLES, peak["least-squares"], "o-", color="tab:blue", label="least squares (viscous), simulate()")
ax.plot(ANGLES, batched, "--", color="black", lw=1, label="least squares, Kinematics.forward, 3600 headings")
ax.plot(ANGLES, peak["coulomb"], "s-", color="tab:red", ms=4, label="coulomb (dry), simulate()")
for a, label in [(0, "I"), (10, "II"), (20, "III"), (30, "IV")]:
    ax.annotate(f"Pattern {label}", (a, np.interp(a, ANGLES, closed)), textcoords="offset points", xytext=(-14, 9), fontsize=8)
ax.set_xlabel(r"holding angle $\theta_2$ (degrees)")
ax.set_ylabel(r"peak slip $\max_i\,\|\Pi_i\,\zeta_i\|$ (m/s) at 1 m/s")
ax.set_title("Three rollers at 30°, 150°, 270°: holding against slipping")
ax.grid(alpha=0.3)
ax.legend(fontsize=8)
fig.tight_layout()
fig.savefig(OUT)
print(f"wrote {OUT}")
for a, ls, dry in zip(ANGLES[::5], peak["least-squares"][::5], peak["coulomb"][::5]):
    print(f"  θ2 = {a:4.0f}°  peak slip {ls:.4f} m/s (least squares)  {dry:.4f} m/s (coulomb)")
