# expect: obstacles[0].ellipse.semi_axes[1]
robot:
  radius: 0.2
  start: [-10.0, 0.0]
obstacles:
  - ellipse: {center: [-5.0, 0.0], semi_axes: [2.0, -1.0], angle_deg: 10}
controller:
  type: hybrid_convex_2d
  safety_margin: 0.1
