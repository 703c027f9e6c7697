# The region of attraction beyond 90 degrees: initial roll x pitch from -170 to 170 degrees (13
# values, 28.3 degrees apart, so that the ZYX singularity at pitch +-90 is never a start), hover at the
# origin with yaw 0 from homework 4's position, se3_tracking against lqr_hover. Lee, Leok and
# McClamroch prove exponential attractiveness only for attitude errors under 90 degrees; this
# measures how far beyond it the geometric controller still recovers, and where the LQR stops.
name: roa_flip
scene: ../scenes/hover.yaml
controllers: [se3_tracking, lqr_hover]
vary:
  - key: initial_state.theta_deg[2]   # theta3, roll about x
    grid: {from: -170, to: 170, count: 13}
  - key: initial_state.theta_deg[1]   # theta2, pitch about y
    grid: {from: -170, to: 170, count: 13}
success: {position: 0.01, angle: 0.01, by: 8.0}
