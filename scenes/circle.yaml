# Tracking, the homework after hover: a 1 m circle at 1 m altitude (z down: o3 = -1), once every 6 s
# (1.05 m/s, 1.10 m/s^2 towards the centre), flown by the geometric SE(3) controller from rest on
# the circle, facing x. o_des(t) = center + radius (cos(2 pi t / period + phase), sin(...), 0).
# Swap controller.plugin for lqr_hover to see the hover LQR follow the same circle (docs/references.md).
name: circle
vehicle:
  mass: 0.5
  inertia: [3.65e-3, 3.68e-3, 7.03e-3]
  kF: 1.0e-5
  kM: 1.0e-7
  sigma_max: 1000
  arm_length: 0.5
initial_state: {o: [1, 0, -1]}
simulation: {duration: 12, dt: 0.01}
reference:
  circle: {center: [0, 0, -1], radius: 1.0, period: 6.0, phase: 0}
  yaw: 0
controller:
  plugin: se3_tracking
