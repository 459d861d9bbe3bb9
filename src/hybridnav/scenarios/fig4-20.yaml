name: fig4-20
description: >
  Fig. 4.20 (§4.7.1) in the physics simulation (hybridnav sim, MuJoCo): a Turtlebot3
  Burger (r = 0.105 m, ν_max = 0.15 m/s, ω_max = 2.84 rad/s) in a non-convex world, the
  sensor-based chapter-4 controller with the virtual ring, rs = 0.03, α = 0.3, LiDAR
  1 m, 1°, 5 Hz, σ = 0.01 m, gains 1.  The robot drives into the pocket of a U-shaped
  obstacle, switches to obstacle avoidance, is wedged in the pocket's corners (the ring
  touches two walls), leaves the pocket and goes round to the target.  ε = 0.12 and the
  layers γ = 0.16, γs = 0.12 are not the thesis's: Lemma 4.5 bounds ε by ε_h < ra = 0.135
  (the thesis's ε = 0.15 is not admissible), and the thesis gives no γ or γs; the
  unicycle's landing and turn rules at 5 Hz accept these (hybridnav check).
robot:
  radius: 0.105
  start: [-2.2, 0.1]
  model: unicycle
  heading_deg: 0.0
  max_speed: 0.15
  max_turn_rate: 2.84
workspace:
  box: {min: [-2.6, -1.4], max: [1.2, 1.7]}
obstacles:
  - polygon: [[-1.4, 0.45], [-0.85, 0.45], [-0.85, -0.45], [-1.4, -0.45], [-1.4, -0.6],
              [-0.7, -0.6], [-0.7, 0.6], [-1.4, 0.6]]
  - polygon: [[0.0, 0.7], [0.45, 0.7], [0.45, 1.05], [0.3, 1.05], [0.3, 0.85], [0.0, 0.85]]
controller:
  type: hybrid_nonconvex_2d
  safety_margin: 0.03
  alpha: 0.3
  gamma: 0.16
  gamma_s: 0.12
  epsilon: 0.12
  kappa_s: 1.0
  kappa_r: 1.0
sensing:
  type: lidar
  range: 1.0
  resolution_deg: 1.0
  noise_std: 0.01
  seed: 0
simulation:
  t_max: 300.0
  control_rate: 5.0
