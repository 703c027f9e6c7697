# 1000 random starts of lqr_hover about the hover point of homework 4's vehicle: position +-2 m, ZYX
# angles +-60 deg, body rates +-3 rad/s, each uniform; at rest otherwise. Reproducible from the seed.
name: monte_carlo
scene: ../scenes/hover.yaml
controllers: [lqr_hover]
samples: 1000
seed: 1
vary:
  - {key: "initial_state.o[0]", uniform: [-2, 2]}
  - {key: "initial_state.o[1]", uniform: [-2, 2]}
  - {key: "initial_state.o[2]", uniform: [-2, 2]}
  - {key: "initial_state.theta_deg[0]", uniform: [-60, 60]}
  - {key: "initial_state.theta_deg[1]", uniform: [-60, 60]}
  - {key: "initial_state.theta_deg[2]", uniform: [-60, 60]}
  - {key: "initial_state.w[0]", uniform: [-3, 3]}
  - {key: "initial_state.w[1]", uniform: [-3, 3]}
  - {key: "initial_state.w[2]", uniform: [-3, 3]}
success: {position: 0.01, angle: 0.01, by: 8.0}
