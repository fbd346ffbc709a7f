# must fail: fixed names a parameter the sled does not have (J for I)
model: ../../sled.yaml
fixed: {J: 0.4}
initial: {x: 0, y: 0, phi: 0, v: 0.3, w: 2.0}
t_end: 20
output_interval: 0.1
