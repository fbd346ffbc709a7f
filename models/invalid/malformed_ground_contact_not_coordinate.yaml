# A wheel in a bowl whose contact coordinates name a parameter: `contact` names two coordinates.
name: ground_contact_not_coordinate
coordinates: [X, Y, Z, psi, theta, phi, xc]
parameters: {m: 1.0, r: 0.5, k: 0.5, yc: 0}
frames:
  A: {rotation: [{own_z: psi}]}
  B: {parent: A, rotation: [{own_x: theta}]}
  D: {parent: B, rotation: [{own_y: phi}]}
points:
  G: {at: [X, Y, Z]}
bodies:
  - {name: disk, type: rigid, mass: m, inertia: [1, 2, 1], point: G, frame: D}
wheels:
  disk: {body: disk, centre: G, axle: {frame: D, axis: y}, radius: r, ground: {height: "k*(x^2 + y^2)", contact: [xc, yc]}}
quasi_velocities: {w1: "psi'", w2: "theta'", w3: "phi'"}
