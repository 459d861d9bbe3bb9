name: convex2d-small
description: >-
  A small campaign for a first look (about 150 runs, a minute on one core): the
  chapter-3 hybrid controller and the baselines from 40 random starts over 4 mixed
  convex worlds, and a 10 × 10 grid of starts over one disk world for the stall map
  (the navigation function only there: it needs a sphere world).
robot:
  radius: 0.2
simulation:
  t_max: 150.0
  dt: 0.01
worlds:
  - name: mixed
    kind: convex_2d
    count: 4
    seed: 0
    params: {n_obstacles: 8, extent: 10.0, shapes: [disk, ellipse, polygon, box]}
    starts: {per_world: 10, clearance: 0.5, min_distance: 2.0}
  - name: disks-map
    kind: convex_2d
    role: map
    count: 1
    seed: 2000000
    params: {n_obstacles: 8, extent: 8.0, size: [0.8, 2.0], shapes: [disk]}
    starts: {grid: 10, clearance: 0.3, min_distance: 1.0}
controllers:
  - type: hybrid_convex_2d
    expect_reached: true
  - type: apf
  - type: separating_hyperplane
  - type: navigation_function
    params:
      kappa: 8.0
      workspace_disk: {center: [0.0, 0.0], radius: 12.0}
    worlds: [disks-map]
