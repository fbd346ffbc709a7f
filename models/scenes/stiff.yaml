# A stiff scene: the sleigh with a torsional spring and damper on the heading (models/sled_spring.yaml).
# Heading rates c/I = 1e5 and k/c = 0.1 (stiffness ratio 1e6): the damper settles w within ~1e-5,
# then phi creeps back to M/k over ~10 s while a constant push X drives the sled.
# Explicit methods are held to steps of ~3e-5 by stability; rosenbrock4 with the Jacobian is not.
description: sleigh with a stiff torsional spring/damper on phi (stiffness ratio 1e6)
model: ../sled_spring.yaml
parameters: {m: 1.0, I: 0.4, s: 0.25, k: 4000.0, c: 40000.0}
inputs: {X: 0.2, Y: 0, M: 40}
initial: {x: 0, y: 0, phi: 0.5, v: 0.3, w: 2.0}
t_end: 10
output_interval: 0.1
outputs: [state, reactions, energy, residuals]
integrator: {method: rosenbrock4, rtol: 1e-8, atol: 1e-11}
work_precision:
  methods: [dopri5, rosenbrock4, cvode_bdf]
  rtol: [1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10]
  repeats: 3
  # no closed form: a long-double rosenbrock4 run (steps onto every output time) is the reference
  reference: {method: rosenbrock4, rtol: 1e-16, atol: 1e-16}
