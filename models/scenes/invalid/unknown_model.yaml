# must fail: no such model file
model: ../../no_such_model.yaml
initial: {x: 0, y: 0, phi: 0, v: 0.3, w: 2.0}
t_end: 20
output_interval: 0.1
