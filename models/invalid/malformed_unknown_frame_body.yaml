# A body taking its axes from a frame that is not declared (a typo of A).
name: unknown_frame_body
coordinates: [psi]
parameters: {m: 1.0}
frames:
  A: {rotation: [{own_z: psi}]}
bodies:
  - {name: top, type: rigid, mass: m, inertia: [m, m, m], position: [0, 0, 0], frame: AA}
