# Thesis Fig. 3.10 (right): the world, starts and LiDAR of fig3-10-sh with the chapter-3
# hybrid controller (Algorithm 1 from the scan, on-line layers): it goes round every
# flat obstacle and reaches the target from every start.
name: fig3-10-hybrid
description: >-
  Fig. 3.10 (right): the chapter-3 hybrid controller from a LiDAR (Rs = 2 m) among the
  flat obstacles where separating hyperplanes stall; it reaches the target from all 8 starts.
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
