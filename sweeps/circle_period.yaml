# How well each controller follows a path: the 1 m circle of scenes/circle_windy.yaml flown once
# every 3 to 12 s (2.1 to 0.52 m/s, 4.4 to 0.27 m/s^2 towards the centre) in a steady wind along x of
# frame 0 from 0 to 4 m/s, se3_tracking against lqr_hover. Each flight's tracking_rms is the RMS of
# |o - o_des| over its second half (t >= 6 s); success is within 5 cm RMS.
name: circle_period
scene: ../scenes/circle_windy.yaml
controllers: [se3_tracking, lqr_hover]
vary:
  - key: reference.circle.period     # s
    grid: {from: 3, to: 12, count: 10}
  - key: "wind.velocity[0]"          # m/s, frame 0
    grid: {from: 0, to: 4, count: 5}
success: {tracking_rms: 0.05, from: 6.0}
