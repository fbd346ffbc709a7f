# 10,000 linearizations of the thin disk rolling upright (models/scenes/linearize/rolling_disk_upright.yaml):
# 100 radii x 100 spin rates, each run linearized about its own point and its eigenvalues tabulated
# (`maggi-gen sweep --linearize`); the stability threshold sqrt(g / (3 r)) crosses the grid for
# every radius. The benchmark's eigenvalue study (bench/sweep/run.sh).
description: eigenvalue sweep benchmark, upright rolling disk, 10,000 points
model: ../../models/rolling_disk.yaml
parameters: {m: 1.0, r: 0.5, g: 9.81}
operating_point:
  coordinates: {x: 0, y: 0, psi: 0, theta: 0, phi: 0}
  speeds: {yaw_rate: 0, lean_rate: 0, spin_rate: 10}
sweep:
  parameters:
    r: {from: 0.3, to: 0.75, n: 100}
  operating_point:
    spin_rate: {from: 0.1, to: 10, n: 100}
