# Homework 2, problem 4: hold hover with zero yaw from the given initial state.
# Rotor constants, arm length and spin range are the homework's (problem 1d); mass and inertia are
# the AscTec Hummingbird's as RotorPy gives them (rotorpy/vehicles/hummingbird_params.py).
name: hover
vehicle:
  mass: 0.5                 # kg; RotorPy hummingbird_params 'mass'
  gravity: 9.81             # m/s^2, along +z of frame 0 (z down)
  inertia: [3.65e-3, 3.68e-3, 7.03e-3]   # kg m^2, diagonal of J in frame 1; RotorPy 'Ixx', 'Iyy', 'Izz'
  kF: 1.0e-5                # N/(rad/s)^2; homework 1d
  kM: 1.0e-7                # N m/(rad/s)^2; homework 1d
  sigma_max: 1000           # rad/s; homework 1d ("between 0 and 1000 radians per second")
  rotors:                   # frame 1: x forward, y right, z down; l = 0.5 m (homework 1d); plus layout
    - {position: [0.5, 0, 0],  axis: [0, 0, -1], spin: ccw}
    - {position: [0, 0.5, 0],  axis: [0, 0, -1], spin: cw}
    - {position: [-0.5, 0, 0], axis: [0, 0, -1], spin: ccw}
    - {position: [0, -0.5, 0], axis: [0, 0, -1], spin: cw}
# Homework 4: o = (0.5, -0.5, -0.5) m, theta = (-pi/4, pi/6, pi/12) rad, at rest.
initial_state: {o: [0.5, -0.5, -0.5], theta: [-0.785398163397448, 0.523598775598299, 0.261799387799149], v: [0, 0, 0], w: [0, 0, 0]}
simulation: {duration: 10, dt: 0.01, integrator: runge_kutta_merson, accuracy: 1.0e-9}
controller:
  plugin: lqr_hover         # Default Qd, Rd: Bryson's rule (README, "The hover LQR")
  config: {}
