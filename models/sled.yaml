# Knife edge / Chaplygin sleigh: Papastavridis, "Maggi's equations of motion and the determination
# of constraint reactions", J. Guidance 13(2), 1990, Sec. V, Eqs. (55)-(86).
# (x, y) is the contact point C, phi the heading; G lies a distance s from C along the blade;
# I is the moment of inertia about C. The blade forbids motion of C across it (Eq. 57).
name: sled
coordinates: [x, y, phi]
parameters: {m: 1.0, I: 0.4, s: 0.25}
inputs: [X, Y, M]
kinetic_energy: "m/2*(x'^2 + y'^2) + I/2*phi'^2 + m*s*phi'*(y'*cos(phi) - x'*sin(phi))"   # Eq. (60)
constraints:
  - {name: w_1, expression: "-sin(phi)*x' + cos(phi)*y'"}   # omega_1 = omega_n = 0, Eq. (55), (57)
effects:
  push:
    description: the impressed forces X, Y along the inertial axes at C and the torque M about C
    generalized_forces: {x: X, y: Y, phi: M}
quasi_velocities:                                           # Eqs. (55), (58), (59)
  v: "cos(phi)*x' + sin(phi)*y'"
  w: "phi'"
