# Design: a four-roller ball holder, square around the vertical, with each roller's holding
# angle and axis tilt free on its own (eight parameters). The two front rollers press twice
# as hard (weight 2). Must hold at 20°-50° above the equator and move the ball exactly
# (`exact` drive) in every direction at 2 m/s; minimise the peak slip ratio.
name: Four-roller holder, per-roller angles
sphere: {radius: 0.1105}
model: {slip: least-squares, drive: exact}
commands:
  speed: 2.0
  headings: {from: 0, to: 360, count: 90}
design:
  rollers:
    - {azimuth: 45,  elevation: [20, 50], tilt: [-60, 60], weight: 2.0}
    - {azimuth: 135, elevation: [20, 50], tilt: [-60, 60]}
    - {azimuth: 225, elevation: [20, 50], tilt: [-60, 60]}
    - {azimuth: 315, elevation: [20, 50], tilt: [-60, 60], weight: 2.0}
  constraints:
    holding: [20, 50]
  objective: peak-slip
  solver: {method: particle-swarm, iterations: 100, population: 32, restarts: 6, seed: 1}
