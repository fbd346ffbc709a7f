# Hard case (issue #6): a conservative scene over 10^4 time units. The force-free sleigh
# (models/sled.yaml, no inputs) keeps its kinetic energy T = (m v^2 + I w^2)/2 exactly; with the
# mass centre only s = 1e-3 ahead of the blade it spirals: w decays at the rate ~ m s c / I
# (c = sqrt(2T/m)), so the sled turns some thousand times before it runs straight.
description: force-free sleigh spiralling for 10^4 time units (energy drift test)
model: ../sled.yaml
parameters: {m: 1.0, I: 0.4, s: 0.0001}
inputs: {X: 0, Y: 0, M: 0}
initial: {x: 0, y: 0, phi: 0, v: 0.3, w: 2.0}
t_end: 10000
output_interval: 1
outputs: [state, reactions, energy, residuals]
integrator: {method: dopri5, rtol: 1e-12, atol: 1e-15}
analytic: free_sled
