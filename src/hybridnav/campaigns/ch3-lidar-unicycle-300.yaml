name: ch3-lidar-unicycle-300
description: >-
  The chapter-3 controller driving a Turtlebot3-Burger-sized unicycle (r 0.105, rs 0.03,
  0.15 m/s, 2.84 rad/s) from a LiDAR (1 m at 1°, σ 0.01 m, 1 % dropped beams, 5 Hz), a
  random heading per start, on 150 generated worlds of 6 convex obstacles, two blocked
  starts each (docs/sensor-safety.md: the chapter-3 unicycle has the landing rule but not
  chapter 4's approach gate). γ 0.3, γs 0.2, γa 0.1: the landing rule at 5 Hz needs
  γs + rs above the turning distance 0.196 m.
robot:
  radius: 0.105
  model: unicycle
  heading_deg: random
  max_speed: 0.15
  max_turn_rate: 2.84
sensing:
  type: lidar
  range: 1.0
  resolution_deg: 1.0
  noise_std: 0.01
  dropout: 0.01
  seed: 0
simulation:
  t_max: 300.0
  dt: 0.01
  control_rate: 5.0
worlds:
  - name: convex
    kind: convex_2d
    count: 150
    seed: 0
    params: {n_obstacles: 6, extent: 4.0, size: [0.2, 0.6], min_separation: 1.0,
             target_clearance: 0.8, shapes: [disk, ellipse, polygon, box]}
    starts: {per_world: 2, clearance: 0.2, min_distance: 1.0, blocked_within: 0.135}
controllers:
  - type: hybrid_convex_2d
    expect_verdicts: true
    safety_margin: 0.03
    params: {gamma: 0.3, gamma_s: 0.2, gamma_a: 0.1, kappa: 1.0}
