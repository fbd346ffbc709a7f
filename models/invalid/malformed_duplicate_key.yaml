# must fail: the key coordinates is given twice
name: sled
coordinates: [x]
coordinates: [y]
kinetic_energy: "x'^2/2"
