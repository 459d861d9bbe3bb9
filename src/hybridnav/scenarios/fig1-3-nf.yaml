# Thesis Fig. 1.3 (chapter 1): the Koditschek–Rimon navigation function (1.1) of a sphere
# world, u = −k∇φ (SPEC §4), with κ = 10, large enough for this world: from every start
# the robot reaches the target, except from (0, 8), on the line through the target and
# the centre of O_1.  There the field is symmetric, the robot slides down the line to the
# saddle point of φ behind O_1 and stalls: the set of starts that fail has measure zero
# but is not empty (almost global convergence).  The world is symmetric about x = 0;
# the outer boundary is the disk B((0, 1), 9.5) (controller.workspace_disk).
name: fig1-3-nf
description: >-
  Fig. 1.3: a navigation function (κ = 10) in a sphere world of 5 disks; it reaches the
  target from 7 starts and stalls at the saddle behind O_1 from the start on its axis.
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
  type: navigation_function
  safety_margin: 0.1
  kappa: 10.0
  workspace_disk: {center: [0.0, 1.0], radius: 9.5}
  # gain: per start, so that the speed at the start is 0.2‖x(0)‖ (the default)
sensing:
  type: map
simulation:
  t_max: 300.0
  dt: 0.01
  goal_tolerance: 0.05
