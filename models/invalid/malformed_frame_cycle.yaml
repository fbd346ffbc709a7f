# A frame given relative to a frame given relative to it: no chain leads back to N.
name: frame_cycle
coordinates: [psi]
parameters: {m: 1.0}
frames:
  A: {parent: B, rotation: [{own_z: psi}]}
  B: {parent: A}
bodies:
  - {name: top, type: rigid, mass: m, inertia: [m, m, m], position: [0, 0, 0], frame: A}
