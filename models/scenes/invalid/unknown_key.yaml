# must fail: t_final is not a scene key (t_end is)
model: ../../sled.yaml
initial: {x: 0, y: 0, phi: 0, v: 0.3, w: 2.0}
t_final: 20
output_interval: 0.1
