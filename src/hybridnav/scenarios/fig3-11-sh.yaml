# Thesis Figs. 1.5 (left) and 3.11 (left): the sensor-based separating-hyperplane planner
# among disks, which satisfy its curvature condition [Arslan and Koditschek 2019,
# Assumption 2]: from almost every start (all but the half-lines behind the centre of
# each disk) the robot reaches the target while ‖x‖ strictly decreases [their Theorem 3].
# fig3-11-hybrid runs the chapter-3 controller in the same world from the same LiDAR and
# starts: it arrives too, but may move away from the target while it goes round an
# obstacle, as from (-7.5, -10.5) round O_1 in the thesis.
name: fig3-11-sh
description: >-
  Figs. 1.5 (left) and 3.11 (left): separating hyperplanes from a LiDAR (Rs = 2 m) among
  disks, which satisfy its curvature condition: all 8 starts reach the target, ‖x‖ decreasing.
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
