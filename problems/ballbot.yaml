# A ball-balancing robot (ballbot): three omniwheels press on the lower hemisphere of the
# ball at 45° below the equator, 120° apart. Each wheel drives the ball tangentially (tilt
# 90°: the wheel axis η points "north", so the drive direction e = q̂ × η is horizontal, and a
# positive speed moves the wheel surface along −X_i, "west": clockwise seen from above). Its
# passive rollers let the ball slide freely along the wheel axis, so an omni contact only has
# friction in its drive direction. Any three wheel speeds are slip-free here (no-slip input
# space of dimension 3), which is why ballbots use omniwheels.
name: Ballbot, three omniwheels at 45 degrees
sphere: {radius: 0.11}          # m
model: {slip: least-squares, drive: tangent}
commands:
  speed: 0.5                    # m/s
  spin: 0.0
  headings: {from: 0, to: 360, count: 72}
layout:
  symmetric: {count: 3, azimuth: 0, elevation: -45, tilt: 90, kind: omni}
