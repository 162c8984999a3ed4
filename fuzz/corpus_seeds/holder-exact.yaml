# Slip-aware inverse kinematics for an irregular three-roller holder: which roller speeds
# make the ball turn exactly as wanted (`exact` drive, the paper's future work), and how much
# it then slips. The spin is left free, so each heading gets the spin that slips least.
# Run `spheredrive inverse problems/holder-exact.yaml`; `simulate` gives the same numbers.
name: Irregular holder, exact drive
sphere: {radius: 0.1105}
model: {slip: least-squares, drive: exact}
commands:
  speed: 1.0
  spin: free
  headings: {from: 0, to: 360, count: 12}
layout:
  rollers:
    - {azimuth: 30,  elevation: 35, tilt: 25}
    - {azimuth: 150, elevation: 20, tilt: -10}
    - {azimuth: 270, elevation: 40, tilt: 40}
