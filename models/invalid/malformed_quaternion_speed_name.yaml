# must fail: the model's quasi-velocity b_w1 has the name of the quaternion's first speed
name: body
coordinates: [x, e0, e1, e2, e3]
bodies:
  - {name: b, type: rigid, mass: 1, inertia: [1, 2, 3], position: [x, 0, 0],
     orientation: {quaternion: [e0, e1, e2, e3]}}
quasi_velocities:
  b_w1: "x'"
