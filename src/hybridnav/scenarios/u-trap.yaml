# A U-shaped trap open away from the target (chapter 4): moving straight to the target
# from the starts leads into the U, against its back wall.  A potential field stalls
# there — the attraction of the target and the repulsion of the back wall cancel at a
# spurious stable equilibrium (Koditschek 1987) — while the hybrid controller of chapter 4
# lands on the back wall, follows the modified obstacle clockwise out of the U and round
# it, and leaves once it is ε closer to the target than the hit point.  The reshaping
# (α = 0.8) rounds the U's inner corners; the opening (3.6 m) is wider than 2α, so it
# stays open.  `hybridnav reproduce chapter4` draws the two side by side.
name: u-trap
description: >-
  A U-shaped trap open away from the target: a potential field stalls against the back
  wall, the chapter-4 hybrid controller (α = 0.8) leaves the U and reaches the target
  from 4 starts.
dimension: 2
target: [0.0, 0.0]
robot:
  radius: 0.3
  starts:
    - [-8.0, 0.0]
    - [-6.0, 1.2]
    - [-9.0, 3.0]
    - [-7.0, -1.6]
obstacles:
  - polygon: [[-5.0, -2.5], [-1.5, -2.5], [-1.5, 2.5], [-5.0, 2.5], [-5.0, 1.8], [-2.2, 1.8], [-2.2, -1.8], [-5.0, -1.8]]
controller:
  type: hybrid_nonconvex_2d
  safety_margin: 0.1
  alpha: 0.8
  kappa_s: 0.5
  kappa_r: 2.0
  epsilon: 0.1
sensing:
  type: map
simulation:
  t_max: 120.0
  dt: 0.01
  goal_tolerance: 0.05
