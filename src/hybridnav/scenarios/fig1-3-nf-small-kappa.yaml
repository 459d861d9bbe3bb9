# The world and starts of fig1-3-nf with κ = 3: too small for this world, φ has local
# minima near the outer boundary and the robot stalls there from most starts (the
# effect of κ that the thesis's Fig. 1.2 shows on the contours of φ).
name: fig1-3-nf-small-kappa
description: >-
  The sphere world of Fig. 1.3 with κ = 3, too small: the navigation function has
  spurious minima and the robot stalls at them from most starts.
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
  kappa: 3.0
  workspace_disk: {center: [0.0, 1.0], radius: 9.5}
sensing:
  type: map
simulation:
  t_max: 300.0
  dt: 0.01
  goal_tolerance: 0.05
