# The thin disk of models/rolling_disk_incline.yaml (a wheel on the plane z = -tan(beta) x, beta =
# 0.3) released upright on the incline at the origin (centre at r / cos(beta) above it, on the
# normal T.z: the height row holds), spinning at -6 rad/s (3 m/s up the slope, along -x) with a yaw
# rate of 0.3 rad/s: gravity along the slope slows it while it turns and wobbles (at t = 2: 0.49 m
# higher, leaning by -0.79 rad, yaw rate -2.9 rad/s). Rolling without slipping does no work: E = T + V
# (V = m g Z) is conserved. `maggi-gen simulate models/scenes/rolling_disk_incline.yaml -o
# incline.csv`: 1207 dopri5 steps, max |E - E(0)| = 1.1e-11 (9.4e-13 relative), height row
# residual 5.2e-14 (load average ~5, 6 ms). The wobble amplifies differences: over 2 time units the
# specialized and full headers' trajectories agree to 1.9e-12 (tests/run/test_specialization.cpp,
# bound 10 rtol per time unit; over 5 units they drift apart by 7e-11, past that bound).
description: thin disk rolling on an incline (a wheel's ground z = h(x, y)), 2 time units
model: ../rolling_disk_incline.yaml
parameters: {m: 1.0, r: 0.5, g: 9.81, beta: 0.3}
initial: {X: 0, Y: 0, Z: 0.5233758007690428, psi: 0, theta: 0, phi: 0, yaw_rate: 0.3, lean_rate: 0, spin_rate: -6}
t_end: 2
output_interval: 0.01
outputs: [state, reactions, energy, residuals]
integrator: {method: dopri5, rtol: 1e-12, atol: 1e-14}
