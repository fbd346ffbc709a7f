# must fail: euler is not one of the integrators
model: ../../sled.yaml
initial: {x: 0, y: 0, phi: 0, v: 0.3, w: 2.0}
t_end: 20
output_interval: 0.1
integrator: {method: euler, rtol: 1e-6}
