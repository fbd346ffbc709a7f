# must fail: an operand is missing in T
name: sled
coordinates: [x]
parameters: {m: 1}
kinetic_energy: "m/2*(x'^2 + )"
