# must fail: the model's quasi-velocity is a quaternion rate, which the norm row and the
# angular velocity already determine (a is singular), and x' is left without a row
name: body
coordinates: [x, e0, e1, e2, e3]
bodies:
  - {name: b, type: rigid, mass: 1, inertia: [1, 2, 3], position: [x, 0, 0],
     orientation: {quaternion: [e0, e1, e2, e3]}}
quasi_velocities:
  v: "e0'"
