# must fail: an effect with a key it does not know (torque for torques)
name: spun
coordinates: [phi]
parameters: {k: 1}
kinetic_energy: "phi'^2/2"
effects:
  spring: {potential_energy: "k/2*phi^2"}
  motor: {torque: [0, 0, 1]}
