# Design: a RoboCup-style dribbler. Two driven constraint rollers touch the ball from the
# upper rear (azimuths 150° and 210°, the robot faces +x); a passive ball-transfer unit
# under the front carries load without friction. Free: each roller's holding angle and
# axis tilt. The ball must roll in every direction at 1.5 m/s without spinning about the
# vertical, with the motors run by the simple `tangent` rule (v_i = −r⟨η_i, ω_d⟩). Two
# rollers cannot impose all three rotations, so the ball slips; find the angles that slip
# least while it still follows the command: at least 80 % of the wanted speed at every
# heading (without that, the optimum "slips" zero by barely moving the ball). Constraints:
# at least 25° of holding angle, rollers at least 30° apart.
# (With `drive: exact` and `spin: free` the optimum slips not at all: the two rollers'
# surface directions become parallel and the ball spins to follow them.)
name: Two-roller dribbler with a passive support
sphere: {radius: 0.1105}
model: {slip: least-squares, drive: tangent}
commands:
  speed: 1.5
  spin: 0
  headings: {from: 0, to: 360, count: 72}
design:
  rollers:
    - {azimuth: 150, elevation: [25, 60], tilt: [-60, 60]}
    - {azimuth: 210, elevation: [25, 60], tilt: [-60, 60]}
    - {azimuth: 0, elevation: -25, kind: support}
  constraints:
    holding: [-30, 60]
    min_separation: 30
    min_transmission: 0.8
  objective: rms-slip
  solver: {method: particle-swarm, iterations: 80, population: 30, restarts: 6, seed: 1}
