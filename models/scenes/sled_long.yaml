# Hard case (issue #6): a conservative scene over 10^4 time units. The force-free sleigh
# (models/sled.yaml, no inputs) keeps its kinetic energy T = (m v^2 + I w^2)/2 exactly; with the
# mass centre only s = 1e-4 ahead of the blade it spirals: w decays at the rate ~ m s c / I
# (c = sqrt(2T/m) = 1.3), so at t = 10^4 it is still turning (w = 0.13) after 1285 turns.
# Measured (tests/run/test_hard_cases.cpp; by hand `maggi-gen simulate models/scenes/sled_long.yaml
# -o sled_long.csv`), rtol 1e-12: dopri5 284 116 steps, 1.86 M rhs, 0.1-0.25 s, relative drift of
# T 0.9-1.6e-13, max distance from the closed form (analytic: free_sled) 1.1-2.7e-9 (the ranges:
# headers emitted in different processes round differently). rkf78 would take 12 ms (130 k rhs,
# drift 3.8e-14), but Fehlberg's error estimate (41/840 (k1 + k11 - k12 - k13) h) vanishes on
# quadratures, and this motion nearly is one (v, w almost constant): it accepts the 1-unit output
# interval as its step at any rtol, and the path is off by 5.8e-8 whatever the tolerance.
# bulirsch_stoer: 1.2 M rhs, 0.18-0.28 s, drift 1.1e-11, path 3.1e-7; cvode_adams: 131 k rhs but
# ~0.3-0.45 s (per-step overhead), drift 2.6e-12, path 3.0e-9.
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
