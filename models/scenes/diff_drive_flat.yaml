# The differential-drive robot on level ground with its motors only: rolling resistance, drag and
# the slope are compiled out of the generated code, the chassis' mass centre is taken on the axle
# (d folded to 0), and only the state is written (no reactions, energy or residual code).
description: differential drive on level ground, motors only, mass centre on the axle
model: ../diff_drive.yaml
effects: [drive]
fixed: {d: 0}
inputs:
  tau_R: "0.35 + 0.1*sin(2*t)"
  tau_L: 0.3
initial: {x: 0, y: 0, theta: 0, phiR: 0, phiL: 0, v: 0.5, w: 0}
t_end: 10
output_interval: 0.05
outputs: [state]
integrator: {method: dopri5, rtol: 1e-9, atol: 1e-12}
