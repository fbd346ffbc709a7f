# A wheel in the bowl z = k (x^2 + y^2) whose axle is the leaned frame's z: at q = 0 (no lean, the
# contact at the bottom, where the normal is e_z) the axle is along the normal and the wheel lies
# flat, so the contact rows are singular there.
name: ground_curved_flat_at_reference
coordinates: [X, Y, Z, psi, theta, phi, xc, yc]
parameters: {m: 1.0, r: 0.5, k: 0.5}
frames:
  A: {rotation: [{own_z: psi}]}
  B: {parent: A, rotation: [{own_x: theta}]}
  D: {parent: B, rotation: [{own_z: phi}]}
points:
  G: {at: [X, Y, Z]}
bodies:
  - {name: disk, type: rigid, mass: m, inertia: [1, 1, 2], point: G, frame: D}
wheels:
  disk:
    body: disk
    centre: G
    axle: {frame: D, axis: z}
    radius: r
    ground: {height: "k*(x^2 + y^2)", contact: [xc, yc]}
quasi_velocities: {w1: "psi'", w2: "theta'", w3: "phi'"}
