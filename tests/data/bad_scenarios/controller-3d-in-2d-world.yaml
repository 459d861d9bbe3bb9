# expect: controller.type
robot:
  radius: 0.2
  start: [-10.0, 0.0]
obstacles:
  - disk: {center: [-5.0, 0.0], radius: 1.5}
controller:
  type: hybrid_convex_3d
  safety_margin: 0.1
