# Design: the paper's three-roller ball holder (regular triangle of constraint rollers),
# with the holding angle and the roller-axis tilt free. The holder must grip the ball at
# least 20° above the equator; the ball must follow every heading at 1 m/s exactly
# (`exact` drive, slip-aware). Known answer (docs/models.md, "Design optimisation"): holding angle at its lower bound,
# tilt 0, peak slip ratio sin 20° = 0.3420. A higher holding angle holds better and slips
# more: sweep it with `--sweep holding.min=10:60:5`.
name: Paper holder, holding angle >= 20 degrees
sphere: {radius: 0.1}
model: {slip: least-squares, drive: exact}
commands:
  speed: 1.0
  headings: all                 # every heading: the summary is exact, not sampled
design:
  symmetric: {count: 3, azimuth: 30, elevation: [20, 60], tilt: [-90, 90]}
  constraints:
    holding: [20, 60]
  objective: peak-slip
  solver: {method: particle-swarm, iterations: 60, population: 24, restarts: 4, seed: 1}
