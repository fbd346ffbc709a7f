# must fail: YAML syntax error (unclosed flow sequence)
name: sled
coordinates: [x, y, phi
kinetic_energy: "x'^2"
