# must fail: T uses a symbol that is never declared
name: sled
coordinates: [x, y]
parameters: {m: 1}
kinetic_energy: "mass/2*(x'^2 + y'^2)"
