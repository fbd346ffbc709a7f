# must fail: with phi = 0 the blade forbids y' != 0 (constraint -sin(phi) x' + cos(phi) y' = 0)
model: ../../sled.yaml
initial: {x: 0, y: 0, phi: 0}
velocities: {"x'": 0.3, "y'": 0.2, "phi'": 2.0}
t_end: 20
output_interval: 0.1
