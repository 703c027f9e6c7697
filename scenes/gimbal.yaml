# Flies through the ZYX Euler angles' singularity: a pitch rate carries theta2 to +pi/2 within half a
# second. Simbody (quaternions) does not care; the hand-derived ODE's S(theta) divides by cos theta2,
# so `hummingbird compare` must stop there and report `singular` with the time and theta2.
name: gimbal
initial_state: {o: [0, 0, 0], theta: [0, 0, 0], v: [0, 0, 0], w: [0, 4.0, 0]}
simulation: {duration: 2, dt: 0.01}
controller:
  plugin: hover_feedforward
