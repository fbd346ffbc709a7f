# must fail: exponents are limited to 64: (1+phi)^3000 would take minutes to derive
name: sled
coordinates: [x, y, phi]
parameters: {m: 1.0, I: 0.4, s: 0.25}
kinetic_energy: "m/2*(x'^2 + y'^2) + I/2*phi'^2 + (1 + phi)^3000*x'^2"
constraints:
  - "-sin(phi)*x' + cos(phi)*y'"
quasi_velocities: {v: "cos(phi)*x' + sin(phi)*y'", w: "phi'"}
