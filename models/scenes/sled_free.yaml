# The force-free Chaplygin sleigh of shared/anchors/scipy/README.md (the SciPy baseline's scene):
# m = 1, I = 0.4 (about the contact point), s = 0.25; x = y = phi = 0, v = 0.3, w = 2 at t = 0;
# t_end = 20, output every 0.1. It has a closed form (analytic: free_sled), the work-precision
# reference.
description: force-free Chaplygin sleigh, SciPy baseline scene
model: ../sled.yaml
effects: []                 # force-free: the push (X, Y, M) is compiled out of the generated code
parameters: {m: 1.0, I: 0.4, s: 0.25}
initial: {x: 0, y: 0, phi: 0, v: 0.3, w: 2.0}
t_end: 20
output_interval: 0.1
outputs: [state, reactions, energy, residuals]
integrator: {method: dopri5, rtol: 1e-10, atol: 1e-13}
analytic: free_sled
work_precision:
  methods: [rk4, dopri5, rkf78, bulirsch_stoer, rosenbrock4, cvode_adams, cvode_bdf]
  # the SciPy script's 1e-3 .. 1e-13 and one more: CVODE's error test needs 1e-14 for a global 1e-12
  rtol: [1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12, 1e-13, 1e-14]
  repeats: 5
  atol_ratio: 1e-3          # atol = 1e-3 rtol, as the SciPy baseline
