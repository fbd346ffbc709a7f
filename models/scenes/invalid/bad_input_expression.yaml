# must fail: sinn is not a function
model: ../../sled.yaml
inputs: {M: "0.3*sinn(2*t)"}
initial: {x: 0, y: 0, phi: 0, v: 0.3, w: 2.0}
t_end: 20
output_interval: 0.1
