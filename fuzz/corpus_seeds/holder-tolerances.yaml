# How the paper's holder survives the workshop: the nominal optimum of
# problems/design-paper-holder.yaml (holding angle 20°, tilt 0) and the robust optimum of
# problems/design-holder-robust.yaml (21°, tilt −14.3°), each built with its brackets within
# ±1° in azimuth and elevation and ±2° in tilt and its rollers' grip μN within ±20 %.
# Run `spheredrive tolerance problems/holder-tolerances.yaml --out DIR`: the tilted holder's
# peak slip ratio stays below 0.8 over the box, while the untilted one, driven exactly, is
# ill-conditioned (docs/models.md, "Tolerances and robust design").
name: Paper holder under mounting and grip tolerances
sphere: {radius: 0.1}
model: {slip: least-squares, drive: exact}
commands:
  speed: 1.0
  headings: all
candidates:
  - {name: nominal optimum, symmetric: {count: 3, azimuth: 30, elevation: 20, tilt: 0}}
  - {name: robust optimum, symmetric: {count: 3, azimuth: 30, elevation: 21, tilt: -14.276}}
tolerances: {azimuth: 1, elevation: 1, tilt: 2, weight: 0.2}
