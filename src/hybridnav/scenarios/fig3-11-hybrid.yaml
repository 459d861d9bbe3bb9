# Thesis Fig. 3.11 (right): the world, starts and LiDAR of fig3-11-sh with the chapter-3
# hybrid controller: every run reaches the target; in obstacle avoidance ‖x‖ may grow
# (the robot follows the boundary of the obstacle), as from (-7.5, -10.5) round O_1.
name: fig3-11-hybrid
description: >-
  Fig. 3.11 (right): the chapter-3 hybrid controller from a LiDAR (Rs = 2 m) among the
  disks of fig3-11-sh; it reaches the target from all 8 starts, not always getting closer.
dimension: 2
target: [0.0, 0.0]
robot:
  radius: 0.2
  max_speed: 1.0
  starts:
    - [-7.5, -10.5]
    - [0.5, -11.0]
    - [8.0, -9.0]
    - [10.5, 0.5]
    - [8.5, 7.0]
    - [-0.5, 11.0]
    - [-8.5, 6.5]
    - [-10.5, -0.5]
obstacles:
  - disk: {center: [-4.0, -6.5], radius: 2.0}
  - disk: {center: [4.5, 3.5], radius: 1.5}
  - disk: {center: [-5.0, 3.0], radius: 1.4}
  - disk: {center: [5.0, -4.5], radius: 1.2}
  - disk: {center: [0.5, 7.0], radius: 1.0}
controller:
  type: hybrid_convex_2d
  safety_margin: 0.1
  gamma: 0.4
  kappa: 0.2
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
