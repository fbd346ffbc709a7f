# must fail: the quaternion's last component is a parameter, not a coordinate
name: body
coordinates: [e0, e1, e2, e3]
parameters: {k: 1}
bodies:
  - {name: b, type: rigid, mass: 1, inertia: [1, 2, 3], position: [0, 0, 0],
     orientation: {quaternion: [e0, e1, e2, k]}}
