# must fail: only parameters can be fixed; X is an input (set it under inputs:)
model: ../../sled.yaml
fixed: {s: 0, X: 0}
initial: {x: 0, y: 0, phi: 0, v: 0.3, w: 2.0}
t_end: 20
output_interval: 0.1
