# must fail: the sled's inputs are X, Y, M
model: ../../sled.yaml
inputs: {X: 0, F: 1.0}
initial: {x: 0, y: 0, phi: 0, v: 0.3, w: 2.0}
t_end: 20
output_interval: 0.1
