name: cert-sphere-200
description: >-
  Certification: the sphere-world controller (5.27) (r 0.15, rs 0.1, γ 0.15, γs 0.1, γa
  0.05, ε 0.05, κs 0.5, κr 0.5, 1 m/s) from the exact map on generated bounded sphere
  worlds of 8 spheres, from blocked starts; 200 generated worlds, one start each (the
  first 200 of cert-sphere: its rows are a prefix of that campaign's). Each row carries
  a verdict per theorem claim (docs/campaign-format.md, Verdicts); every violating run
  is written as a runnable scenario in violations/.
robot:
  radius: 0.15
  max_speed: 1.0
simulation:
  t_max: 200.0
  dt: 0.01
worlds:
  - name: spheres
    kind: sphere_3d
    count: 200
    seed: 0
    params: {n_obstacles: 8, extent: 8.0, size: [0.5, 2.0], bounded: true}
    # blocked_within ra: the straight path meets D_ra(O_W), every run has to avoid
    starts: {per_world: 1, clearance: 0.5, min_distance: 2.0, blocked_within: 0.25}
controllers:
  - type: hybrid_sphere_3d
    expect_verdicts: true
    safety_margin: 0.1
    params: {gamma: 0.15, gamma_s: 0.1, gamma_a: 0.05, epsilon: 0.05, kappa_s: 0.5,
             kappa_r: 0.5}
