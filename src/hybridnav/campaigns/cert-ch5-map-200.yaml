name: cert-ch5-map-200
description: >-
  Certification: the chapter-5 controller (Fig. 5.4 settings: r 0.15, rs 0.05, γ 0.2, ε
  0.05, κs 0.5, κr 1, 1 m/s) from the exact map, continuous time, on generated worlds of
  8 convex 3D obstacles (spheres, boxes, polytopes), from blocked starts; 200 generated
  worlds, one start each (the first 200 of cert-ch5-map: its rows are a prefix of that
  campaign's). Each row carries a verdict per theorem claim (docs/campaign-format.md,
  Verdicts); every violating run is written as a runnable scenario in violations/.
robot:
  radius: 0.15
  max_speed: 1.0
simulation:
  t_max: 200.0
  dt: 0.01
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
