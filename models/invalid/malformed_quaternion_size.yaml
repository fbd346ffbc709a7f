# must fail: a quaternion names four coordinates, this one three
name: body
coordinates: [e0, e1, e2, e3]
bodies:
  - {name: b, type: rigid, mass: 1, inertia: [1, 2, 3], position: [0, 0, 0],
     orientation: {quaternion: [e0, e1, e2]}}
