# A thin homogeneous disk rolling without slipping inside the bowl z = k (x^2 + y^2), gravity along
# -e_z. The ground is curved, so its contact point is implicit (the normal is taken at the contact
# itself): the contact's x and y are two more coordinates, xc and yc, and the wheel makes three
# holonomic rows (README "Wheels on a surface z = h(x, y)"): with P = (xc, yc, h(xc, yc)) and
# d = P - G, disk_plane d.a = 0 (P in the disk's plane), disk_rim d.d - r^2 = 0 (on the rim) and
# disk_tangent N.(a x d) = 0, N = (-h_x, -h_y, 1) (the rim's tangent in the bowl's tangent plane),
# besides the no-slip rows disk_x, disk_y. 8 coordinates, 5 rows: 3 speeds, the angle rates.
# The lean theta is from the vertical (A turns about e_z, B leans about A.x). The rows' solve is
# singular where the bowl's curvature along the rolling direction equals the rim's, 2 k r = 1 at the
# bottom (here 2 k r = 0.5). tests/run/fixtures/rolling_disk_bowl_scene.yaml releases it at the bottom.
name: rolling_disk_bowl
coordinates: [X, Y, Z, psi, theta, phi, xc, yc]
parameters: {m: 1.0, r: 0.5, g: 9.81, k: 0.5}
frames:
  A: {rotation: [{own_z: psi}]}
  B: {parent: A, rotation: [{own_x: theta}]}
  D: {parent: B, rotation: [{own_y: phi}]}
points:
  G: {at: [X, Y, Z]}
bodies:
  - {name: disk, type: rigid, mass: m, inertia: ["m*r^2/4", "m*r^2/2", "m*r^2/4"], point: G, frame: D}
potential_energy: "m*g*Z"
wheels:
  disk:
    body: disk
    centre: G
    axle: {frame: D, axis: y}
    radius: r
    ground: {height: "k*(x^2 + y^2)", contact: [xc, yc]}
quasi_velocities:
  yaw_rate: "psi'"
  lean_rate: "theta'"
  spin_rate: "phi'"
