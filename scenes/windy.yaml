# Homework problem 4's flight in the weather a real AscTec Hummingbird meets: RotorPy's motor time
# constant and drag coefficients (rotorpy/vehicles/hummingbird_params.py), a 3 m/s wind along x of
# frame 0 with gusts, and motion-capture-like sensor noise one control period late. The LQR is still
# designed on the homework's ideal model.
name: windy
vehicle:
  mass: 0.5
  inertia: [3.65e-3, 3.68e-3, 7.03e-3]
  kF: 1.0e-5
  kM: 1.0e-7
  sigma_max: 1000
  arm_length: 0.5
initial_state:
  o: [0.5, -0.5, -0.5]
  theta: [-0.7853981633974483, 0.5235987755982988, 0.2617993877991494]
simulation:
  duration: 10
  dt: 0.01
controller:
  plugin: lqr_hover
motors:
  time_constant: 0.005        # tau_m (s)
aero:
  rotor_drag: 1.19e-4         # k_d (kg/rad)
  body_drag: [0.5e-2, 0.5e-2, 1.0e-2]   # c_Dx, c_Dy, c_Dz (N/(m/s)^2)
wind:
  velocity: [3, 0, 0]         # m/s, frame 0
  gusts:
    std: [0.5, 0.5, 0.2]      # m/s
    correlation_time: 2       # s
    seed: 1
sensors:
  noise_std: {o: 0.001, theta: 0.002, v: 0.01, w: 0.01}
  delay_samples: 1
  seed: 7
