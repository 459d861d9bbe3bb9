name: cert-ch4-lidar-200
description: >-
  Certification: the chapter-4 controller with the settings of cert-ch4-map from a LiDAR
  (3 m at 1°, σ 0.01 m, 1 % dropped beams, 10 Hz), single integrator, on the same
  worlds; 200 generated worlds, one start each (the first 200 of cert-ch4-lidar: its
  rows are a prefix of that campaign's). Each row carries a verdict per theorem claim
  (docs/campaign-format.md, Verdicts); every violating run is written as a runnable
  scenario in violations/.
robot:
  radius: 0.3
  max_speed: 0.5
sensing:
  type: lidar
  range: 3.0
  resolution_deg: 1.0
  noise_std: 0.01
  dropout: 0.01
  seed: 0
simulation:
  t_max: 300.0
  dt: 0.01
  control_rate: 10.0
worlds:
  - name: nonconvex
    kind: nonconvex_2d
    count: 200
    seed: 0
    params: {alpha: 0.8, ra: 0.4, n_obstacles: 8, extent: 10.0, size: [1.0, 2.2]}
    # clearance 1.0 beyond the radius from the true obstacles: d(x0, M(O_W, α)) ≥ 1.3 − α
    # ≥ ra; blocked_within ra: the straight path meets D_ra(O_W), every run has to avoid
    starts: {per_world: 1, clearance: 1.0, min_distance: 2.0, blocked_within: 0.4}
controllers:
  - type: hybrid_nonconvex_2d
    expect_verdicts: true
    safety_margin: 0.1
    params: {alpha: 0.8, kappa_s: 0.5, kappa_r: 2.0, epsilon: 0.1}
