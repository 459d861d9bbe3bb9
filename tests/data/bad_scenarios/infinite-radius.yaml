# expect: obstacles[0].disk.radius
robot:
  radius: 0.2
  start: [-10.0, 0.0]
obstacles:
  - disk: {center: [-5.0, 0.0], radius: .inf}
controller:
  type: hybrid_convex_2d
  safety_margin: 0.1
