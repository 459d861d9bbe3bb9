name: cert-ch4-lidar-unicycle-200
description: >-
  Certification: the chapter-4 controller driving a Turtlebot3 Burger unicycle with the
  Fig. 4.20 settings (r 0.105, rs 0.03, α 0.3, γ 0.16, γs 0.12, ε 0.12, gains 1, 0.15
  m/s, 2.84 rad/s) from a LiDAR (1 m at 1°, σ 0.01 m, 1 % dropped beams, 5 Hz), a random
  heading per start, on generated non-convex worlds scaled to it, from blocked starts;
  200 generated worlds, one start each (the first 200 of cert-ch4-lidar-unicycle: its
  rows are a prefix of that campaign's). Each row carries a verdict per theorem claim
  (docs/campaign-format.md, Verdicts); every violating run is written as a runnable
  scenario in violations/.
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
  - name: nonconvex
    kind: nonconvex_2d
    count: 200
    seed: 0
    # target_clearance 1.0: d(0, M(O_W, α)) ≥ 0.7, so ε = 0.12 ≤ ε_h (Lemma 4.5)
    params: {alpha: 0.3, ra: 0.135, n_obstacles: 6, extent: 3.0, size: [0.4, 0.9],
             target_clearance: 1.0}
    # clearance 0.4 beyond the radius: d(x0, M(O_W, α)) ≥ 0.505 − α ≥ ra;
    # blocked_within ra: the straight path meets D_ra(O_W), every run has to avoid
    starts: {per_world: 1, clearance: 0.4, min_distance: 1.0, blocked_within: 0.135}
controllers:
  - type: hybrid_nonconvex_2d
    expect_verdicts: true
    safety_margin: 0.03
    params: {alpha: 0.3, gamma: 0.16, gamma_s: 0.12, epsilon: 0.12, kappa_s: 1.0,
             kappa_r: 1.0}
