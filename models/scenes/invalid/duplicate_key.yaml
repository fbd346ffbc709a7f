# must fail: t_end given twice (YAML keeps both; which one would run is not what was written)
model: ../../sled.yaml
initial: {x: 0, y: 0, phi: 0, v: 0.3, w: 2.0}
t_end: 20
t_end: 40
output_interval: 0.1
