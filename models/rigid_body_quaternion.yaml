# A torque-free rigid body with unequal principal moments A < B < C about its fixed mass centre,
# its orientation as Euler parameters (a unit quaternion e0 + e1 i + e2 j + e3 k, e0 the scalar
# part): R = E(e) G(e)^T, the Euler-Rodrigues rotation (README, "Quaternion orientation"). maggi-gen
# forms the unit-norm row e.e - 1 = 0 (holonomic, body_norm) and the body-axis angular velocity
# omega_b = 2 G(e) e' as the three quasi-velocities w1, w2, w3, so the state is (e, omega_b) and
# the equations are Euler's, J omega_b' + omega_b x J omega_b = 0, with no singular set (A = a^{-1}
# = [e, G^T]/2 on |e| = 1). The same body in 3-1-3 Euler angles is rigid_body_euler.yaml, singular
# where sin(theta) = 0; tests/run/test_quaternion.cpp compares the two.
name: rigid_body_quaternion
coordinates: [e0, e1, e2, e3]
parameters: {m: 1.0, A: 0.5, B: 1.0, C: 1.5}
bodies:
  - name: body
    type: rigid
    mass: m
    inertia: [A, B, C]
    position: [0, 0, 0]
    orientation: {quaternion: [e0, e1, e2, e3], speeds: [w1, w2, w3]}
