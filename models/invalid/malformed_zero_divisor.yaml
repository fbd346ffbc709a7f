# must fail: a divisor that is zero by sin^2 + cos^2 = 1
name: sled
coordinates: [x, y, phi]
parameters: {m: 1.0, I: 0.4, s: 0.25}
kinetic_energy: "m/2*(x'^2 + y'^2) + I/2*phi'^2 + phi'^2/(sin(phi)^2 + cos(phi)^2 - 1)"
constraints:
  - "-sin(phi)*x' + cos(phi)*y'"
quasi_velocities: {v: "cos(phi)*x' + sin(phi)*y'", w: "phi'"}
