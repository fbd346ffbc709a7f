# must fail: constraint not linear in the velocities
name: sled
coordinates: [x, y, phi]
parameters: {m: 1, I: 1}
kinetic_energy: "m/2*(x'^2 + y'^2) + I/2*phi'^2"
constraints:
  - "x'^2 + y'^2 - phi'"
quasi_velocities: {v: "x'", w: "y'"}
