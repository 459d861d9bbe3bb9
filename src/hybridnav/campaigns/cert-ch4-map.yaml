name: cert-ch4-map
description: >-
  Certification: the chapter-4 controller (Fig. 4.16 settings: r 0.3, rs 0.1, α 0.8, κs
  0.5, κr 2, ε 0.1, 0.5 m/s) from the reshaped map, continuous time, single integrator,
  on generated worlds of 8 non-convex obstacles (L, U, C, star, notched; some fused),
  from starts whose straight path to the target is blocked; 10,000 generated worlds, one
  start each. Each row carries a verdict per theorem claim (docs/campaign-format.md,
  Verdicts); every violating run is written as a runnable scenario in violations/.
robot:
  radius: 0.3
  max_speed: 0.5
simulation:
  t_max: 300.0
  dt: 0.01
worlds:
  - name: nonconvex
    kind: nonconvex_2d
    count: 10000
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
