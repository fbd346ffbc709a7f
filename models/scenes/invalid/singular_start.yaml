# must fail: the Hadamard form of the sleigh with y' dependent divides by cos(phi), and
# phi = fl(pi/2) puts the start on that set to within the rounding of phi (cos(phi) = 6.1e-17):
# the rhs was 1e16-sized there and the run went on until the set was crossed
model: ../../sled_dependent.yaml
formulation: maggi
parameters: {m: 1.0, I: 0.4, s: 0.0}
initial: {x: 0, y: 0, phi: 1.5707963267948966, x_dot: 6.123233995736766e-17, phi_dot: 1.0}
t_end: 2
output_interval: 0.1
