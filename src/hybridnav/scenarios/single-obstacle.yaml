# The smallest example: one disk between the start and the target.
name: single-obstacle
description: >-
  The smallest example: one disk between the start (-10, 0) and the target at the
  origin (chapter 3, map-based).
robot:
  radius: 0.2
  start: [-10.0, 0.0]
obstacles:
  - disk: {center: [-5.0, 0.0], radius: 1.5}
controller:
  type: hybrid_convex_2d
  safety_margin: 0.1
  gamma: 0.3
  kappa: 0.5
