# must fail: a negative fixed step
model: ../../sled.yaml
initial: {x: 0, y: 0, phi: 0, v: 0.3, w: 2.0}
t_end: 2
output_interval: 0.1
integrator: {method: rk4, step: -0.01}
