# A parameter study on the force-free Chaplygin sleigh of sled_free.yaml (issue 17): a grid over
# the mass m (4 points) and the contact offset s (2 values), and at each grid point 3 Latin
# hypercube draws of the initial turning rate w ~ N(2, 0.2): 24 runs of one compiled model.
#   maggi-gen sweep models/scenes/sweep_sled.yaml -o sweep.csv --threads 2
# simulate runs the scene without its sweep: section (the point m = 1, s = 0.25, w = 2).
description: force-free Chaplygin sleigh, a sweep over m, s and the initial w
model: ../sled.yaml
effects: []
parameters: {m: 1.0, I: 0.4, s: 0.25}
initial: {x: 0, y: 0, phi: 0, v: 0.3, w: 2.0}
t_end: 20
output_interval: 0.1
outputs: [state, reactions, energy, residuals]   # as sled_free.yaml: one compiled object serves both
integrator: {method: dopri5, rtol: 1e-10, atol: 1e-13}
sweep:
  parameters:
    m: {from: 0.5, to: 2, n: 4}
    s: {values: [0.1, 0.25]}
  initial:
    w: {normal: {mean: 2, sd: 0.2}}
  samples: 3
  seed: 1
  design: lhs
