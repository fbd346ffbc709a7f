# must fail: 2e10 output rows (the limit is 1e7): a run would exhaust memory before its first step
model: ../../sled.yaml
initial: {x: 0, y: 0, phi: 0, v: 0.3, w: 2.0}
t_end: 20
output_interval: 1e-9
