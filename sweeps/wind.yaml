# How much weather lqr_hover takes: the windy scene (homework 4's start, RotorPy's drag, gusts of
# 0.5/0.5/0.2 m/s, motion-capture-like noise one period late) with the steady wind along x of frame 0
# from 0 to 6 m/s against the motor time constant from 0 (the homework's instant rotors) to 0.12 s
# (RotorPy's Hummingbird: 0.005 s). The LQR is designed on the ideal model and has no integral
# action, so a steady wind leaves the vehicle downwind of the target, tilted into the wind: success
# is within 0.3 m and 0.15 rad of the target from t = 6 s.
name: wind
scene: ../scenes/windy.yaml
controllers: [lqr_hover]
vary:
  - key: "wind.velocity[0]"          # m/s, frame 0
    grid: {from: 0, to: 6, count: 7}
  - key: motors.time_constant        # s
    grid: {from: 0, to: 0.12, count: 7}
success: {position: 0.3, angle: 0.15, by: 6.0}
