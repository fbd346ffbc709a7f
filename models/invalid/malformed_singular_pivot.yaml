# must fail: the constraint does not contain phi', so it cannot be solved for phi'
name: sled
coordinates: [x, y, phi]
parameters: {m: 1, I: 1}
kinetic_energy: "m/2*(x'^2 + y'^2) + I/2*phi'^2"
constraints:
  - "-sin(phi)*x' + cos(phi)*y'"
dependent: [phi]
