# Hard case (issue #6): a conservative scene over 10^4 time units. The thin disk of
# models/rolling_disk.yaml rolls nearly upright: spin phi' = -5 rad/s (upright rolling is stable
# above sqrt(g/(3r)) = 2.6 rad/s), lean 0.05 rad, the yaw rate of steady circular rolling at that
# lean and spin (Omega = 0.131052 rad/s, the small root of the model's steady-motion relation: a
# circle of radius ~19 m), and a lean rate of 0.05 rad/s that makes it wobble (nutation at ~17
# rad/s, amplitude 0.0075 rad) about that steady motion while the heading precesses: 209 turns in
# 10^4 time units, the lean staying in [0.0425, 0.0575]. Rolling without slipping does no work:
# E = T + V with V = m g r cos(theta) is conserved (T alone is not: it trades with V as the disk
# wobbles); the CSV's energy column is T + V.
# Measured (tests/run/test_hard_cases.cpp, `maggi-gen simulate models/scenes/rolling_disk_long.yaml
# -o disk.csv`), rtol 1e-12: rkf78 431 k steps (10 k rejected), 5.7 M rhs, ~0.7-1.3 s, relative
# drift of T + V 4.7e-13 (the nutation needs the steps: ~25 per period). bulirsch_stoer: 5.7 M rhs,
# 1.9 s, drift 7.3e-12; dopri5 (at spin 10): 6x the rhs of rkf78; cvode_adams (at spin 10): 3.2 M
# rhs but 10.8 s (per-step overhead), drift 5.7e-10.
description: thin disk rolling nearly upright, gently wobbling, for 10^4 time units (energy drift test)
model: ../rolling_disk.yaml
parameters: {m: 1.0, r: 0.5, g: 9.81}
initial: {x: 0, y: 0, psi: 0, theta: 0.05, phi: 0, yaw_rate: 0.131052, lean_rate: 0.05, spin_rate: -5}
t_end: 10000
output_interval: 1
outputs: [state, reactions, energy, residuals]
integrator: {method: rkf78, rtol: 1e-12, atol: 1e-15}
