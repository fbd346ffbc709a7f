# must fail: two bodies share the coordinate f1 in their quaternions
name: bodies
coordinates: [e0, e1, e2, e3, f0, f1, f2]
bodies:
  - {name: a, type: rigid, mass: 1, inertia: [1, 2, 3], position: [0, 0, 0],
     orientation: {quaternion: [e0, e1, e2, e3]}}
  - {name: b, type: rigid, mass: 1, inertia: [1, 2, 3], position: [1, 0, 0],
     orientation: {quaternion: [f0, e1, f1, f2]}}
