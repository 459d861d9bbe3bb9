name: braked-campaign
description: The plug-in controller braked_gradient_2d on 3 generated convex worlds.
robot:
  radius: 0.2
simulation:
  t_max: 60.0
  dt: 0.02
worlds:
  - name: mixed
    kind: convex_2d
    count: 3
    seed: 0
    params: {n_obstacles: 4, extent: 6.0, shapes: [disk, box]}
    starts: {per_world: 2, clearance: 0.5, min_distance: 2.0}
controllers:
  - type: braked_gradient_2d
    params: {gain: 0.5, brake: 0.3}
