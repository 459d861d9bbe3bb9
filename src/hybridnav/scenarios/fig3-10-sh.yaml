# Thesis Figs. 1.5 (right) and 3.10 (left): the sensor-based separating-hyperplane planner
# (Arslan–Koditschek 2019, SPEC §4) among long flat obstacles, which violate its
# curvature condition.  Each scan is cut into one segment per obstacle; the closest
# return of each segment gives a half-plane of the local free space LF(x), and the robot
# moves towards the projection of the target onto LF(x).  Behind a flat face whose foot
# of the perpendicular from the target lies on the face, that projection is the robot
# itself: ‖x‖ has decreased all the way and the robot stalls (a stable undesired
# equilibrium).  fig3-10-hybrid runs the chapter-3 controller in the same world from the
# same LiDAR and starts.
name: fig3-10-sh
description: >-
  Figs. 1.5 (right) and 3.10 (left): separating hyperplanes from a LiDAR (Rs = 2 m)
  among three long flat obstacles; from 6 of 8 starts the robot stalls at a flat face.
dimension: 2
target: [0.0, 0.0]
robot:
  radius: 0.2
  max_speed: 1.0
  starts:
    - [0.0, 8.0]
    - [-3.5, 7.0]
    - [2.5, 6.5]
    - [9.0, 1.5]
    - [8.5, -3.5]
    - [-6.5, -7.5]
    - [-9.0, -3.0]
    - [1.5, -8.5]
obstacles:
  - box: {min: [-5.0, 2.5], max: [3.0, 3.0]}
  - box: {min: [4.5, -6.0], max: [5.0, 0.5]}
  - polygon: [[-7.0, -2.0], [-2.0, -6.0], [-1.75, -5.69], [-6.75, -1.69]]
controller:
  type: separating_hyperplane
  safety_margin: 0.1
  gain: 0.2
sensing:
  type: lidar
  range: 2.0
  resolution_deg: 1.0
  noise_std: 0.0
  seed: 0
simulation:
  t_max: 300.0
  dt: 0.01
  control_rate: 20.0
  goal_tolerance: 0.05
