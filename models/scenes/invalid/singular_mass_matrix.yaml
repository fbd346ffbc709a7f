# must fail: with no mass at the elbow (m1 = 0) and the arm straight (th1 = th2) the two links
# move as one rod: the mass matrix is singular, and its LDL^T pivot rounds to a tiny number
# instead of 0: the rhs stayed finite, and cvode_bdf ran for minutes towards its step limit.
model: ../../double_pendulum.yaml
parameters: {m1: 0, m2: 1.0, l1: 0.3, l2: 0.7}
initial: {th1: 0.4, th2: 0.4, w1: 0, w2: 0}
t_end: 2
output_interval: 0.1
integrator: {method: cvode_bdf}
