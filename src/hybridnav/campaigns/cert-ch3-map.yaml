name: cert-ch3-map
description: >-
  Certification: the chapter-3 controller (Fig. 3.8 settings: r 0.3, rs 0.1, γ 0.35, γs
  0.2, γa 0.11, κ 0.2, 1 m/s) from the exact map, continuous time, on generated worlds
  of 8 convex obstacles (disks, ellipses, polygons, boxes), from starts whose straight
  path to the target is blocked; 10,000 generated worlds, one start each. Each row
  carries a verdict per theorem claim (docs/campaign-format.md, Verdicts); every
  violating run is written as a runnable scenario in violations/.
robot:
  radius: 0.3
  max_speed: 1.0
simulation:
  t_max: 200.0
  dt: 0.01
worlds:
  - name: convex
    kind: convex_2d
    count: 10000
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
