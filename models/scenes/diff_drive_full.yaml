# The differential-drive robot with every effect of models/diff_drive.yaml: the motors, rolling
# resistance, air drag and a 3-degree slope (alpha = 0.05 rad, rising along x). The right motor
# pulls a little harder and pulses, so the robot turns left as it climbs, comes round after
# ~5 s and speeds down the slope (x from 1.5 back to -15 by t = 10). All outputs.
description: differential drive on a slope, with rolling resistance and air drag (every effect)
model: ../diff_drive.yaml
parameters: {alpha: 0.05, Crr: 0.015, CdA: 0.04}
inputs:
  tau_R: "0.35 + 0.1*sin(2*t)"
  tau_L: 0.3
initial: {x: 0, y: 0, theta: 0, phiR: 0, phiL: 0, v: 0.5, w: 0}
t_end: 10
output_interval: 0.05
outputs: [state, reactions, energy, residuals]
integrator: {method: dopri5, rtol: 1e-9, atol: 1e-12}
