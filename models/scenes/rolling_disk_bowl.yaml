# The thin disk of models/rolling_disk_bowl.yaml released upright at the bottom of the bowl
# z = k (x^2 + y^2) (contact (0, 0, 0), centre (0, 0, r): the three contact rows hold), rolling at
# spin -3 rad/s (1.5 m/s along -x) while turning and wobbling: it climbs the bowl's side (the contact
# reaches 0.99 from the axis, where the slope is ~1 and the normal leans by ~45 degrees), turns and
# rolls across, leaning by up to 1.44 rad on the way and righting itself. Rolling without slipping
# does no work, so E = T + V is conserved; the contact rows are integrated, not projected
# (tests/run/test_ground.cpp measures the energy drift and the position residual). Later (t ~ 6.3)
# the disk falls over, so the scene stops at t = 3. `maggi-gen simulate` (formulation auto: null
# space, the maggi form divides by a function of q): 3855 dopri5 steps, max |E - E(0)| = 8.6e-12
# (1.3e-12 relative), position residual 1.3e-12.
description: thin disk rolling inside a bowl from its bottom, 3 time units (energy and contact rows)
model: ../rolling_disk_bowl.yaml
parameters: {m: 1.0, r: 0.5, g: 9.81, k: 0.5}
initial: {X: 0, Y: 0, Z: 0.5, psi: 0, theta: 0, phi: 0, xc: 0, yc: 0, yaw_rate: 0.5, lean_rate: 0.2, spin_rate: -3}
t_end: 3
output_interval: 0.01
outputs: [state, reactions, energy, residuals]
integrator: {method: dopri5, rtol: 1e-12, atol: 1e-14}
