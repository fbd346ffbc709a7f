# The snakeboard (Lewis, Ostrowski, Murray, Burdick, ICRA 1994; Bloch, "Nonholonomic Mechanics and
# Control", Sec. 1.9) written with frames, points, joints and wheels: a board (mass mb, moment Jb
# about the vertical through its centre G), a rotor at G turned by psi against the board (mr, Jr),
# and two trucks (mw, Jw each) steered about the vertical at the axles Pf, Pb, lf ahead of and lb
# behind G, coupled as in the classic snakeboard: the front truck turns by phi, the back one by -phi
# (one coordinate, two joints). Each truck's wheel pair is a knife edge: its axle centre cannot move
# along the axle (no lateral slip); the wheels' spin about the axle is not modelled (their inertia
# about it is neglected, as in the literature), so the trucks' frames do not spin. The board rides
# at the wheel radius R above the ground, so the contact height is identically zero (no height row).
# The motion is planar: only the moments about the vertical enter (the others are plausible values).
#
# Coordinates (x, y, theta, psi, phi), 2 knife-edge rows, 3 speeds: v the board's forward speed
# (along its axis, through G), the rotor rate and the steering rate. The rows make the board's
# lateral velocity at G and its turning rate follow from v:
#   theta' = 2 v tan(phi) / (lf + lb),  v_lateral = (lb - lf) theta' / 2,
# singular only where cos(phi) = 0 (a truck across the board). tau_r drives the rotor against the
# board; tau_s turns the front truck by +tau_s and the back one by -tau_s about the vertical (their
# reactions on the board cancel), a generalized force 2 tau_s on phi. Parameters: a robot-sized
# board (0.6 m between axles, 3.8 kg). The same system in expanded scalars:
# models/snakeboard_scalar.yaml; checked against Routh-Voss written by hand in
# tests/run/test_snakeboard.cpp.
name: snakeboard
coordinates: [x, y, theta, psi, phi]
parameters: {mb: 2.0, Jb: 0.1, mr: 1.0, Jr: 0.05, mw: 0.4, Jw: 0.004, lf: 0.3, lb: 0.3, R: 0.04}
inputs: [tau_r, tau_s]
frames:
  B: {origin: G, rotation: [{own_z: theta}]}   # the board
joints:
  rotor: {type: revolute, parent: B, child: Rr, axis: z, coordinate: psi}
  front_steer: {type: revolute, parent: B, child: Tf, at: Pf, axis: z, coordinate: phi}
  back_steer: {type: revolute, parent: B, child: Tb, at: Pb, axis: z, coordinate: "-phi"}
points:
  G: {at: [x, y, R]}
  Pf: {frame: B, at: [lf, 0, 0]}
  Pb: {frame: B, at: ["-lb", 0, 0]}
bodies:
  - {name: board, type: rigid, mass: mb, inertia: ["Jb/10", Jb, Jb], point: G, frame: B}
  - {name: rotor, type: rigid, mass: mr, inertia: ["Jr/2", "Jr/2", Jr], point: G, frame: Rr}
  - {name: front_truck, type: rigid, mass: mw, inertia: [Jw, Jw, Jw], point: Pf, frame: Tf}
  - {name: back_truck, type: rigid, mass: mw, inertia: [Jw, Jw, Jw], point: Pb, frame: Tb}
torques:
  - {body: rotor, torque: [0, 0, tau_r], frame: Rr}
  - {body: board, torque: [0, 0, "-tau_r"], frame: B}
  - {body: front_truck, torque: [0, 0, tau_s], frame: Tf}
  - {body: back_truck, torque: [0, 0, "-tau_s"], frame: Tb}
wheels:
  front: {body: front_truck, centre: Pf, axle: {frame: Tf, axis: y}, radius: R, no_slip: lateral}
  back: {body: back_truck, centre: Pb, axle: {frame: Tb, axis: y}, radius: R, no_slip: lateral}
quasi_velocities:
  v: "cos(theta)*x' + sin(theta)*y'"
  w_r: "psi'"
  w_s: "phi'"
