# must fail: n - m = 2 quasi-velocities are needed, one is given
name: sled
coordinates: [x, y, phi]
parameters: {m: 1, I: 1}
kinetic_energy: "m/2*(x'^2 + y'^2) + I/2*phi'^2"
constraints:
  - "-sin(phi)*x' + cos(phi)*y'"
quasi_velocities:
  v: "cos(phi)*x' + sin(phi)*y'"
