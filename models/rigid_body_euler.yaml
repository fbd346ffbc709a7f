# The torque-free rigid body of rigid_body_quaternion.yaml (principal moments A < B < C, mass
# centre fixed) in 3-1-3 Euler angles, R = Rz(psi) Rx(theta) Rz(phi), with the body-axis angular
# velocity as quasi-velocities (Eq. 19):
#   w1 = psi' sin(theta) sin(phi) + theta' cos(phi),  w2 = psi' sin(theta) cos(phi) - theta' sin(phi),
#   w3 = psi' cos(theta) + phi'.
# The completion's determinant is -sin(theta): the model is singular where theta = k pi (gimbal
# lock: psi and phi turn about the same axis), which the quaternion form does not have
# (tests/run/test_quaternion.cpp).
name: rigid_body_euler
coordinates: [psi, theta, phi]
parameters: {m: 1.0, A: 0.5, B: 1.0, C: 1.5}
bodies:
  - name: body
    type: rigid
    mass: m
    inertia: [A, B, C]
    position: [0, 0, 0]
    orientation: [{body_z: psi}, {body_x: theta}, {body_z: phi}]
quasi_velocities:
  w1: "sin(theta)*sin(phi)*psi' + cos(phi)*theta'"
  w2: "sin(theta)*cos(phi)*psi' - sin(phi)*theta'"
  w3: "cos(theta)*psi' + phi'"
