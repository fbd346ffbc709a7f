# must fail: a variable exponent: x^phi has no polynomial derivative form; write exp(phi*log(x))
name: sled
coordinates: [x, y, phi]
parameters: {m: 1.0, I: 0.4, s: 0.25}
kinetic_energy: "m/2*(x'^2 + y'^2) + I/2*phi'^2 + x^phi*phi'^2"
constraints:
  - "-sin(phi)*x' + cos(phi)*y'"
quasi_velocities: {v: "cos(phi)*x' + sin(phi)*y'", w: "phi'"}
