# Chapter 3, first simulation (Fig. 3.6 of the thesis), map-based: a robot of radius
# 0.3 m goes from (-22, 0) to the target at the origin past 6 convex obstacles, four of
# which block the straight line.  The thesis runs this world with a LiDAR (Rs = 1.5 m,
# 0.5° beams); this file uses the exact map.  The geometry is thesis-like, not the
# thesis's exact figure (its coordinates are not given).
name: fig3-6-map
description: >-
  Fig. 3.6 from a known map: a robot of radius 0.3 m from (-22, 0) to the origin past
  6 convex obstacles (polygons, ellipses, boxes, a disk) in a bounded box workspace.
dimension: 2
target: [0.0, 0.0]
robot:
  radius: 0.3
  start: [-22.0, 0.0]
  model: single_integrator
workspace:
  box: {min: [-25.0, -10.0], max: [5.0, 10.0]}
obstacles:
  - polygon: [[-19.0, -1.5], [-16.5, -2.0], [-15.5, 0.5], [-17.0, 2.5], [-18.8, 1.2]]
  - ellipse: {center: [-11.5, 0.6], semi_axes: [1.8, 2.6], angle_deg: 25}
  - box: {min: [-7.3, -2.5], max: [-5.4, 1.0]}
  - polygon: [[-3.2, -0.2], [-1.8, -1.8], [-1.6, 1.4]]
  - ellipse: {center: [-14.0, -6.0], semi_axes: [2.5, 1.2], angle_deg: -15}
  - disk: {center: [-8.0, 5.5], radius: 1.5}
controller:
  type: hybrid_convex_2d
  safety_margin: 0.1
  gamma: 0.35
  kappa: 0.2
  s: [0.0, -1.0]
sensing:
  type: map
simulation:
  t_max: 600.0
  dt: 0.01
  goal_tolerance: 0.05
