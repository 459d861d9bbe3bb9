name: cert-ch5-lidar-200
description: >-
  Certification: the chapter-5 controller with the settings of cert-ch5-map from a 3D
  range sensor (1 m, 4° × 4°, σ 0.01 m, 1 % dropped beams, 25 Hz) on the worlds of
  cert-ch5-map; 200 generated worlds, one start each (the first 200 of cert-ch5-lidar:
  its rows are a prefix of that campaign's). Each row carries a verdict per theorem
  claim (docs/campaign-format.md, Verdicts); every violating run is written as a
  runnable scenario in violations/.
robot:
  radius: 0.15
  max_speed: 1.0
sensing:
  type: lidar
  range: 1.0
  resolution_deg: 4.0
  elevation_resolution_deg: 4.0
  noise_std: 0.01
  dropout: 0.01
  seed: 0
simulation:
  t_max: 200.0
  dt: 0.01
  control_rate: 25.0
worlds:
  - name: convex3d
    kind: convex_3d
    count: 200
    seed: 0
    # no ellipsoids: a rotated ellipsoid has no scenario-file form, and every violating
    # run must be written as a runnable scenario
    params: {n_obstacles: 8, extent: 8.0, size: [0.5, 2.0], shapes: [sphere, box, polytope]}
    # blocked_within ra: the straight path meets D_ra(O_W), every run has to avoid
    starts: {per_world: 1, clearance: 0.5, min_distance: 2.0, blocked_within: 0.2}
controllers:
  - type: hybrid_convex_3d
    expect_verdicts: true
    safety_margin: 0.05
    params: {gamma: 0.2, epsilon: 0.05, kappa_s: 0.5, kappa_r: 1.0}
