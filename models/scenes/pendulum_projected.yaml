# The point pendulum in Cartesian coordinates (models/cartesian_pendulum.yaml: state x, y and the
# speed v along the circle), released from rest at theta0 = 1 rad (x = l sin(theta0),
# y = -l cos(theta0)), l = 1, g = 9.81, over 1000 periods, projected onto the constraint manifold
# after every accepted step. The period is T = 4 sqrt(l/g) K(sin^2(theta0/2)) = 2.139137600558689 s
# (K the complete elliptic integral of the first kind with parameter m = k^2, by the
# arithmetic-geometric mean: K = pi / (2 AGM(1, cos(theta0/2)))); t_end = 1000 T, outputs every T/8.
# The projection is Gauss-Newton on f = x^2 + y^2 - l^2 (q <- q - F^+ f, F = df/dq) to rounding
# level; the speed v needs none (q' = kinematics(x) satisfies x x' + y y' = 0 by construction).
# The dense-output states on the grid are projected too. Same run as pendulum_free_drift.yaml
# otherwise: the position residual (residual_1, the summary's "position level") stays below 1e-10.
description: Cartesian pendulum, 1000 periods, projected after each step (position residual < 1e-10)
model: ../cartesian_pendulum.yaml
parameters: {m: 1.0, l: 1.0, g: 9.81}
initial: {x: 0.8414709848078965, y: -0.5403023058681398}
velocities: {"x'": 0, "y'": 0}   # from rest (also binds the null-space form, state x, y, x', y')
t_end: 2139.137600558689
output_interval: 0.2673922000698361
outputs: [state, reactions, energy, residuals]
integrator: {method: dopri5, rtol: 1e-10, atol: 1e-12}
stabilization: projection
