# Chapter 5 (Figs. 5.4 and 5.5): an unbounded workspace with two 3D convex obstacles and
# 8 starts; r = 0.15 m, rs = 0.05 m, γ = 0.2 m, κs = 0.5, κr = 1, ε = 0.05 m.  The
# -distance.png is Fig. 5.5 (the centre stays at least ra from the obstacles).  The
# thesis senses with Rs = 1 m; this file uses the exact map.  Thesis-like geometry.
name: fig5-4
description: >-
  Figs. 5.4-5.5: 8 starts around two 3D convex obstacles (a polytope and an ellipsoid),
  robot radius 0.15 m (chapter 5, map-based).
dimension: 3
robot:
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
simulation:
  t_max: 200.0
  dt: 0.01
  goal_tolerance: 0.05
