# The thin disk rolling upright in a straight line (maggi-gen linearize): lean theta = 0, spin
# phi' = 10 rad/s (forward speed r phi' = 5). Upright rolling is stable above the spin rate
# sqrt(m g r A / (C (C + m r^2))) = sqrt(g / (3 r)) = 2.557 rad/s for the uniform disk
# (A = m r^2/4, C = m r^2/2); README "Linear stability" and tests/run/test_linearize.cpp.
#   build/maggi-gen linearize models/scenes/linearize/rolling_disk_upright.yaml --sweep spin_rate=0:10:201 -o disk.csv --plot disk.svg
model: ../../rolling_disk.yaml
parameters: {m: 1.0, r: 0.5, g: 9.81}
operating_point:
  coordinates: {x: 0, y: 0, psi: 0, theta: 0, phi: 0}
  speeds: {yaw_rate: 0, lean_rate: 0, spin_rate: 10}
