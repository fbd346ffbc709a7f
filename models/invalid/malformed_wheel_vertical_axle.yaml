# A wheel whose axle is the space z axis: it lies flat on the ground in every configuration and
# its contact point is undetermined.
name: wheel_vertical_axle
coordinates: [x, y, phi]
parameters: {m: 1.0, r: 0.5}
frames:
  D: {rotation: [{own_z: phi}]}
points:
  G: {at: [x, y, r]}
bodies:
  - {name: disk, type: rigid, mass: m, inertia: [1, 1, 2], point: G, frame: D}
wheels:
  disk: {body: disk, centre: G, axle: {frame: D, axis: z}, radius: r}
quasi_velocities:
  w: "phi'"
