# A wheel on a ground whose height names a coordinate other than the ground point's x, y: the
# ground would move with the model (a moving ground's velocity is not in the no-slip rows).
name: ground_moving
coordinates: [X, Y, Z, psi, theta, phi]
parameters: {m: 1.0, r: 0.5}
frames:
  A: {rotation: [{own_z: psi}]}
  B: {parent: A, rotation: [{own_x: theta}]}
  D: {parent: B, rotation: [{own_y: phi}]}
points:
  G: {at: [X, Y, Z]}
bodies:
  - {name: disk, type: rigid, mass: m, inertia: [1, 2, 1], point: G, frame: D}
wheels:
  disk: {body: disk, centre: G, axle: {frame: D, axis: y}, radius: r, ground: {height: "psi*x"}}
quasi_velocities: {w1: "psi'", w2: "theta'", w3: "phi'"}
