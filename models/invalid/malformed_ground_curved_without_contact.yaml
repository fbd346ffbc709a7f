# A wheel in a bowl z = k (x^2 + y^2) without contact coordinates: the ground is not a plane, so
# its normal varies and the contact point is implicit (it needs `contact: [xc, yc]`).
name: ground_curved_without_contact
coordinates: [X, Y, Z, psi, theta, phi]
parameters: {m: 1.0, r: 0.5, k: 0.5}
frames:
  A: {rotation: [{own_z: psi}]}
  B: {parent: A, rotation: [{own_x: theta}]}
  D: {parent: B, rotation: [{own_y: phi}]}
points:
  G: {at: [X, Y, Z]}
bodies:
  - {name: disk, type: rigid, mass: m, inertia: [1, 2, 1], point: G, frame: D}
wheels:
  disk: {body: disk, centre: G, axle: {frame: D, axis: y}, radius: r, ground: {height: "k*(x^2 + y^2)"}}
quasi_velocities: {w1: "psi'", w2: "theta'", w3: "phi'"}
