# expect: (top level)
- robot: {radius: 0.2, start: [-10, 0]}
- controller: {type: hybrid_convex_2d}
