# Robust design: the paper's three-roller holder (problems/design-paper-holder.yaml) as it
# will be built: each roller bracket within ±1° of its azimuth and elevation and ±2° of its
# axis tilt, and each roller's grip μN within ±20 %, all independently. The search minimises
# the worst peak slip ratio over 256 seeded deviations of the box instead of the nominal one,
# and the holding constraint must hold for every deviation (elevation − 1° ≥ 20°).
#
# Measured (seed 1): the robust optimum moves from the nominal one (elevation 20°, tilt 0,
# problems/design-paper-holder.yaml) to elevation 21.0° (+1°: the elevation tolerance must stay
# within holding) and tilt −14.3° (the mirror tilt +13.8° is nearly as good). Its worst peak
# slip ratio over the 256 samples is 0.603, and it costs 28 % in nominal slip: 0.4377 against
# sin 20° = 0.3420. The nominal optimum is not robust: 20° − 1° leaves holding, and its ψ = 0
# axes make the exact drive ill-conditioned, so over the same box its median peak slip ratio
# is 3.2 and its p95 40, where the robust optimum's are 0.480 and 0.554 (`spheredrive
# tolerance`, 1000 samples; docs/models.md, "Tolerances and robust design").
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
  solver: {method: particle-swarm, iterations: 30, population: 16, restarts: 2, seed: 1}
