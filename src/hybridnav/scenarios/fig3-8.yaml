# Chapter 3, sensor-based (§3.5–3.6, Fig. 3.8 and Fig. 3.9): the world of fig3-6-map seen only
# through a 360° LiDAR with Rs = 1.5 m and 0.5° between beams, each range with additive
# Gaussian noise of σ = 50 mm.  The controller is the map-based one of fig3-6-map fed by the
# scan (Algorithm 2), with fixed layers wider than the noise (§3.6) instead of the on-line
# choice of Algorithm 1.  A robot samples: a scan and a control update at 20 Hz, u held in
# between; robot.max_speed bounds the speed so one period moves at most 5 cm.
name: fig3-8
description: >-
  Fig. 3.8: the Fig. 3.6 world from a LiDAR with Gaussian range noise of 50 mm
  standard deviation; the distance plot is Fig. 3.9.
dimension: 2
target: [0.0, 0.0]
robot:
  radius: 0.3
  start: [-22.0, 0.0]
  model: single_integrator
  max_speed: 1.0
workspace:
  box: {min: [-25.0, -10.0], max: [5.0, 10.0]}
obstacles:
  - polygon: [[-19.0, -1.5], [-16.5, -2.0], [-15.5, 0.5], [-17.0, 2.5], [-18.8, 1.2]]
  - ellipse: {center: [-11.5, 0.6], semi_axes: [1.8, 2.6], angle_deg: 25}
  - box: {min: [-7.3, -2.5], max: [-5.4, 1.0]}
  - polygon: [[-3.2, -0.2], [-1.8, -1.8], [-1.6, 1.4]]
  - ellipse: {center: [-14.0, -6.0], semi_axes: [2.5, 1.2], angle_deg: -15}
  - disk: {center: [-8.0, 5.5], radius: 1.5}
controller:
  type: hybrid_convex_2d
  safety_margin: 0.1
  gamma: 0.35
  # With range noise the layers are fixed and must exceed δ = 2σ = 0.1 m (§3.6):
  # γ − γs = 0.15 and γa = 0.11 (the thesis does not give them for this run).
  gamma_s: 0.2
  gamma_a: 0.11
  kappa: 0.2
  s: [0.0, -1.0]
sensing:
  type: lidar
  range: 1.5
  resolution_deg: 0.5
  noise_std: 0.05
  seed: 0
simulation:
  t_max: 600.0
  dt: 0.01
  control_rate: 20.0
  goal_tolerance: 0.05
