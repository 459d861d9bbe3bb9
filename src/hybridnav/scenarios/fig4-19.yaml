# Chapter 4, third simulation (Fig. 4.19 of the thesis), sensor-based: a wall broken in
# two non-convex obstacles, O1 and O2 (each an L whose inner end tapers to a 35° point),
# lies between the start and the target.  The points face each other 0.7 m apart, less
# than 2α = 2, but they are sharp enough that the α-disks reach into the gap from both
# sides, so the reshaping (4.4) does not fuse them: O^M_W has two components closer than
# 2α and Assumption 4.2 fails (at the gap a point has a closest point on each).  A
# map-based run of this world is refused (Lemma 4.1 needs Assumption 4.2); from a LiDAR
# it is accepted (`require_assumption_4_2` defaults to false with lidar sensing).  As in
# the thesis the robot (r = 0.3 m) starts at (-6, 3) and senses with a 360° LiDAR,
# Rs = 3 m, 1° between beams.  It lands on the back of O1 and follows it clockwise
# (direction 1: the target lies behind the wall, towards its O2 end); at the gap the
# virtual ring of §4.6.2 (vr = ra + γ = 0.7 m) is wedged against both points, the robot
# projects onto the ring's arc Y (4.41) — a unique projection — and moves across the gap
# to O2 without leaving the obstacle-avoidance mode; it leaves at the far end of O2.
# Measured in the gap: the scan's own closest point jumps 0.71 m, from O1's point to
# O2's, between two samples 1 cm apart; the projection the controller uses moves at most
# 6 cm per sample.  The gap is narrower than 2ra = 0.8, so the robot could not pass
# through it anyway; what the ring settles is the projection, not the route (a run with
# the raw scan projection, no ring, takes the same route here).  The geometry is
# thesis-like, not the thesis's (it gives no coordinates).
name: fig4-19
description: >-
  Fig. 4.19 (LiDAR, Rs = 3 m, 1°): a robot of radius 0.3 m from (-6, 3) behind a wall
  broken into two non-convex obstacles whose points are 0.7 m apart (< 2α = 2) but not
  fused by the reshaping (Assumption 4.2 fails, so only the sensor-based controller
  accepts the world).  It lands on O1 at (-5.10, 2.55), crosses the gap in clockwise
  obstacle avoidance with the virtual ring (vr = 0.7) wedged against both points for 15
  samples, follows O2 and leaves it at (3.01, -0.55) (an exit, a landing one step later,
  the final exit: 4 jumps in all) for the target, reached at t = 14.7 s; min clearance
  0.108 m (0.259 m in the gap).
dimension: 2
target: [0.0, 0.0]
robot:
  radius: 0.3
  start: [-6.0, 3.0]
obstacles:
  - polygon: [[-6.5, 2.0], [-1.95, 2.0], [-0.35, 1.5], [-1.95, 1.0], [-5.5, 1.0], [-5.5, -1.0], [-6.5, -1.0]]
  - polygon: [[0.35, 1.5], [1.95, 2.0], [3.2, 2.0], [3.2, 0.0], [2.2, 0.0], [2.2, 1.0], [1.95, 1.0]]
controller:
  type: hybrid_nonconvex_2d
  safety_margin: 0.1
  alpha: 1.0
  kappa_s: 0.5
  kappa_r: 2.0
  epsilon: 0.1
  direction: 1
sensing:
  type: lidar
  range: 3.0
  resolution_deg: 1.0
  noise_std: 0.0
  seed: 0
simulation:
  t_max: 200.0
  dt: 0.01
  goal_tolerance: 0.05
