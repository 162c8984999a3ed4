sphere: {radius: 0.1}
design: {symmetric: {count: 3, elevation: [20, 60]}, robust: {samples: 1000001}}
