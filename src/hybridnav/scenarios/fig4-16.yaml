# Chapter 4, first simulation (Fig. 4.16 of the thesis), sensor-based
# (a 360° LiDAR, Rs = 3 m, 1° between beams, as in the thesis): an unbounded world with
# 3 non-convex obstacles; the robot (r = 0.3 m) starts at (-16, 4) and the target is the
# origin.  The geometry is thesis-like (the thesis gives no coordinates): O1 is a C open
# towards the start, a trap for a potential field; O2 is a staircase 1.5 m from O1, so
# the reshaping M(O_W, 0.8) fuses the two (their gap is narrower than 2α), and the robot
# moves round O1 and O2 as one modified obstacle; O3 has a slot 0.8 m wide that the
# reshaping fills — the robot's centre would fit in it (0.8 > 2ra), but in the slot the
# projection onto the obstacle is not unique.  The robot lands 4 times (hit points
# h1..h4, each closer to the target than the one before, Theorem 4.1).
name: fig4-16
description: >-
  Fig. 4.16 (LiDAR, Rs = 3 m, 1°): a robot of radius 0.3 m from (-16, 4) past 3 non-convex
  obstacles reshaped with α = 0.8 (a C-shaped trap, a staircase fused with it, a slotted
  block), 4 hit points.
dimension: 2
target: [0.0, 0.0]
robot:
  radius: 0.3
  start: [-16.0, 4.0]
obstacles:
  - polygon: [[-13.0, 0.5], [-9.5, 0.5], [-9.5, 6.5], [-13.0, 6.5], [-13.0, 5.0], [-10.7, 5.0], [-10.7, 2.0], [-13.0, 2.0]]
  - polygon: [[-8.0, 6.0], [-6.0, 6.0], [-6.0, 4.8], [-4.3, 4.8], [-4.3, 2.5], [-6.0, 2.5], [-6.0, 4.0], [-8.0, 4.0]]
  - polygon: [[-2.6, 0.6], [-0.8, 0.6], [-0.8, 2.4], [-1.2, 2.4], [-1.2, 1.2], [-2.0, 1.2], [-2.0, 2.4], [-2.6, 2.4]]
controller:
  type: hybrid_nonconvex_2d
  safety_margin: 0.1
  alpha: 0.8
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
  t_max: 300.0
  dt: 0.01
  goal_tolerance: 0.05
