sphere: {radius: 0.1}
layout: {rollers: [{azimuth: 0, elevation: 30, tolerances: {tilt: 1}}, {azimuth: 120, elevation: 30}]}
tolerances: {elevation: 1, common: true}
