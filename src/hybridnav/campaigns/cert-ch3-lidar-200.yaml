name: cert-ch3-lidar-200
description: >-
  Certification: the chapter-3 controller with the Fig. 3.8 settings from a LiDAR (1.5 m
  at 0.5°, σ 0.05 m, 1 % dropped beams, 20 Hz, 1 m/s) on the worlds of cert-ch3-map; 200
  generated worlds, one start each (the first 200 of cert-ch3-lidar: its rows are a
  prefix of that campaign's). Each row carries a verdict per theorem claim
  (docs/campaign-format.md, Verdicts); every violating run is written as a runnable
  scenario in violations/.
robot:
  radius: 0.3
  max_speed: 1.0
sensing:
  type: lidar
  range: 1.5
  resolution_deg: 0.5
  noise_std: 0.05
  dropout: 0.01
  seed: 0
simulation:
  t_max: 200.0
  dt: 0.01
  control_rate: 20.0
worlds:
  - name: convex
    kind: convex_2d
    count: 200
    seed: 0
    # min_separation 2.0 > 2(ra + γ) keeps Assumption 3.1 with r̄s − rs > γ
    params: {n_obstacles: 8, extent: 10.0, size: [0.5, 2.0], min_separation: 2.0,
             target_clearance: 1.0, shapes: [disk, ellipse, polygon, box]}
    # blocked_within ra: the straight path to the target meets D_ra(O_W), so every run
    # has to avoid an obstacle
    starts: {per_world: 1, clearance: 0.5, min_distance: 2.0, blocked_within: 0.4}
controllers:
  - type: hybrid_convex_2d
    expect_verdicts: true
    safety_margin: 0.1
    params: {gamma: 0.35, gamma_s: 0.2, gamma_a: 0.11, kappa: 0.2}
