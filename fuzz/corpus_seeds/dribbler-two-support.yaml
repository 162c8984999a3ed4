# A RoboCup-style dribbler: two driven constraint rollers on the upper rear of the ball
# (azimuths 150° and 210°, 40° holding angle) with their axes tilted ±20° towards each
# other, and one passive ball-transfer unit under the front of the chassis (support: it
# carries load but exerts no friction). The robot faces +x; the commands are the ball
# motions the dribbler must make while the robot drives: forward, sideways, backwards.
name: Two-roller dribbler with a passive support
sphere: {radius: 0.1105}
model: {slip: least-squares, drive: tangent}
commands:
  speed: 1.5
  spin: 0.0
  headings: [0, 45, 90, 135, 180, 225, 270, 315]
layout:
  rollers:
    - {azimuth: 150, elevation: 40, tilt: 20}
    - {azimuth: 210, elevation: 40, tilt: -20}
    - {azimuth: 0, elevation: -25, kind: support}
