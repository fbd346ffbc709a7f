# Homogeneous ball rolling without slipping on a horizontal table that turns at the constant rate
# Omega about the vertical through the origin: rheonomic rolling constraints (a^k_{n+1} != 0).
# Sources: A. M. Bloch, "Nonholonomic Mechanics and Control", Springer 2003, Sec. 1.7;
# R. Ehrlich, J. Tuszynski, "Ball on a rotating turntable: comparison of theory and experiment",
# Am. J. Phys. 63(4), 351-359 (1995). The centre moves on a circle at 2/7 of the table's rate.
# (x, y) is the centre above the table, the orientation rotates about the space axes x, y, z by
# a, b, c in turn (singular where cos(b) = 0); the speeds are the ball's angular velocity in space
# axes. The table is a planar body with prescribed heading Omega t (its mass does not enter).
name: turntable_ball
coordinates: [x, y, a, b, c]
parameters: {m: 1.0, r: 0.1, Omega: 2.0}
bodies:
  - name: ball
    type: rigid
    mass: m
    inertia: ["2/5*m*r^2", "2/5*m*r^2", "2/5*m*r^2"]
    position: [x, y, r]
    orientation: [{space_x: a}, {space_y: b}, {space_z: c}]
  - {name: table, type: planar, mass: 0, inertia: 0, position: [0, 0], heading: "Omega*t"}
rolling:
  - {names: [slip_x, slip_y], body: ball, on: table, contact: [x, y, 0], directions: [[1, 0, 0], [0, 1, 0]]}
quasi_velocities:   # omega in space axes, from R = Rz(c) Ry(b) Rx(a)
  wx: "cos(c)*cos(b)*a' - sin(c)*b'"
  wy: "sin(c)*cos(b)*a' + cos(c)*b'"
  wz: "c' - sin(b)*a'"
