# expect: obstacles[0].polygon
robot:
  radius: 0.2
  start: [-10.0, 0.0]
obstacles:
  - polygon: [[-5.0, -1.0], [-5.0, 1.0]]
controller:
  type: hybrid_convex_2d
  safety_margin: 0.1
