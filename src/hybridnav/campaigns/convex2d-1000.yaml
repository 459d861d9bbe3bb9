name: convex2d-1000
description: >-
  The comparison of issue 6 on generated 2D convex worlds (≥ 1,000 runs per controller):
  the chapter-3 hybrid controller, the artificial potential field and the
  separating-hyperplane planner from 1,000 random starts over 100 worlds of 8 mixed
  convex obstacles (disks, ellipses, polygons, boxes); the hybrid controller, the
  potential field and the navigation function from 1,000 random starts over 100
  disk-only worlds inside the disk B(0, 14.6) (the navigation function needs a sphere
  world); and, for the stall maps, every controller from a 20 × 20 grid of starts over
  one world of each kind.
robot:
  radius: 0.2
simulation:
  t_max: 150.0
  dt: 0.01
  goal_tolerance: 0.05
worlds:
  - name: mixed
    kind: convex_2d
    count: 100
    seed: 0
    params: &mixed
      n_obstacles: 8
      extent: 10.0
      size: [0.5, 2.0]
      min_separation: 1.5
      target_clearance: 1.0
      shapes: [disk, ellipse, polygon, box]
    starts: &random {per_world: 10, clearance: 0.5, min_distance: 2.0}
  - name: disks
    kind: convex_2d
    count: 100
    seed: 1000000
    params: &disks
      n_obstacles: 8
      extent: 10.0
      size: [0.5, 2.0]
      min_separation: 1.5
      target_clearance: 1.0
      shapes: [disk]
    starts: *random
  - name: mixed-map
    kind: convex_2d
    role: map
    count: 1
    seed: 2000000
    params: *mixed
    starts: &grid {grid: 20, clearance: 0.3, min_distance: 1.0}
  - name: disks-map
    kind: convex_2d
    role: map
    count: 1
    seed: 2000004
    params: *disks
    starts: *grid
controllers:
  - type: hybrid_convex_2d
    expect_reached: true
  - type: apf
  - type: separating_hyperplane
    worlds: [mixed, mixed-map, disks-map]
  - type: navigation_function
    # κ = 8: the default κ = 4 is too small for 8 obstacles (spurious minima, see
    # docs/campaign-format.md); the workspace disk holds every dilated obstacle and start
    params:
      kappa: 8.0
      workspace_disk: {center: [0.0, 0.0], radius: 14.6}
    worlds: [disks, disks-map]
