# must fail: a parameter with the name of a coordinate
name: sled
coordinates: [x, y]
parameters: {m: 1, x: 2}
kinetic_energy: "m/2*(x'^2 + y'^2)"
