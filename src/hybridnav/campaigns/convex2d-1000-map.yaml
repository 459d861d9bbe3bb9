name: convex2d-1000-map
description: >-
  The stall map of convex2d-1000: a 20 × 20 grid of starts over the world of its
  `mixed` group where the baselines failed most often (world 12, seed 12: the potential
  field and the separating hyperplanes each stalled from 3 of its 10 random starts), for
  the chapter-3 hybrid controller, the artificial potential field and the
  separating-hyperplane planner. Same robot, simulation and world parameters as
  convex2d-1000, so the world is the same one.
robot:
  radius: 0.2
simulation:
  t_max: 150.0
  dt: 0.01
  goal_tolerance: 0.05
worlds:
  - name: mixed-12
    kind: convex_2d
    role: map
    count: 1
    seed: 12        # world 12 of convex2d-1000's `mixed` group (seed 0 + 12)
    params:
      n_obstacles: 8
      extent: 10.0
      size: [0.5, 2.0]
      min_separation: 1.5
      target_clearance: 1.0
      shapes: [disk, ellipse, polygon, box]
    starts: {grid: 20, clearance: 0.3, min_distance: 1.0}
controllers:
  - type: hybrid_convex_2d
    expect_reached: true
  - type: apf
  - type: separating_hyperplane
