# A test model, not a mechanism: the sled (models/sled.yaml) with an impressed force on phi built
# from every elementary function the emitted code and the tapes know (time, sqrt, integer and fractional
# powers, tan, exp, log, 1/x), so that each kernel of the header is compiled and evaluated on each
# of them (tests/generated/test_autodiff.cpp: the tape jacobian against the AD of rhs's code).
name: elementary_functions
coordinates: [x, y, phi]
parameters: {m: 1.0, I: 0.4, s: 0.25, k: 0.3}
inputs: [M]
kinetic_energy: "m/2*(x'^2 + y'^2) + I/2*phi'^2 + m*s*phi'*(y'*cos(phi) - x'*sin(phi))"
constraints:
  - {name: w_1, expression: "-sin(phi)*x' + cos(phi)*y'"}
effects:
  force:
    description: a torque on phi from every elementary function, smooth near the origin
    generalized_forces:
      phi: "M - k*(tan(phi/3) + exp(x/4)*log(2 + y^2) + sqrt(1 + x^2)*(2 + y^2)^(5/2) + (1 + phi^2)^(-3) + x^7 + cos(2*t) + phi'^2/(3 + x'^2))"
quasi_velocities:
  v: "cos(phi)*x' + sin(phi)*y'"
  w: "phi'"
