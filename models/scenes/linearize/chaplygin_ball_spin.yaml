# Chaplygin's ball spinning at 4 rad/s about its body z axis (moment C), held vertical
# (maggi-gen linearize). With A < B < C (the model's defaults) z is the largest axis: stable.
# Eigenvalues 0, +-i Omega and lambda^2 = Omega^2 (B - C)(C - A) / ((A + m r^2)(B + m r^2))
# (tests/run/test_linearize.cpp derives them); swap C with A or B to spin about another axis.
model: ../../chaplygin_ball.yaml
operating_point:
  coordinates: {theta: 0, phi: 0}
  speeds: {yaw_rate: 4, pitch_rate: 0, roll_rate: 0}
