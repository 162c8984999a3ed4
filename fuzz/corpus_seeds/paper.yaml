# The paper's three-roller simulation (Forward Kinematic of a Sphere Considering Slipping
# and Motion Analysis in Three Rollers, §3): constraint rollers at azimuths 30°, 150°, 270°
# with axis tilt ψ = 0, holding angle θ2 = 0°, 10°, 20°, 30° (Patterns I-IV). The rollers are
# driven with v1 = sin(φ+240°), v2 = sin(φ+120°), v3 = sin φ, which is the `tangent` policy
# for a wanted travel speed of 1 m/s at heading φ, swept over 0°..359° in 1° steps.
name: Paper patterns I-IV
sphere: {radius: 0.1}
model: {slip: least-squares, drive: tangent}
commands:
  speed: 1.0
  spin: 0.0
  headings: {from: 0, to: 360, count: 360}
candidates:
  - {name: I,   symmetric: {count: 3, azimuth: 30, elevation: 0,  tilt: 0}}
  - {name: II,  symmetric: {count: 3, azimuth: 30, elevation: 10, tilt: 0}}
  - {name: III, symmetric: {count: 3, azimuth: 30, elevation: 20, tilt: 0}}
  - {name: IV,  symmetric: {count: 3, azimuth: 30, elevation: 30, tilt: 0}}
