# The paper's Pattern IV (rollers at 30° holding angle) driven by explicit roller speeds,
# as read from the roller encoders, instead of by a wanted motion: one row per sample,
# one column per roller (m/s). This is forward kinematics as in the paper: speeds in,
# sphere rotation, travel velocity and slip out. The first row is the paper's input at
# φ = 0° (sin 240°, sin 120°, sin 0°), the last is equal speeds on all three rollers
# (a pure spin command for ψ = 0 rollers, which they cannot produce: it all becomes slip).
name: Pattern IV from measured roller speeds
sphere: {radius: 0.1}
commands:
  roller_speeds:
    - [-0.8660254037844386, 0.8660254037844387, 0.0]
    - [0.5, -0.5, 0.0]
    - [0.25, 0.25, -0.5]
    - [0.3, 0.3, 0.3]
layout:
  symmetric: {count: 3, azimuth: 30, elevation: 30, tilt: 0}
