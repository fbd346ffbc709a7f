# must fail: a parameter default .nan (YAML's NaN) would be emitted as nan.0L, which does not compile
name: sled
coordinates: [x, y, phi]
parameters: {m: .nan, I: 0.4, s: 0.25}
kinetic_energy: "m/2*(x'^2 + y'^2) + I/2*phi'^2"
constraints:
  - "-sin(phi)*x' + cos(phi)*y'"
quasi_velocities: {v: "cos(phi)*x' + sin(phi)*y'", w: "phi'"}
