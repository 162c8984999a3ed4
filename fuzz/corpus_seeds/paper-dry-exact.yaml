# The paper's Patterns II-IV under dry (Coulomb) friction with slip-aware inverse kinematics:
# which roller speeds hold each heading at exactly 1 m/s. With ψ = 0 rollers dry friction can
# balance the rollers' sideways friction only if one roller does not slide sideways, so at
# spin 0 most headings are infeasible (see `spheredrive inverse problems/paper-coulomb.yaml`).
# With the spin free, each heading gets the spin at which one roller sticks and the others
# dissipate least. Run `spheredrive inverse problems/paper-dry-exact.yaml`.
name: Paper patterns, dry friction, exact drive
sphere: {radius: 0.1}
model: {slip: coulomb, drive: exact}
commands:
  speed: 1.0
  spin: free
  headings: {from: 0, to: 360, count: 24}
candidates:
  - {name: II,  symmetric: {count: 3, azimuth: 30, elevation: 10, tilt: 0}}
  - {name: III, symmetric: {count: 3, azimuth: 30, elevation: 20, tilt: 0}}
  - {name: IV,  symmetric: {count: 3, azimuth: 30, elevation: 30, tilt: 0}}
