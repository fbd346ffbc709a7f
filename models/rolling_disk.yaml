# Thin homogeneous disk rolling without slipping on a horizontal plane (3-D): yaw psi, lean theta
# (from the vertical, about the horizontal tangent of the rim at the contact), spin phi about the
# symmetry axis. Sources: O. M. O'Reilly, "The dynamics of rolling disks and sliding disks",
# Nonlinear Dynamics 10, 287-305 (1996); A. M. Bloch, "Nonholonomic Mechanics and Control",
# Springer 2003, Sec. 1.4. (x, y) is the contact point; G = contact + r e3 with
# e3 = Rz(psi) Rx(theta) e_z. Central inertia A = m r^2/4 about a diameter, C = m r^2/2 about the axis
# (body y). Steady circular motion (theta' = 0, psi' = Omega, phi' const) satisfies
#   (C + m r^2) (phi' + Omega sin(theta)) Omega cos(theta) = A Omega^2 sin(theta) cos(theta) - m g r sin(theta).
name: rolling_disk
coordinates: [x, y, psi, theta, phi]
parameters: {m: 1.0, r: 0.5, g: 9.81}
bodies:
  - name: disk
    type: rigid
    mass: m
    inertia: ["m*r^2/4", "m*r^2/2", "m*r^2/4"]
    position: ["x + r*sin(psi)*sin(theta)", "y - r*cos(psi)*sin(theta)", "r*cos(theta)"]
    orientation: [{body_z: psi}, {body_x: theta}, {body_y: phi}]
# gravity through its potential (the centre's height r cos(theta)), so that the header's
# potential_energy and the runtime's energy T + V see it
potential_energy: "m*g*r*cos(theta)"
rolling:
  - {names: [roll_x, roll_y], body: disk, contact: [x, y, 0], directions: [[1, 0, 0], [0, 1, 0]]}
quasi_velocities:
  yaw_rate: "psi'"
  lean_rate: "theta'"
  spin_rate: "phi'"
