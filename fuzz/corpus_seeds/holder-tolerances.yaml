sphere: {radius: 0.1}
model: {slip: least-squares, drive: exact}
commands: {speed: 1.0, headings: all}
layout:
  rollers:
    - {azimuth: 30, elevation: 22}
    - {azimuth: 150, elevation: 22, tolerances: {elevation: 0.5, weight: 0.1}}
    - {azimuth: 270, elevation: 22}
tolerances: {azimuth: 1, elevation: 1, tilt: 2, weight: 0.2, radius: 0.01, distribution: normal}
