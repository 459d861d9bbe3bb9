# The fig5-6 world sensed by a simulated 3D range sensor (Algorithm 5): Rs = 1 m as in
# §5.7, a 4° x 4° beam grid, a point cloud and a control update at 25 Hz.
# Chapter 5, sphere world (Figs. 5.6 and 5.7, §5.5): two spherical obstacles, a point
# robot from 8 starts, rs = 0.15 m, γ = 0.15 m, κs = κr = 0.5, ε = 0.05 m, with the
# sphere-world law v_s = R(a)xπ (5.27): ‖x‖ never increases (Theorem 5.2 iv), which the
# -norm.png shows (Fig. 5.7 right).  γs = 0.1 m and γa = 0.05 m are set so that the
# thesis's ε = 0.05 m satisfies ε ≤ γs/2 (SPEC §3); the thesis does not give them.
name: fig5-6-lidar
description: >-
  Figs. 5.6-5.7: a point robot from 8 starts in a world of two spheres, with the
  sphere-world controller, sensed by a 3D range sensor (Rs = 1 m, 4° x 4°, 25 Hz).
dimension: 3
robot:
  max_speed: 1.0
  radius: 0.0
  starts:
    - [-5.0, 0.1, 0.0]
    - [-4.0, 2.5, 1.0]
    - [-4.0, -2.0, -1.5]
    - [-3.5, 0.3, 2.8]
    - [4.5, 0.0, 0.2]
    - [3.5, 2.5, -1.0]
    - [3.8, -2.2, 1.5]
    - [0.5, 0.2, -4.5]
obstacles:
  - sphere: {center: [-2.5, 0.0, 0.0], radius: 1.0}
  - sphere: {center: [2.2, 0.3, -0.2], radius: 1.2}
controller:
  type: hybrid_sphere_3d
  safety_margin: 0.15
  gamma: 0.15
  gamma_s: 0.1
  gamma_a: 0.05
  epsilon: 0.05
  kappa_s: 0.5
  kappa_r: 0.5
sensing:
  type: lidar
  range: 1.0
  resolution_deg: 4.0
  elevation_resolution_deg: 4.0
simulation:
  t_max: 200.0
  dt: 0.01
  control_rate: 25.0
  goal_tolerance: 0.05
