# The Cartesian pendulum hanging at rest (maggi-gen linearize): y is fixed by the holonomic row
# x^2 + y^2 = l^2 and solved by Newton from the guess -0.9; one mode, omega = sqrt(g/l), with the
# constrained direction removed by the tangent-space basis (no spurious zero or infinite eigenvalue).
model: ../../cartesian_pendulum.yaml
operating_point:
  coordinates: {x: 0, y: -0.9}
  velocities: {"x'": 0, "y'": 0}   # rates: the same scene in either formulation (auto: the null space)
  solve: [y]
