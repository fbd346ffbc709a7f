# Chaplygin's ball: a sphere of radius r whose mass centre is its geometric centre, with unequal
# principal moments A, B, C (an inhomogeneous mass distribution), rolling without slipping on a
# horizontal plane. S. A. Chaplygin, "On a ball's rolling on a horizontal plane", Mat. Sbornik 24
# (1903); A. V. Borisov, I. S. Mamaev, "Rolling of a rigid body on a plane and sphere. Hierarchy of
# dynamics", Regul. Chaotic Dyn. 7(2), 177-200 (2002). (x, y) is the centre (height r); the
# orientation is R = Rz(psi) Ry(theta) Rx(phi) (body axes = principal axes; singular where
# cos(theta) = 0). Gravity acts through the contact point's vertical and does no work: it is left out.
# Spinning about a vertical principal axis is steady; about the largest and the smallest axis it is
# (linearly) stable, about the intermediate one unstable (tests/run/test_linearize.cpp).
name: chaplygin_ball
coordinates: [x, y, psi, theta, phi]
parameters: {m: 1.0, r: 0.5, A: 0.06, B: 0.08, C: 0.1}
bodies:
  - name: ball
    type: rigid
    mass: m
    inertia: [A, B, C]
    position: [x, y, r]
    orientation: [{body_z: psi}, {body_y: theta}, {body_x: phi}]
rolling:
  - {names: [roll_x, roll_y], body: ball, contact: [x, y, 0], directions: [[1, 0, 0], [0, 1, 0]]}
quasi_velocities:
  yaw_rate: "psi'"
  pitch_rate: "theta'"
  roll_rate: "phi'"
