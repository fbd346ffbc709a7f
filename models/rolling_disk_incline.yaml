# A thin homogeneous disk rolling without slipping on the inclined plane z = -tan(beta) x (the
# ground turned by beta about the space y axis; its axes are frame T, T.z its upward normal), with
# gravity along -e_z. Written with a wheel on a plane ground (README "Wheels on a surface z = h(x,
# y)"): the centre G = (X, Y, Z) is free, the wheel derives the contact point
# P = G - r (n - (n.a) a)/sqrt(1 - (n.a)^2) for the plane's unit normal n and the axle a = D.y, the
# rows disk_x, disk_y (no slip along N's x and y) and the height row disk_height,
# P_z - h(P_x, P_y) = 0. The heading psi and lean theta are measured in the incline (A turns about
# T.z, B leans about A.x, the rim's tangent at the contact), so |theta| < pi/2 keeps the disk off
# lying flat. tests/run/test_ground.cpp checks it against the same disk with the contact point, the
# height row and the rolling directions written by hand in the incline's axes
# (tests/run/fixtures/rolling_disk_incline_hand.yaml) and that it conserves T + V.
name: rolling_disk_incline
coordinates: [X, Y, Z, psi, theta, phi]
parameters: {m: 1.0, r: 0.5, g: 9.81, beta: 0.3}
frames:
  T: {rotation: [{parent_y: beta}]}
  A: {parent: T, rotation: [{own_z: psi}]}
  B: {parent: A, rotation: [{own_x: theta}]}
  D: {parent: B, rotation: [{own_y: phi}]}
points:
  G: {at: [X, Y, Z]}
bodies:
  - {name: disk, type: rigid, mass: m, inertia: ["m*r^2/4", "m*r^2/2", "m*r^2/4"], point: G, frame: D}
potential_energy: "m*g*Z"
wheels:
  disk: {body: disk, centre: G, axle: {frame: D, axis: y}, radius: r, ground: {height: "-tan(beta)*x"}}
quasi_velocities:
  yaw_rate: "psi'"
  lean_rate: "theta'"
  spin_rate: "phi'"
