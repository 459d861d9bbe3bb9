# Chapter 4, third simulation (Fig. 4.19 of the thesis), sensor-based: two non-convex
# obstacles O1 (a Γ) and O2 (an L) whose corners face each other across a gap of 1.84 m
# — narrower than 2α = 2 but not fused by the reshaping, so O^M_W has two components
# closer than 2α and Assumption 4.2 fails (between them a point has two closest points).
# A map-based run of this world is refused (Lemma 4.1 needs Assumption 4.2); from a
# LiDAR it is accepted (`require_assumption_4_2` defaults to false with lidar sensing):
# the virtual ring of §4.6.2 keeps the projection unique.  As in the thesis the robot
# (r = 0.3 m) starts at (-6, 3) and senses with a 360° LiDAR, Rs = 3 m, 1° between
# beams, and passes the pair in obstacle-avoidance mode.  The geometry is thesis-like,
# not the thesis's.
name: fig4-19
description: >-
  Fig. 4.19 (LiDAR, Rs = 3 m, 1°): a robot of radius 0.3 m from (-6, 3) between two
  non-convex obstacles closer than 2α = 2 that the reshaping does not fuse (Assumption
  4.2 fails, so only the sensor-based controller accepts the world).
dimension: 2
target: [0.0, 0.0]
robot:
  radius: 0.3
  start: [-6.0, 3.0]
obstacles:
  - polygon: [[-5.0, 0.5], [-4.0, 0.5], [-4.0, 3.4], [-2.0, 3.4], [-2.0, 4.4], [-5.0, 4.4]]
  - polygon: [[-3.2, -2.5], [-0.6, -2.5], [-0.6, 1.6], [-1.6, 1.6], [-1.6, -1.5], [-3.2, -1.5]]
controller:
  type: hybrid_nonconvex_2d
  safety_margin: 0.1
  alpha: 1.0
  kappa_s: 0.5
  kappa_r: 2.0
  epsilon: 0.1
sensing:
  type: lidar
  range: 3.0
  resolution_deg: 1.0
  noise_std: 0.0
  seed: 0
simulation:
  t_max: 200.0
  dt: 0.01
  goal_tolerance: 0.05
