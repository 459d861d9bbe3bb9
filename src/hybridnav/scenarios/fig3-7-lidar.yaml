# Chapter 3, sensor-based: the 14 starts of fig3-7 with the obstacles seen only through a
# 360° LiDAR (Rs = 1.5 m, 0.5° between beams, noiseless), as in §3.6 where all the
# chapter's simulations use the sensor.  Sampled at 20 Hz with u held in between;
# robot.max_speed bounds the speed so one period moves at most 5 cm.
name: fig3-7-lidar
description: >-
  Fig. 3.7 from a LiDAR: a point robot from 14 starts among 8 convex obstacles,
  sensing them with a 360° scan (Rs = 1.5 m, 0.5°) at 20 Hz.
dimension: 2
target: [0.0, 0.0]
robot:
  radius: 0.0
  max_speed: 1.0
  starts:
    - [-12.0, 4.2]
    - [-10.5, 8.5]
    - [-4.0, 11.0]
    - [1.5, 11.5]
    - [10.5, 10.0]
    - [11.5, 2.0]
    - [11.0, -6.0]
    - [6.0, -11.0]
    - [-1.0, -11.5]
    - [-11.5, -7.0]
    - [-6.5, 1.0]
    - [5.5, 5.0]
    - [2.5, -7.5]
    - [-3.5, -3.0]
obstacles:
  - disk: {center: [3.5, 2.5], radius: 1.2}
  - ellipse: {center: [-4.5, 4.5], semi_axes: [2.4, 1.1], angle_deg: 30}
  - polygon: [[-1.5, -5.5], [2.0, -6.0], [0.5, -3.0]]
  - box: {min: [5.5, -5.5], max: [8.5, -2.5]}
  - polygon: [[-9.5, -5.5], [-7.0, -6.5], [-5.5, -4.5], [-7.0, -2.5], [-9.0, -3.0]]
  - disk: {center: [1.0, 8.0], radius: 1.3}
  - ellipse: {center: [8.0, 6.5], semi_axes: [1.4, 2.6], angle_deg: -20}
  - box: {min: [-11.0, 1.5], max: [-9.5, 5.5]}
controller:
  type: hybrid_convex_2d
  safety_margin: 0.15
  gamma: 0.5
  kappa: 0.2
  # s is left out: for each start the default rule picks s = ν_{-1}(x(0)/‖x(0)‖), so
  # that the start lies on the half-line L≥(0, ν_1(s)), as in the thesis.
sensing:
  type: lidar
  range: 1.5
  resolution_deg: 0.5
  noise_std: 0.0
  seed: 0
simulation:
  t_max: 600.0
  dt: 0.01
  control_rate: 20.0
  goal_tolerance: 0.05
