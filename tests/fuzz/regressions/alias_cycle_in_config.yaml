# An alias inside its own anchor: yaml-cpp builds a cyclic tree, and converting controller.config to
# JSON recursed until the stack overflowed. Must be refused by the depth cap (kMaxYamlDepth).
controller:
  config:
    x: &a [1, *a]
