# The snakeboard's drive gait (Ostrowski, Lewis, Murray, Burdick 1994): from rest, the trucks are
# steered as phi = 0.5 sin(2 t) and the rotor swung as theta + psi = sin(2 t), in phase. The model
# makes both exact: phi enters neither the rows nor the mass matrix, so 2 Jw phi'' = 2 tau_s, and
# nothing but tau_r turns the rotor, so Jr (theta' + psi')'' = tau_r; hence
# tau_s = -Jw 0.5 4 sin(2 t), tau_r = -Jr 4 sin(2 t) at the model's Jw = 0.004, Jr = 0.05, with
# phi'(0) = 1 and psi'(0) = 2 (theta'(0) = 0 at rest). The board snakes forward along x, its heading
# swinging both ways with a growing amplitude while the gait pumps energy in (tested in
# tests/run/test_snakeboard.cpp). |phi| <= 0.5 keeps the motion off cos(phi) = 0, where the two
# knife edges lose rank, so the model's own speeds are kept (formulation: maggi).
description: snakeboard drive gait, a serpentine path forward along x
model: ../snakeboard.yaml
formulation: maggi
inputs:
  tau_r: "-0.2*sin(2*t)"
  tau_s: "-0.008*sin(2*t)"
initial: {x: 0, y: 0, theta: 0, psi: 0, phi: 0, v: 0, w_r: 2.0, w_s: 1.0}
t_end: 20
output_interval: 0.05
outputs: [state, reactions, energy, residuals]
integrator: {method: dopri5, rtol: 1e-10, atol: 1e-12}
