# scenes/circle.yaml in a steady wind: the same 1 m circle every 6 s at 1 m altitude, flown by the
# geometric SE(3) controller from rest on the circle, with RotorPy's Hummingbird drag coefficients
# (rotorpy/vehicles/hummingbird_params.py) so that the wind pushes. The wind is 0 here:
# sweeps/circle_period.yaml varies it, with the circle's period.
name: circle_windy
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
aero:
  rotor_drag: 1.19e-4         # k_d (kg/rad)
  body_drag: [0.5e-2, 0.5e-2, 1.0e-2]   # c_Dx, c_Dy, c_Dz (N/(m/s)^2)
wind:
  velocity: [0, 0, 0]         # m/s, frame 0
