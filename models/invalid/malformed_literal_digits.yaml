# must fail: more than 40 significant digits in one literal
name: sled
coordinates: [x, y, phi]
parameters: {m: 1.0, I: 0.4, s: 0.25}
kinetic_energy: "0.12345678901234567890123456789012345678901234567890*m/2*(x'^2 + y'^2) + I/2*phi'^2"
constraints:
  - "-sin(phi)*x' + cos(phi)*y'"
quasi_velocities: {v: "cos(phi)*x' + sin(phi)*y'", w: "phi'"}
