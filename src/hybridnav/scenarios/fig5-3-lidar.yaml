# The fig5-3 world sensed by a simulated 3D range sensor (Algorithm 5): Rs = 1 m as in
# §5.7, a 4° x 4° beam grid, a point cloud and a control update at 25 Hz.
# Chapter 5, first simulation (Fig. 5.3): one 3D convex obstacle between the robot and
# the target at the origin; r = 0.15 m, rs = 0.1 m, γ = 0.4 m, ε = 0.1 m, κs = 1,
# κr = 0.5.  The
# polytope is thesis-like (a skewed prism), not the thesis's exact shape.
name: fig5-3-lidar
description: >-
  Fig. 5.3: a robot of radius 0.15 m from (-6, 0.4, 0.3) past one convex polytope to
  the origin, from a 3D range sensor (Rs = 1 m, 4° x 4°, 25 Hz).
dimension: 3
robot:
  max_speed: 1.0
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
