# Chapter 4, §4.7.1 (Fig. 4.20 of the thesis) as a kinematic simulation: a Turtlebot3
# Burger — a unicycle (4.43), r = 0.105 m, νmax = 0.15 m/s, ωmax = 2.84 rad/s — driven by
# the sensor-based chapter-4 controller through the band-keeping field v_d (4.44)–(4.46)
# and the velocity mapping (4.47)–(4.48), with the thesis's settings: rs = 0.03,
# α = 0.3, gains κs = κr = κν = κω = 1, a 360° LiDAR with Rs = 1 m, 1° between beams and
# σ = 0.01 m, read at its 5 Hz scan rate (the sampled-data time model).
# The world is thesis-like (the thesis gives no coordinates): O1, an L whose concave
# corner faces the target, stands across the straight path; O2, a box 0.35 m above it —
# closer than 2α = 0.6, so the reshaping fuses them and the virtual ring spans the gap
# with several intersections (Fig. 4.20c); the robot lands on O1 (Fig. 4.20b), circles
# clockwise round O1 and O2, leaves inside the ‖h‖ − ε circle and reaches the origin
# (Fig. 4.20d).  Deviations from the thesis's numbers: ε = 0.12, not 0.15 — Lemma 4.5
# bounds ε by ε_h = √(d(0, O^M)² − ra²) − (d(0, O^M) − ra) < ra = 0.135 for any world;
# γ = 0.16 and γs = 0.12 (the thesis gives neither): with the Burger's turn rate at 5 Hz
# a thinner landing layer lets the robot's body reach the obstacle after a landing
# (`hybridnav check` refuses it; see docs/scenario-format.md, model: unicycle).
name: fig4-20-kinematic
description: >-
  Fig. 4.20 (§4.7.1), kinematic: a Turtlebot3 Burger unicycle (r = 0.105 m, 0.15 m/s,
  2.84 rad/s) with a 1 m, 1°, σ = 0.01 LiDAR at 5 Hz past a non-convex L fused with a
  box (rs = 0.03, α = 0.3, gains 1), band-keeping field (4.44) and mapping (4.47)–(4.48).
dimension: 2
target: [0.0, 0.0]
robot:
  radius: 0.105
  start: [-3.2, 0.5]
  model: unicycle
  heading_deg: 0.0
  max_speed: 0.15
  max_turn_rate: 2.84
  kappa_nu: 1.0
  kappa_omega: 1.0
obstacles:
  - polygon: [[-1.8, -0.9], [-0.9, -0.9], [-0.9, -0.6], [-1.5, -0.6], [-1.5, 0.9], [-1.8, 0.9]]
  - box: {min: [-1.8, 1.25], max: [-1.0, 1.6]}
controller:
  type: hybrid_nonconvex_2d
  safety_margin: 0.03
  alpha: 0.3
  gamma: 0.16
  gamma_s: 0.12
  kappa_s: 1.0
  kappa_r: 1.0
  epsilon: 0.12
sensing:
  type: lidar
  range: 1.0
  resolution_deg: 1.0
  noise_std: 0.01
  seed: 0
simulation:
  t_max: 90.0
  dt: 0.01
  control_rate: 5.0
  goal_tolerance: 0.05
