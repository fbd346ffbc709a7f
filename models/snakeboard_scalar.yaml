# The snakeboard of models/snakeboard.yaml (same coordinates, parameters, inputs, rows and speeds)
# written in expanded scalars, without frames, points, joints or wheels: every position is written
# out in the space axes, every orientation as one turn about the vertical, and each knife edge as
# a rolling constraint at the axle's contact point with the lateral direction written out. It exists
# to check that the frames model gives the same rhs and costs no more operations
# (tests/run/test_snakeboard.cpp, README "Frames, points, joints, wheels").
name: snakeboard_scalar
coordinates: [x, y, theta, psi, phi]
parameters: {mb: 2.0, Jb: 0.1, mr: 1.0, Jr: 0.05, mw: 0.4, Jw: 0.004, lf: 0.3, lb: 0.3, R: 0.04}
inputs: [tau_r, tau_s]
bodies:
  - {name: board, type: rigid, mass: mb, inertia: ["Jb/10", Jb, Jb], position: [x, y, R],
     orientation: [{body_z: theta}]}
  - {name: rotor, type: rigid, mass: mr, inertia: ["Jr/2", "Jr/2", Jr], position: [x, y, R],
     orientation: [{body_z: "theta + psi"}]}
  - {name: front_truck, type: rigid, mass: mw, inertia: [Jw, Jw, Jw],
     position: ["x + lf*cos(theta)", "y + lf*sin(theta)", R], orientation: [{body_z: "theta + phi"}]}
  - {name: back_truck, type: rigid, mass: mw, inertia: [Jw, Jw, Jw],
     position: ["x - lb*cos(theta)", "y - lb*sin(theta)", R], orientation: [{body_z: "theta - phi"}]}
torques:
  - {body: rotor, torque: [0, 0, tau_r], frame: body}
  - {body: board, torque: [0, 0, "-tau_r"], frame: body}
  - {body: front_truck, torque: [0, 0, tau_s], frame: body}
  - {body: back_truck, torque: [0, 0, "-tau_s"], frame: body}
rolling:
  - body: front_truck
    contact: ["x + lf*cos(theta)", "y + lf*sin(theta)", 0]
    directions: [["-sin(theta + phi)", "cos(theta + phi)", 0]]
    names: [front_slip]
  - body: back_truck
    contact: ["x - lb*cos(theta)", "y - lb*sin(theta)", 0]
    directions: [["-sin(theta - phi)", "cos(theta - phi)", 0]]
    names: [back_slip]
quasi_velocities:
  v: "cos(theta)*x' + sin(theta)*y'"
  w_r: "psi'"
  w_s: "phi'"
