# expect: controller.max_jumps
robot:
  radius: 0.2
  start: [-10.0, 0.0]
obstacles:
  - disk: {center: [-5.0, 0.0], radius: 1.5}
controller:
  type: hybrid_convex_2d
  safety_margin: 0.1
  max_jumps: 100.5
