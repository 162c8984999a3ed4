sphere: {radius: 0.1}
layout: {symmetric: {count: 3, elevation: 20}}
tolerances: {elevation: -1, tilt: .nan, azimuth: 120, weight: 1.5, radius: 1, distribution: gaussian}
