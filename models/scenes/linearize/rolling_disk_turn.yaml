# A steady turn of the rolling disk completed by the steady-motion solver (maggi-gen linearize):
# lean theta = 0.2 rad and the radius of the contact point's circle, 2 (x'^2 + y'^2 = (2 psi')^2),
# are given; the yaw and spin rates are solved (guesses below) so that the motion is steady:
# (C + m r^2) (phi' + psi' sin(theta)) psi' cos(theta) = A psi'^2 sin(theta) cos(theta) - m g r sin(theta)
# (models/rolling_disk.yaml). Then its modes.
model: ../../rolling_disk.yaml
operating_point:
  coordinates: {theta: 0.2}
  speeds: {yaw_rate: -1, lean_rate: 0, spin_rate: 5}
  free: [yaw_rate, spin_rate]
  conditions: ["x'^2 + y'^2 - (2*psi')^2"]
