# The sleigh driven by time-dependent impressed forces (inputs are expressions in t): a push along
# the inertial x axis faded out around t = 5 and a periodic steering torque. The fade is smooth
# (tanh, not step): a jump in an input costs every Runge-Kutta method its order at the jump, and
# makes the long-double reference ambiguous there. The initial speeds come from coordinate rates
# (velocities:), which must satisfy the blade constraint.
description: sleigh under a push along x (faded out around t = 5) and a periodic steering torque
model: ../sled.yaml
parameters: {m: 1.0, I: 0.4, s: 0.25}
inputs:
  X: "0.2*(1 - tanh(4*(t - 5)))"
  Y: 0
  M: "0.3*sin(2*t)"
initial: {x: 0, y: 0, phi: 0}
velocities: {"x'": 0.3, "y'": 0, "phi'": 0.5}
t_end: 10
output_interval: 0.05
outputs: [state, reactions, energy, residuals]
integrator: {method: dopri5, rtol: 1e-9, atol: 1e-12}
work_precision:
  methods: [rk4, dopri5, rkf78, bulirsch_stoer, rosenbrock4, cvode_adams, cvode_bdf]
  repeats: 3
