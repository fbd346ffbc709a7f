# must fail: the free-sled closed form holds only without forces
model: ../../sled.yaml
inputs: {M: 0.1}
initial: {x: 0, y: 0, phi: 0, v: 0.3, w: 2.0}
t_end: 20
output_interval: 0.1
analytic: free_sled
