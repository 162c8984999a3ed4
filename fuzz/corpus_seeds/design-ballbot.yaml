# Design: a ball-balancing robot with three omniwheels under the ball, 120° apart, driving
# tangentially (tilt 90°). Omniwheels do not slip (their passive rollers take the lateral
# motion), so the question is the zenith angle: at which elevation below the equator is the
# map from wheel speeds to ball rotation isotropic (condition number of K = 1), so that
# travel in every direction and spin cost the same wheel effort? Known answer: tan²θ = 2,
# elevation −54.7356° (zenith angle 35.26° from the bottom).
name: Ballbot zenith angle
sphere: {radius: 0.11}
model: {slip: least-squares, drive: exact}
commands:
  speed: 0.5
  spin: 1.0
  headings: {from: 0, to: 360, count: 36}
design:
  symmetric: {count: 3, azimuth: 0, elevation: [-80, -10], tilt: 90, kind: omni}
  constraints:
    holding: [-80, -10]
  objective: condition
  solver: {method: nelder-mead, iterations: 100, restarts: 4, seed: 1}
