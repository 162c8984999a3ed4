# A four-roller ball holder: four constraint rollers on the upper hemisphere at a 30°
# holding angle, square around the vertical, axes tilted 15° so that each roller also
# pulls the ball inwards. The two front rollers (azimuths 45° and 315°) are spring-loaded
# harder, so their friction weight μN is twice that of the rear ones. The sweep shows how
# much each roller slips as the robot carries the ball in every direction at 2 m/s.
name: Four-roller holder, 30 degree holding angle
sphere: {radius: 0.1105}        # RoboCup size-5 ball, m
model: {slip: least-squares, drive: tangent}
commands:
  speed: 2.0
  spin: 0.0
  headings: {from: 0, to: 360, count: 36}
layout:
  rollers:
    - {azimuth: 45,  elevation: 30, tilt: 15, weight: 2.0}
    - {azimuth: 135, elevation: 30, tilt: 15}
    - {azimuth: 225, elevation: 30, tilt: 15}
    - {azimuth: 315, elevation: 30, tilt: 15, weight: 2.0}
