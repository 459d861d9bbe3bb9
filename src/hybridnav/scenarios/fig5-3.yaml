# Chapter 5, first simulation (Fig. 5.3): one 3D convex obstacle between the robot and
# the target at the origin; r = 0.15 m, rs = 0.1 m, γ = 0.4 m, ε = 0.1 m, κs = 1,
# κr = 0.5.  The thesis senses with Rs = 1 m; this file uses the exact map.  The
# polytope is thesis-like (a skewed prism), not the thesis's exact shape.
name: fig5-3
description: >-
  Fig. 5.3: a robot of radius 0.15 m from (-6, 0.4, 0.3) past one convex polytope to
  the origin (chapter 5, map-based).
dimension: 3
robot:
  radius: 0.15
  start: [-6.0, 0.4, 0.3]
obstacles:
  - polytope:
      vertices:
        - [-3.6, -1.2, -1.0]
        - [-3.2, 1.3, -1.1]
        - [-2.4, -1.0, 1.2]
        - [-2.1, 1.1, 0.9]
        - [-3.9, 0.1, 1.3]
        - [-2.5, 0.0, -1.4]
        - [-1.9, -0.2, 0.1]
        - [-4.0, -0.3, 0.0]
controller:
  type: hybrid_convex_3d
  safety_margin: 0.1
  gamma: 0.4
  epsilon: 0.1
  kappa_s: 1.0
  kappa_r: 0.5
simulation:
  t_max: 200.0
  dt: 0.01
  goal_tolerance: 0.05
