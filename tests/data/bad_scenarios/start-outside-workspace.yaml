# expect: robot.start
robot:
  radius: 0.2
  start: [-30.0, 0.0]
workspace:
  box: {min: [-25.0, -10.0], max: [5.0, 10.0]}
obstacles:
  - disk: {center: [-5.0, 0.0], radius: 1.5}
controller:
  type: hybrid_convex_2d
  safety_margin: 0.1
