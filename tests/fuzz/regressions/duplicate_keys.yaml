# Duplicate keys: yaml-cpp keeps both, the scene read the first and controller.config's JSON the last.
# Must be refused, naming the second occurrence.
vehicle:
  mass: 0.5
  mass: 50
controller:
  config: {k: 1, k: 2}
