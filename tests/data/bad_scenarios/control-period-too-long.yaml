# expect: simulation.control_rate
# (10 Hz lets the robot cross the γa layer within one control period)
robot:
  radius: 0.2
  start: [-10.0, 0.0]
obstacles:
  - disk: {center: [-5.0, 0.0], radius: 1.5}
controller:
  type: hybrid_convex_2d
  safety_margin: 0.1
simulation:
  dt: 0.01
  control_rate: 10
