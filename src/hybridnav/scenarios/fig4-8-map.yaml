# Chapter 4, the regions of Fig. 4.8 and the flow and jump sets of Fig. 4.11, map-based:
# one U-shaped obstacle open away from the target, and a wide band (α = 1, γ = 0.8 for
# a point robot with rs = 0.1) so the partition is easy to see.  The landing region R_l
# is split in three (the back wall seen from inside the U and the outer faces seen from
# behind); the exit region too: the inner faces of the two arms (the directional exit
# regions R_1 and R_-1 — moving straight to the target from there would land again) and
# the faces towards the target (R_a).  The -regions.png is Figs. 4.8 and 4.11 around this
# obstacle, with the hit point of the first start as h.
name: fig4-8-map
description: >-
  Figs. 4.8 and 4.11 (map-based): landing, exit and always-exit regions and the flow and
  jump sets of each mode around a U-shaped obstacle; a point robot from 2 starts.
dimension: 2
target: [0.0, 0.0]
robot:
  radius: 0.0
  starts:
    - [-9.0, 0.4]
    - [-8.0, 4.5]
obstacles:
  - polygon: [[-7.0, -2.6], [-2.5, -2.6], [-2.5, 2.6], [-7.0, 2.6], [-7.0, 1.3], [-4.0, 1.3], [-4.0, -1.3], [-7.0, -1.3]]
controller:
  type: hybrid_nonconvex_2d
  safety_margin: 0.1
  alpha: 1.0
  gamma: 0.8
  gamma_s: 0.4
  kappa_s: 0.5
  kappa_r: 2.0
sensing:
  type: map
simulation:
  t_max: 300.0
  dt: 0.01
  goal_tolerance: 0.05
