# The disks and starts of fig1-3-nf with the chapter-3 hybrid controller (the plane
# outside the disks is its workspace; it needs no outer boundary): it reaches the target
# from every start, the one on the saddle line of the navigation function included.
name: fig1-3-hybrid
description: >-
  The sphere world of Fig. 1.3 with the chapter-3 hybrid controller: the target is
  reached from every start, the navigation function's saddle line included.
dimension: 2
target: [0.0, 0.0]
robot:
  radius: 0.2
  starts:
    - [0.0, 8.0]
    - [1.0, 8.0]
    - [-1.5, 7.5]
    - [-6.0, 5.0]
    - [6.5, 3.5]
    - [-6.5, -4.0]
    - [6.0, -5.5]
    - [0.0, -7.0]
obstacles:
  - disk: {center: [0.0, 4.0], radius: 1.5}
  - disk: {center: [-4.0, 1.0], radius: 1.0}
  - disk: {center: [4.0, 1.0], radius: 1.0}
  - disk: {center: [-3.0, -3.5], radius: 1.2}
  - disk: {center: [3.0, -3.5], radius: 1.2}
controller:
  type: hybrid_convex_2d
  safety_margin: 0.1
  kappa: 0.2
sensing:
  type: map
simulation:
  t_max: 300.0
  dt: 0.01
  goal_tolerance: 0.05
