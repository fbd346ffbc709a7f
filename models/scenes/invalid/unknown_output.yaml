# must fail: there is no output called forces
model: ../../sled.yaml
outputs: [state, forces]
initial: {x: 0, y: 0, phi: 0, v: 0.3, w: 2.0}
t_end: 20
output_interval: 0.1
