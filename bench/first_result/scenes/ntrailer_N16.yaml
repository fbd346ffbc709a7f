# A tractor pulling 16 on-axle-hitched trailers (models/ntrailer/ntrailer_N16.yaml, rhs 6291 ops,
# the issue's "model with rhs ~5k ops"): a constant driving force and a slowly alternating
# steering torque, from rest but for the forward speed.
# The scene of the time-to-first-result benchmark (bench/first_result/run.sh); kept here, not in
# models/scenes/, because the suite compiles every shipped scene with its full model.
description: n-trailer N = 16, driven and steered
model: ../../../models/ntrailer/ntrailer_N16.yaml
inputs:
  F: 0.5
  tau: "0.05*sin(t)"
initial: {x: 0, y: 0, th0: 0, th1: 0, th2: 0, th3: 0, th4: 0, th5: 0, th6: 0, th7: 0, th8: 0, th9: 0, th10: 0, th11: 0, th12: 0, th13: 0, th14: 0, th15: 0, th16: 0, v: 1.0, w: 0}
t_end: 5
output_interval: 0.05
outputs: [state]
integrator: {method: dopri5, rtol: 1e-8, atol: 1e-10}
