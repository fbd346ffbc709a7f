# must fail: the input M is log(0) = -inf; it would surface later as a failed step, far from here
model: ../../sled.yaml
inputs: {X: 0, M: "log(t)"}
initial: {x: 0, y: 0, phi: 0, v: 0.3, w: 2.0}
t_end: 2
output_interval: 0.1
