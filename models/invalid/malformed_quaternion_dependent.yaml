# must fail: a quaternion body's speeds are quasi-velocities, the Hadamard form cannot be asked for
name: body
coordinates: [x, e0, e1, e2, e3]
bodies:
  - {name: b, type: rigid, mass: 1, inertia: [1, 2, 3], position: [x, 0, 0],
     orientation: {quaternion: [e0, e1, e2, e3]}}
dependent: []
