sphere: {radius: 0.1}
design: {symmetric: {count: 3, elevation: [20, 60]}, constraints: {holding: [20, 60]}, tolerances: {elevation: 25}, robust: {samples: 0, statistic: p90}}
