# must fail: unknown top-level key (typo of kinetic_energy)
name: sled
coordinates: [x]
kinetic_enrgy: "x'^2/2"
