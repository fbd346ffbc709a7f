# must fail: no initial value for the speed w
model: ../../sled.yaml
initial: {x: 0, y: 0, phi: 0, v: 0.3}
t_end: 20
output_interval: 0.1
