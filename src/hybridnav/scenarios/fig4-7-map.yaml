# Chapter 4, Fig. 4.7 (Remark 4.4), map-based: three obstacles O1 (an L), O2 (a box) and
# O3 (a disk) closer to each other than 2α = 1.6 m across parallel faces, so the
# reshaping M(O_W, 0.8) fuses them into one connected modified obstacle, whose boundary
# a virtual ring of radius α rolled on them traces (`hybridnav reproduce chapter4` draws
# the ring).  The robot (r = 0.3 m) lands on O1 and moves round the three as one.
name: fig4-7-map
description: >-
  Fig. 4.7 (map-based): an L, a box and a disk closer than 2α fused by the reshaping
  (α = 0.8) into one modified obstacle; a robot of radius 0.3 m moves round it.
dimension: 2
target: [0.0, 0.0]
robot:
  radius: 0.3
  start: [-9.0, 1.8]
obstacles:
  - polygon: [[-6.0, -1.0], [-3.0, -1.0], [-3.0, 0.0], [-5.0, 0.0], [-5.0, 3.0], [-6.0, 3.0]]
  - box: {min: [-4.1, 1.0], max: [-2.5, 3.0]}
  - disk: {center: [-1.2, 2.2], radius: 0.6}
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
