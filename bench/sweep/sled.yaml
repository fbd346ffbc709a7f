# 10,000 runs of the force-free Chaplygin sleigh (the SciPy baseline's scene, models/scenes/
# sled_free.yaml, t = 0 .. 20, 201 outputs, dopri5 at rtol 1e-10): a grid of 100 masses times 100
# Latin hypercube draws of the initial turning rate. The benchmark's scene (bench/sweep/run.sh).
description: sweep benchmark, force-free sleigh, 10,000 runs
model: ../../models/sled.yaml
effects: []
parameters: {m: 1.0, I: 0.4, s: 0.25}
initial: {x: 0, y: 0, phi: 0, v: 0.3, w: 2.0}
t_end: 20
output_interval: 0.1
outputs: [state, energy, residuals]
integrator: {method: dopri5, rtol: 1e-10, atol: 1e-13}
sweep:
  parameters:
    m: {from: 0.5, to: 2, n: 100}
  initial:
    w: {normal: {mean: 2, sd: 0.2}}
  samples: 100
  seed: 1
  design: lhs
