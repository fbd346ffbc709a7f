# must fail: a potential energy inside an effect that depends on a velocity (that is a dissipation)
name: spun
coordinates: [phi]
parameters: {c: 1}
kinetic_energy: "phi'^2/2"
effects:
  damper: {potential_energy: "c/2*phi'^2"}
