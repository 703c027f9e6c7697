# The region of attraction under saturation: initial roll x pitch from -80 to 80 degrees (5-degree
# steps), homework 4's position and yaw, lqr_hover against pd_hover. (A key with [i] inside a
# {flow: mapping} must be quoted: YAML reads [ ] there as a list.)
name: roa_tilt
scene: ../scenes/hover.yaml
controllers: [lqr_hover, pd_hover]
vary:
  - key: initial_state.theta_deg[2]   # theta3, roll about x
    grid: {from: -80, to: 80, count: 33}
  - key: initial_state.theta_deg[1]   # theta2, pitch about y
    grid: {from: -80, to: 80, count: 33}
success: {position: 0.01, angle: 0.01, by: 8.0}
