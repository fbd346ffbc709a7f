# must fail: x and y need two quasi-velocities besides the quaternion's three (n - m = 6 - 1 = 5), one is given
name: body
coordinates: [x, y, e0, e1, e2, e3]
bodies:
  - {name: b, type: rigid, mass: 1, inertia: [1, 2, 3], position: [x, y, 0],
     orientation: {quaternion: [e0, e1, e2, e3]}}
quasi_velocities:
  v: "x'"
