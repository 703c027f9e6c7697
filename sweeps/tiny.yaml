# A small sweep for a quick look (and the tests): 2 s flights, a 3 x 3 grid of initial roll and pitch.
name: tiny
scene: ../scenes/hover.yaml
vary:
  - key: initial_state.theta_deg[2]
    grid: {from: -30, to: 30, count: 3}
  - key: initial_state.theta_deg[1]
    grid: {from: -30, to: 30, count: 3}
success: {position: 0.5, angle: 0.2, by: 1.5}
