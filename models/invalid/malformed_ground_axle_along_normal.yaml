# A wheel on the incline z = -tan(beta) x whose axle is the incline's normal T.z: it lies flat on
# the incline in every configuration and its contact point is undetermined. (n.a = 1 only through
# cos(beta) tan(beta) = sin(beta): seen numerically.)
name: ground_axle_along_normal
coordinates: [X, Y, Z, phi]
parameters: {m: 1.0, r: 0.5, beta: 0.3}
frames:
  T: {rotation: [{parent_y: beta}]}
  D: {parent: T, rotation: [{own_z: phi}]}
points:
  G: {at: [X, Y, Z]}
bodies:
  - {name: disk, type: rigid, mass: m, inertia: [1, 1, 2], point: G, frame: D}
wheels:
  disk: {body: disk, centre: G, axle: {frame: D, axis: z}, radius: r, ground: {height: "-tan(beta)*x"}}
quasi_velocities: {w: "phi'"}
