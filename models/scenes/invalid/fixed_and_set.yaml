# must fail: s is folded into the generated code by fixed: and set again under parameters:
model: ../../sled.yaml
fixed: {s: 0}
parameters: {m: 1.0, s: 0.25}
initial: {x: 0, y: 0, phi: 0, v: 0.3, w: 2.0}
t_end: 20
output_interval: 0.1
