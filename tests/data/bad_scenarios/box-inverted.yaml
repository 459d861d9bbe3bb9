# expect: obstacles[0].box.max
robot:
  radius: 0.2
  start: [-10.0, 0.0]
obstacles:
  - box: {min: [-4.0, -1.0], max: [-6.0, 1.0]}
controller:
  type: hybrid_convex_2d
  safety_margin: 0.1
