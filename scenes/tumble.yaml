# The comparator's hard case: a vehicle with clearly unequal inertias starts tumbling about all three
# axes while a constant command keeps a yaw torque (unequal CW/CCW speeds, so kM's reaction torques
# matter) and a roll/pitch torque on. The gyroscopic term w^ J w stays large over the whole flight, so
# a wrong sign or a dropped term anywhere in the hand-derived ODE shows.
name: tumble
vehicle:
  mass: 0.5                 # kg
  gravity: 9.81             # m/s^2
  inertia: [3.0e-3, 5.0e-3, 7.5e-3]   # kg m^2: J1 < J2 < J3, far from axisymmetric
  kF: 1.0e-5
  kM: 1.0e-7
  sigma_max: 1000
  arm_length: 0.5           # the homework's plus layout with l = 0.5 m
initial_state: {o: [0, 0, 0], theta_deg: [10, -20, 15], v: [0.5, -0.3, 0], w: [2.0, -1.5, 3.0]}
simulation: {duration: 10, dt: 0.01, integrator: runge_kutta_merson, accuracy: 1.0e-9}
controller:
  plugin: hover_feedforward
  config: {ubar: [0.0004, -0.0003, 0.004, 4.905]}   # N m, N m, N m, N
limits: {position: 10000, speed: 1000}
