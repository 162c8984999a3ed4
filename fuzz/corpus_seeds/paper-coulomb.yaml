# The paper's Patterns II-IV under dry (Coulomb) friction instead of the paper's viscous
# least-squares model. Dry friction is what a rigid simulation with hard contacts (and most
# hard rollers) shows: the sphere keeps the full 1 m/s by spinning about z and letting one
# roller stick, where least squares predicts 0.971 / 0.895 / 0.800 m/s. Compare with
# `spheredrive simulate problems/paper.yaml`. Each command is a cone program (clarabel).
name: Paper patterns under dry friction
sphere: {radius: 0.1}
model: {slip: coulomb, drive: tangent}
commands:
  speed: 1.0
  headings: {from: 0, to: 360, count: 24}
candidates:
  - {name: II,  symmetric: {count: 3, azimuth: 30, elevation: 10, tilt: 0}}
  - {name: III, symmetric: {count: 3, azimuth: 30, elevation: 20, tilt: 0}}
  - {name: IV,  symmetric: {count: 3, azimuth: 30, elevation: 30, tilt: 0}}
