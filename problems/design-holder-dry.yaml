# Design: the paper's three-roller ball holder under dry (Coulomb) friction, the model that
# matches a rigid-body simulation of hard rollers; the rollers are run by the `tangent` rule.
# Holding angle and axis tilt free, holding at least 20°, every heading at 1 m/s.
#
# How the dry optimum differs from the least-squares one (`model: {slip: least-squares}` in
# this file): both hold at the lower bound, 20°, with the axes untilted (tilt within a degree
# of 0: the peak is flat there). Under least squares the ball lags (transmission 0.895) and
# every contact slips a little: peak slip ratio 0.306. Under dry friction one roller sticks
# at every heading and the ball follows the command (transmission 1.000), but the sliding
# rollers slip more: peak slip ratio 0.513 (dense headings).
#
# Why `min_transmission` matters here: the dry slip of this holder is the same at tilt t and
# t − 90°, where the ball hardly moves (tilt −89.2°: 0.5 % of the commanded speed). The default
# `min_transmission: 0.5` of the slip objectives rules that out; with `min_transmission: 0`
# such a layout can win, and `optimize` warns about it.
#
# Under `coulomb` with the `tangent` drive, `headings: all` takes every metric over the whole
# circle (docs/models.md, "Every heading under dry friction"): the peak sits where one roller
# takes over sticking from the next, between any two of 360 samples, which put tilt 0.15° at
# 0.5104; over every heading the optimum is tilt 0, peak 0.5130.
name: Paper holder under dry friction, holding angle >= 20 degrees
sphere: {radius: 0.1}
model: {slip: coulomb, drive: tangent}
commands:
  speed: 1.0
  headings: all
design:
  symmetric: {count: 3, azimuth: 30, elevation: [20, 60], tilt: [-90, 90]}
  constraints:
    holding: [20, 60]
  objective: peak-slip
  solver: {method: particle-swarm, iterations: 60, population: 24, restarts: 4, seed: 1}
