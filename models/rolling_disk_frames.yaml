# The thin disk of models/rolling_disk.yaml (same coordinates, parameters and speeds) written with
# frames, points and a wheel: no position, contact point or rolling row is written by hand.
# A is the heading (yaw psi), B the leaned frame (lean theta about A's x, the horizontal tangent of
# the rim at the contact), D the disk (spin phi about B's y, the axle). C = (x, y) is the contact
# point, G = C + r B.z the centre. The wheel derives the contact point from G and the axle D.y,
# C' = G - r (e_z - a_z a)/sqrt(1 - a_z^2) = (x, y, 0), the no-slip rows along its rolling and
# lateral directions, and no height row (C' stays on the ground for every q).
name: rolling_disk_frames
coordinates: [x, y, psi, theta, phi]
parameters: {m: 1.0, r: 0.5, g: 9.81}
frames:
  A: {rotation: [{own_z: psi}]}
  B: {parent: A, rotation: [{own_x: theta}]}
  D: {parent: B, rotation: [{own_y: phi}]}
points:
  C: {at: [x, y, 0]}
  G: {from: C, frame: B, at: [0, 0, r]}
bodies:
  - {name: disk, type: rigid, mass: m, inertia: ["m*r^2/4", "m*r^2/2", "m*r^2/4"], point: G, frame: D}
potential_energy: "m*g*r*cos(theta)"
wheels:
  disk: {body: disk, centre: G, axle: {frame: D, axis: y}, radius: r}
quasi_velocities:
  yaw_rate: "psi'"
  lean_rate: "theta'"
  spin_rate: "phi'"
