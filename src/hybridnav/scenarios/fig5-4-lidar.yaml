# The fig5-4 world sensed by a simulated 3D range sensor (Algorithm 5): Rs = 1 m as in
# §5.7, a 4° x 4° beam grid, a point cloud and a control update at 25 Hz.
# Chapter 5 (Figs. 5.4 and 5.5): an unbounded workspace with two 3D convex obstacles and
# 8 starts; r = 0.15 m, rs = 0.05 m, γ = 0.2 m, κs = 0.5, κr = 1, ε = 0.05 m.  The
# -distance.png is Fig. 5.5 (the centre stays at least ra from the obstacles).   Thesis-like geometry.
name: fig5-4-lidar
description: >-
  Figs. 5.4-5.5: 8 starts around two 3D convex obstacles (a polytope and an ellipsoid),
  robot radius 0.15 m, from a 3D range sensor (Rs = 1 m, 4° x 4°, 25 Hz).
dimension: 3
robot:
  max_speed: 1.0
  radius: 0.15
  starts:
    - [-6.0, 0.2, 0.1]
    - [-5.0, 3.0, 1.0]
    - [-5.0, -3.0, -1.0]
    - [-4.5, 0.5, 3.0]
    - [-4.5, -0.5, -3.0]
    - [5.0, 0.3, -0.2]
    - [4.0, 3.0, 2.0]
    - [4.5, -2.5, -1.5]
obstacles:
  - polytope:
      vertices:
        - [-3.3, -1.0, -1.0]
        - [-3.3, 1.0, -1.0]
        - [-3.3, -1.0, 1.0]
        - [-3.3, 1.0, 1.0]
        - [-2.0, -0.7, -0.7]
        - [-2.0, 0.7, -0.7]
        - [-2.0, -0.7, 0.7]
        - [-2.0, 0.7, 0.7]
  - ellipsoid: {center: [2.8, 0.0, 0.0], semi_axes: [0.8, 1.4, 1.1]}
controller:
  type: hybrid_convex_3d
  safety_margin: 0.05
  gamma: 0.2
  epsilon: 0.05
  kappa_s: 0.5
  kappa_r: 1.0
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
