# must fail: a power of a long sum expands multinomially: about 3.8e8 terms here, the budget is 1e6
name: sled
coordinates: [x, y, phi]
parameters: {m: 1.0, I: 0.4, s: 0.25}
kinetic_energy: "m/2*(x'^2 + y'^2) + I/2*phi'^2 + (x + y + phi + m + s + I + x' + y' + phi')^40"
constraints:
  - "-sin(phi)*x' + cos(phi)*y'"
quasi_velocities: {v: "cos(phi)*x' + sin(phi)*y'", w: "phi'"}
