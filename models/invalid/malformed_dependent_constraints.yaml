# must fail: the second constraint is twice the first (rank-deficient constraints)
name: sled
coordinates: [x, y, phi]
parameters: {m: 1, I: 1}
kinetic_energy: "m/2*(x'^2 + y'^2) + I/2*phi'^2"
constraints:
  - "-sin(phi)*x' + cos(phi)*y'"
  - "-2*sin(phi)*x' + 2*cos(phi)*y'"
quasi_velocities: {w: "phi'"}
