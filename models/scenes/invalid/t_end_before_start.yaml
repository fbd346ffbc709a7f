# must fail: the run would end before it starts
model: ../../sled.yaml
initial: {x: 0, y: 0, phi: 0, v: 0.3, w: 2.0}
t_start: 5
t_end: 1
output_interval: 0.1
