# Thesis Fig. 1.1 (chapter 1): Khatib's artificial potential field, u = −∇(U_att + U_rep)
# (SPEC §4), in a U-shaped trap of three boxes that opens away from the target.  From
# the right of the U the field brings the robot round the arm to the target (Fig. 1.1
# left); from inside the U the attraction is balanced by the repulsion of the bottom
# wall and the robot stalls there, at a stable equilibrium that is not the target
# (Fig. 1.1 right).  The boxes are 1 m apart, so the same world satisfies Assumption 3.1
# for the chapter-3 controller: fig1-1-hybrid runs it from the same starts.
name: fig1-1-apf
description: >-
  Fig. 1.1: a potential field (Khatib) reaches the target from the right of a U-shaped
  trap and stalls inside it, at the bottom wall (map-based).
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
  type: apf
  safety_margin: 0.1
  # k_att = 0.2, rho0 = max(2ra, 0.5) = 0.6 and k_rep from the start: the defaults
sensing:
  type: map
simulation:
  t_max: 200.0
  dt: 0.01
  goal_tolerance: 0.05
