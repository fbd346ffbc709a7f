# 1,000 runs of the tractor with 8 trailers (bench/first_result/scenes/ntrailer_N8.yaml: driven,
# slowly steered, t = 0 .. 5, dopri5 at rtol 1e-8): Latin hypercube draws of the driving force F
# and the initial forward speed v. The benchmark's scene (bench/sweep/run.sh).
description: sweep benchmark, n-trailer N = 8, 1,000 runs
model: ../../models/ntrailer/ntrailer_N8.yaml
inputs:
  F: 0.5
  tau: "0.05*sin(t)"
initial: {x: 0, y: 0, th0: 0, th1: 0, th2: 0, th3: 0, th4: 0, th5: 0, th6: 0, th7: 0, th8: 0, v: 1.0, w: 0}
t_end: 5
output_interval: 0.05
outputs: [state]
integrator: {method: dopri5, rtol: 1e-8, atol: 1e-10}
sweep:
  inputs:
    F: {uniform: [0.2, 0.8]}
  initial:
    v: {normal: {mean: 1, sd: 0.1}}
  samples: 1000
  seed: 2
  design: lhs
