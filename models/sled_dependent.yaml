# Knife edge / Chaplygin sleigh in the Hadamard/Maggi special form (Papastavridis, Eqs. 36-43):
# the constraint -sin(phi) x' + cos(phi) y' = 0 solved for the dependent velocity y' = tan(phi) x'.
# Singular where cos(phi) = 0 (the blade along y): use models/sled.yaml there.
name: sled_dependent
coordinates: [x, y, phi]
parameters: {m: 1.0, I: 0.4, s: 0.25}
inputs: [X, Y, M]
kinetic_energy: "m/2*(x'^2 + y'^2) + I/2*phi'^2 + m*s*phi'*(y'*cos(phi) - x'*sin(phi))"
constraints:
  - "-sin(phi)*x' + cos(phi)*y'"
generalized_forces: {x: X, y: Y, phi: M}
dependent: [y]
