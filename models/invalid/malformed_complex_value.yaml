# must fail: sqrt(-1) is imaginary: the header would silently compute a real model
name: sled
coordinates: [x, y, phi]
parameters: {m: 1.0, I: 0.4, s: 0.25}
kinetic_energy: "m/2*(x'^2 + y'^2) + I/2*phi'^2 + sqrt(-1)*x'*y'"
constraints:
  - "-sin(phi)*x' + cos(phi)*y'"
quasi_velocities: {v: "cos(phi)*x' + sin(phi)*y'", w: "phi'"}
