# must fail: t_end must be a number
model: ../../sled.yaml
initial: {x: 0, y: 0, phi: 0, v: 0.3, w: 2.0}
t_end: twenty
output_interval: 0.1
