name: braked
description: The plug-in controller braked_gradient_2d past one disk that does not block it.
target: [0.0, 0.0]
robot:
  radius: 0.2
  start: [4.0, 0.0]
obstacles:
  - disk: {center: [2.0, 1.0], radius: 0.6}
controller:
  type: braked_gradient_2d
  gain: 0.5
  brake: 0.4
simulation:
  t_max: 60.0
  dt: 0.01
