# expect: robot.model
# a unicycle runs with the 2D hybrid controllers only (§4.7.1), not with a baseline
robot:
  radius: 0.2
  start: [-10.0, 0.0]
  model: unicycle
  heading_deg: 0.0
obstacles:
  - disk: {center: [-5.0, 0.0], radius: 1.5}
controller:
  type: apf
  safety_margin: 0.1
