# must fail: near t = 1e9 an output interval of 1e-9 is below the rounding of t (the times coincide)
model: ../../sled.yaml
initial: {x: 0, y: 0, phi: 0, v: 0.3, w: 2.0}
t_start: 1e9
t_end: 1.000000000000001e9
output_interval: 1e-9
