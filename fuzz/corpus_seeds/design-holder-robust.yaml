# Robust design: the paper's three-roller holder (problems/design-paper-holder.yaml) as it
# will be built: each roller bracket within ±1° of its azimuth and elevation and ±2° of its
# axis tilt, and each roller's grip μN within ±20 %, all independently. The search minimises
# the worst peak slip ratio over 256 seeded deviations of the box instead of the nominal one,
# and the holding constraint must hold for every deviation (elevation − 1° ≥ 20°).
name: Paper holder, robust to mounting and grip tolerances
sphere: {radius: 0.1}
model: {slip: least-squares, drive: exact}
commands:
  speed: 1.0
  headings: all
design:
  symmetric: {count: 3, azimuth: 30, elevation: [20, 60], tilt: [-90, 90]}
  constraints:
    holding: [20, 60]
  objective: peak-slip
  tolerances: {azimuth: 1, elevation: 1, tilt: 2, weight: 0.2}
  robust: {statistic: worst-case, samples: 256}
  solver: {method: particle-swarm, iterations: 60, population: 24, restarts: 4, seed: 1}
