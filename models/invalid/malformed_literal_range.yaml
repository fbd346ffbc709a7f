# must fail: a literal beyond 1e300 (double's range ends at 1.8e308; constants combine)
name: sled
coordinates: [x, y, phi]
parameters: {m: 1.0, I: 0.4, s: 0.25}
kinetic_energy: "1e400*m/2*(x'^2 + y'^2) + I/2*phi'^2"
constraints:
  - "-sin(phi)*x' + cos(phi)*y'"
quasi_velocities: {v: "cos(phi)*x' + sin(phi)*y'", w: "phi'"}
