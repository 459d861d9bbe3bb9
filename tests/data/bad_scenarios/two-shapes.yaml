# expect: obstacles[0]
robot:
  radius: 0.2
  start: [-10.0, 0.0]
obstacles:
  - disk: {center: [-5.0, 0.0], radius: 1.5}
    box: {min: [2.0, 2.0], max: [3.0, 3.0]}
controller:
  type: hybrid_convex_2d
  safety_margin: 0.1
