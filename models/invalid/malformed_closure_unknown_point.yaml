# A closure naming a point that is not declared.
name: closure_unknown_point
coordinates: [x, y]
parameters: {m: 1.0}
points:
  P: {at: [x, y, 0]}
bodies:
  - {name: bead, type: particle, mass: m, point: P}
closures:
  pin: {points: [P, Q]}
quasi_velocities:
  w: "x'"
