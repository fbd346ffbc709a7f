# must fail: model: names a folder, not a model file
model: ../..
initial: {x: 0, y: 0, phi: 0, v: 0.3, w: 2.0}
t_end: 2
output_interval: 0.1
