# must fail: the sled has the effect push, not spring (that is models/sled_spring.yaml)
model: ../../sled.yaml
effects: [push, spring]
initial: {x: 0, y: 0, phi: 0, v: 0.3, w: 2.0}
t_end: 20
output_interval: 0.1
