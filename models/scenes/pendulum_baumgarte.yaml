# The point pendulum in Cartesian coordinates (models/cartesian_pendulum.yaml), as
# pendulum_free_drift.yaml (theta0 = 1 rad, l = 1, g = 9.81, period T = 2.139137600558689 s,
# 1000 periods, outputs every T/8) with Baumgarte stabilization: q' += -alpha F^+ f, so the
# position residual obeys f' = -alpha f instead of drifting. alpha from the gain rule
# (src/run/stabilization.hpp): 1/(2 dt_out) = 1.87 /s for this adaptive run (dt_out = T/8).
description: Cartesian pendulum, 1000 periods, Baumgarte stabilization (gain from the rule)
model: ../cartesian_pendulum.yaml
parameters: {m: 1.0, l: 1.0, g: 9.81}
initial: {x: 0.8414709848078965, y: -0.5403023058681398}
velocities: {"x'": 0, "y'": 0}   # from rest (also binds the null-space form, state x, y, x', y')
t_end: 2139.137600558689
output_interval: 0.2673922000698361
outputs: [state, reactions, energy, residuals]
integrator: {method: dopri5, rtol: 1e-10, atol: 1e-12}
stabilization: baumgarte
