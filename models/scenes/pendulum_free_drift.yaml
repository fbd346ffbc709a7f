# The point pendulum in Cartesian coordinates (models/cartesian_pendulum.yaml: state x, y and the
# speed v along the circle), released from rest at theta0 = 1 rad (x = l sin(theta0),
# y = -l cos(theta0)), l = 1, g = 9.81, over 1000 periods with NO drift control. The period is
# T = 4 sqrt(l/g) K(sin^2(theta0/2)) = 2.139137600558689 s (K the complete elliptic integral of the
# first kind with parameter m = k^2, by the arithmetic-geometric mean: K = pi / (2 AGM(1, cos(theta0/2))));
# t_end = 1000 T, outputs every T/8. The integrated q' = kinematics(x) satisfies the velocity form
# x x' + y y' = 0 exactly, but x^2 + y^2 - l^2 = 0 is not integrated: the position residual
# (residual_1 in the CSV, the summary's "position level") drifts with the integration error.
# Compare pendulum_projected.yaml and pendulum_baumgarte.yaml (the same run, stabilized).
description: Cartesian pendulum, 1000 periods, unstabilized (the position-level drift is reported)
model: ../cartesian_pendulum.yaml
parameters: {m: 1.0, l: 1.0, g: 9.81}
initial: {x: 0.8414709848078965, y: -0.5403023058681398}
velocities: {"x'": 0, "y'": 0}   # from rest (also binds the null-space form, state x, y, x', y')
t_end: 2139.137600558689
output_interval: 0.2673922000698361
outputs: [state, reactions, energy, residuals]
integrator: {method: dopri5, rtol: 1e-10, atol: 1e-12}
stabilization: none
