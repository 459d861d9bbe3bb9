# expect: obstacles[0]
robot:
  radius: 0.2
  start: [-10.0, 0.0]
obstacles:
  - polygon: [[-6.0, -2.0], [-4.0, -2.0], [-5.0, 0.0], [-4.0, 2.0], [-6.0, 2.0]]
controller:
  type: hybrid_convex_2d
  safety_margin: 0.1
