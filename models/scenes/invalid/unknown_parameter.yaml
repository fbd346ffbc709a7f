# must fail: the sled has no parameter J (it is I)
model: ../../sled.yaml
parameters: {m: 1.0, J: 0.4, s: 0.25}
initial: {x: 0, y: 0, phi: 0, v: 0.3, w: 2.0}
t_end: 20
output_interval: 0.1
