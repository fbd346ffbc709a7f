# Chaplygin's ball with its orientation as a unit quaternion: a sphere of radius r whose mass centre
# is its geometric centre, with unequal principal moments A, B, C, rolling without slipping on the
# horizontal plane z = 0. The same system as chaplygin_ball.yaml (Rz(psi) Ry(theta) Rx(phi),
# singular where cos(theta) = 0), without the singular set: maggi-gen forms the unit-norm row
# ball_norm (e.e - 1 = 0) and takes the body-axis angular velocity w1, w2, w3 as the speeds
# (README, "Quaternion orientation"). n = 6 (x, y, e0..e3), m = 3 (norm, two rolling rows), three
# degrees of freedom. Gravity acts through the contact point's vertical and does no work: it is
# left out. Conserved: the energy, the angular momentum about the contact point K = I omega +
# m r^2 (omega - (omega.e_z) e_z) as a vector in space (its vertical component is Jellett's integral
# for this ball), and |K|^2 (tests/run/test_quaternion.cpp, against Newton-Euler written there).
# Scene: models/scenes/rolling_ball_tumble.yaml (through chaplygin_ball's gimbal lock).
name: rolling_ball_quaternion
coordinates: [x, y, e0, e1, e2, e3]
parameters: {m: 1.0, r: 0.5, A: 0.06, B: 0.08, C: 0.1}
bodies:
  - name: ball
    type: rigid
    mass: m
    inertia: [A, B, C]
    position: [x, y, r]
    orientation: {quaternion: [e0, e1, e2, e3], speeds: [w1, w2, w3]}
rolling:
  - {names: [roll_x, roll_y], body: ball, contact: [x, y, 0], directions: [[1, 0, 0], [0, 1, 0]]}
