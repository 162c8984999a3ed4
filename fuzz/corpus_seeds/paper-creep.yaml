# The paper's Patterns II-IV with creeping (rubber) rollers: the regularised Coulomb law
# ω = argmin Σ c_i (√(‖Π_i ζ_i‖² + s²) − s) with creep speed s = 0.05 m/s. Slips well below
# s act like the paper's viscous least squares, slips well above like dry friction, so the
# travel speed lies between the two: compare with problems/paper.yaml (least squares,
# 0.971 / 0.895 / 0.800 m/s) and problems/paper-coulomb.yaml (dry, 1.000 m/s).
name: Paper patterns with creeping rollers
sphere: {radius: 0.1}
model: {slip: creep, creep_speed: 0.05}
commands:
  speed: 1.0
  headings: {from: 0, to: 360, count: 24}
candidates:
  - {name: II,  symmetric: {count: 3, azimuth: 30, elevation: 10, tilt: 0}}
  - {name: III, symmetric: {count: 3, azimuth: 30, elevation: 20, tilt: 0}}
  - {name: IV,  symmetric: {count: 3, azimuth: 30, elevation: 30, tilt: 0}}
