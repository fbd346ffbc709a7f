# Chaplygin sleigh (knife edge) with a stiff torsional spring and damper on the heading:
# models/sled.yaml plus the effect spring: V = k phi^2 / 2 and Rayleigh's D = c phi'^2 / 2, i.e. the
# generalized force M - k*phi - c*phi' on phi.
# Linearized heading motion I phi'' + c phi' + k phi = M has the rates c/I and k/c; with the
# defaults (I = 0.4, c = 4e4, k = 4e3) they are 1e5 and 0.1: a stiffness ratio of 1e6
# (models/scenes/stiff.yaml).
name: sled_spring
coordinates: [x, y, phi]
parameters: {m: 1.0, I: 0.4, s: 0.25, k: 4000.0, c: 40000.0}
inputs: [X, Y, M]
kinetic_energy: "m/2*(x'^2 + y'^2) + I/2*phi'^2 + m*s*phi'*(y'*cos(phi) - x'*sin(phi))"
constraints:
  - {name: w_1, expression: "-sin(phi)*x' + cos(phi)*y'"}
effects:
  push:          # as in models/sled.yaml
    description: the impressed forces X, Y along the inertial axes at C and the torque M about C
    generalized_forces: {x: X, y: Y, phi: M}
  spring:
    description: a torsional spring k and damper c on the heading
    potential_energy: "k/2*phi^2"
    dissipation: "c/2*phi'^2"
quasi_velocities:
  v: "cos(phi)*x' + sin(phi)*y'"
  w: "phi'"
