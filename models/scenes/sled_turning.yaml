# The sleigh whose model names y' as the dependent velocity (models/sled_dependent.yaml, the
# Hadamard form, singular where cos(phi) = 0), turning: with the contact point at the mass centre
# (s = 0) and no forces, v = cos(phi) x' + sin(phi) y' and w = phi' stay constant and the sleigh
# runs on a circle of radius v/w about (0, v/w). With w = 2 pi, phi passes pi/2 + k pi 100 times
# in 50 time units. The default formulation (auto) takes the null space there; `formulation: maggi`
# (the Hadamard form) is refused when the trajectory reaches cos(phi) = 0.
description: Hadamard-form sleigh on a circle through the partition's singular set 100 times
model: ../sled_dependent.yaml
parameters: {m: 1.0, I: 0.4, s: 0.0}
inputs: {X: 0, Y: 0, M: 0}
initial: {x: 0, y: 0, phi: 0}
velocities: {"x'": 1.0, "y'": 0.0, "phi'": 6.283185307179586}
t_end: 50
output_interval: 0.01
outputs: [state, reactions, energy, residuals]
integrator: {method: rkf78, rtol: 1e-12, atol: 1e-12}
