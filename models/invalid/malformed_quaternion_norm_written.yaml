# must fail: the unit-norm row is formed automatically; writing it too repeats it
name: body
coordinates: [e0, e1, e2, e3]
bodies:
  - {name: b, type: rigid, mass: 1, inertia: [1, 2, 3], position: [0, 0, 0],
     orientation: {quaternion: [e0, e1, e2, e3]}}
holonomic_constraints:
  - "2*(e0^2 + e1^2 + e2^2 + e3^2 - 1)"
