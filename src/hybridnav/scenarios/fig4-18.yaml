# Chapter 4, second simulation (Fig. 4.18 of the thesis), sensor-based
# (a 360° LiDAR, Rs = 3 m, 1° between beams, as in the thesis): a point robot
# (r = 0, rs = 0.1) from 10 starts among 8 arbitrarily shaped non-convex obstacles in a
# bounded workspace (the reshaped wall O^M_0 is followed like any obstacle); α = 0.5,
# κs = 0.25, κr = 2, ε = 0.05 as in the thesis.  The geometry is thesis-like, not the
# thesis's (it gives no coordinates).  Every avoidance turns clockwise (Remark 4.5: keep
# the direction, do not retrace), so some paths are long.
name: fig4-18
description: >-
  Fig. 4.18 (LiDAR, Rs = 3 m, 1°): a point robot from 10 starts among 8 arbitrarily shaped
  non-convex obstacles (star, U, crescent, cross, zigzag, comb, S, hook) in a box,
  reshaped with α = 0.5.
dimension: 2
target: [0.0, 0.0]
robot:
  radius: 0.0
  starts:
    - [-11.5, 11]
    - [0, 12.2]
    - [11, 11.5]
    - [12, 6.3]
    - [12.2, -2]
    - [11, -11.5]
    - [0.5, -11.8]
    - [-11.8, -11.8]
    - [-12, -3.8]
    - [-12.3, 1.3]
workspace:
  box: {min: [-13.0, -13.0], max: [13.0, 13.0]}
obstacles:
  # a five-pointed star
  - polygon: [[-7, 8.8], [-7.59, 7.31], [-9.19, 7.21], [-7.95, 6.19], [-8.35, 4.64], [-7, 5.5], [-5.65, 4.64], [-6.05, 6.19], [-4.81, 7.21], [-6.41, 7.31]]
  # a U open away from the target (a trap for starts on the right)
  - polygon: [[4, 4], [8, 4], [8, 5], [5.2, 5], [5.2, 7.2], [8, 7.2], [8, 8.2], [4, 8.2]]
  # a crescent open away from the target
  - polygon: [[-6.22, -10.38], [-6.11, -9.8], [-6.1, -9.5], [-6.11, -9.2], [-6.22, -8.62], [-6.42, -8.06], [-6.56, -7.8], [-6.71, -7.55], [-7.1, -7.1], [-7.55, -6.71], [-7.8, -6.56], [-8.06, -6.42], [-8.62, -6.22], [-9.2, -6.11], [-9.5, -6.1], [-9.8, -6.11], [-10.38, -6.22], [-10.12, -7.18], [-9.5, -7.1], [-8.88, -7.18], [-8.3, -7.42], [-7.8, -7.8], [-7.42, -8.3], [-7.18, -8.88], [-7.1, -9.5], [-7.18, -10.12]]
  # a cross
  - polygon: [[9, -6.6], [9, -7.4], [7, -7.4], [7, -9.4], [6.2, -9.4], [6.2, -7.4], [4.2, -7.4], [4.2, -6.6], [6.2, -6.6], [6.2, -4.6], [7, -4.6], [7, -6.6]]
  # a zigzag
  - polygon: [[-1.5, 11.57], [0, 10.07], [1.5, 11.57], [3.28, 9.78], [2.72, 9.22], [1.5, 10.43], [0, 8.93], [-1.5, 10.43], [-2.72, 9.22], [-3.28, 9.78]]
  # a comb whose teeth gaps (0.8 m, narrower than 2α) the reshaping fills
  - polygon: [[-3.5, -5], [1, -5], [1, -8.4], [0.4, -8.4], [0.4, -5.9], [-0.4, -5.9], [-0.4, -8.4], [-1, -8.4], [-1, -5.9], [-1.8, -5.9], [-1.8, -8.4], [-2.4, -8.4], [-2.4, -5.9], [-3.5, -5.9]]
  # an S (two pockets, one open to the left)
  - polygon: [[-8.1, 2.9], [-8.1, -0.4], [-10.6, -0.4], [-10.6, -2.1], [-8.5, -2.1], [-8.5, -2.9], [-11.4, -2.9], [-11.4, 0.4], [-8.9, 0.4], [-8.9, 2.1], [-11, 2.1], [-11, 2.9]]
  # a hook
  - polygon: [[10.9, -1.9], [8.1, -1.9], [8.1, 0.5], [8.9, 0.5], [8.9, -1.1], [10.1, -1.1], [10.1, 3], [10.9, 3]]
controller:
  type: hybrid_nonconvex_2d
  safety_margin: 0.1
  alpha: 0.5
  kappa_s: 0.25
  kappa_r: 2.0
  epsilon: 0.05
sensing:
  type: lidar
  range: 3.0
  resolution_deg: 1.0
  noise_std: 0.0
  seed: 0
simulation:
  t_max: 400.0
  dt: 0.01
  goal_tolerance: 0.05
