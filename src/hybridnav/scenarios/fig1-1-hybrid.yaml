# The world and starts of fig1-1-apf with the chapter-3 hybrid controller: from inside
# the U it lands on the bottom wall, follows it round its end and through the 1 m gap
# to the arm, and reaches the target (the comparison of Fig. 1.1).
name: fig1-1-hybrid
description: >-
  The U-shaped trap of Fig. 1.1 with the chapter-3 hybrid controller: it reaches the
  target from both starts, the one where the potential field stalls included.
dimension: 2
target: [0.0, 0.0]
robot:
  radius: 0.2
  starts:
    - [5.5, 4.5]
    - [0.3, 4.5]
obstacles:
  - box: {min: [-2.5, 2.0], max: [2.5, 2.4]}
  - box: {min: [-3.9, 2.0], max: [-3.5, 6.0]}
  - box: {min: [3.5, 2.0], max: [3.9, 6.0]}
controller:
  type: hybrid_convex_2d
  safety_margin: 0.1
  gamma: 0.15
  kappa: 0.2
sensing:
  type: map
simulation:
  t_max: 200.0
  dt: 0.01
  goal_tolerance: 0.05
