# A disk whose lean is measured so that theta = 0 lays it flat: at the reference configuration
# q = 0 its axle is along the ground normal, where the contact point is undetermined.
name: wheel_flat_at_reference
coordinates: [x, y, psi, theta, phi]
parameters: {m: 1.0, r: 0.5}
frames:
  A: {rotation: [{own_z: psi}]}
  B: {parent: A, rotation: [{own_x: "theta + pi/2"}]}
  D: {parent: B, rotation: [{own_y: phi}]}
points:
  C: {at: [x, y, 0]}
  G: {from: C, frame: B, at: [0, 0, r]}
bodies:
  - {name: disk, type: rigid, mass: m, inertia: ["m*r^2/4", "m*r^2/2", "m*r^2/4"], point: G, frame: D}
wheels:
  disk: {body: disk, centre: G, axle: {frame: D, axis: y}, radius: r}
quasi_velocities:
  yaw_rate: "psi'"
  lean_rate: "theta'"
  spin_rate: "phi'"
