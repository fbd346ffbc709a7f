# Chaplygin's ball in quaternions (models/rolling_ball_quaternion.yaml) released in the
# configuration where chaplygin_ball.yaml's Z-Y-X angles lock: turned by pi/2 about the space y
# axis (theta = pi/2, the body x axis vertical), e = (cos(pi/4), 0, sin(pi/4), 0), tumbling about
# all three principal axes at once. The quaternion model has no singular set; it rolls on through
# that configuration and back near it, conserving the energy and the angular momentum about the
# contact point (tests/run/test_quaternion.cpp). Measured there (dopri5, rtol 1e-12): 4660 steps,
# 29158 rhs, relative drift of the energy 1.4e-12, of K 1.1e-12, of K_z (Jellett) 1.7e-13, max
# ||e|^2 - 1| 1.3e-12 without drift control; the ball rolls 36 length units and comes back within
# cos(theta) < 0.1 of the lock at 23 of the 2000 outputs.
description: Chaplygin's ball (quaternion) tumbling from the Z-Y-X angles' gimbal lock, 20 time units
model: ../rolling_ball_quaternion.yaml
parameters: {m: 1.0, r: 0.5, A: 0.06, B: 0.08, C: 0.1}
initial: {x: 0, y: 0, e0: 0.7071067811865476, e1: 0, e2: 0.7071067811865476, e3: 0, w1: 1.5, w2: -2.0, w3: 3.0}
t_end: 20
output_interval: 0.01
outputs: [state, reactions, energy, residuals]
integrator: {method: dopri5, rtol: 1e-12, atol: 1e-14}
