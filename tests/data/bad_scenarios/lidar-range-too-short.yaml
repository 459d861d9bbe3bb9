# expect: sensing.range
robot:
  radius: 0.2
  start: [-10.0, 0.0]
obstacles:
  - disk: {center: [-5.0, 0.0], radius: 1.5}
controller:
  type: hybrid_convex_2d
  safety_margin: 0.1
sensing:
  type: lidar
  range: 0.5
  resolution_deg: 0.5
