# The four-body vehicle of models/vehicle.yaml (same coordinates, parameters, inputs and speeds)
# written with frames, points and wheels: every position is an offset in a frame, every
# orientation a rotation relative to a parent frame, and the contact points, the no-slip rows and
# the contact-height row are derived by the wheels. A is the chassis heading, F the steered fork
# (delta about A's z at the front axle), Wr and Wf the spinning wheels (about their frames' y).
# Each wheel gives z - r = 0 as its height row; the front wheel's is the rear's and is not repeated.
name: vehicle_frames
coordinates: [x, y, z, psi, delta, phi_r, phi_f]
parameters:
  {mc: 20.0, Jcx: 0.8, Jcy: 1.5, Jcz: 1.8, c: 0.45, h: 0.3, mf: 2.0, Jfx: 0.05, Jfy: 0.05, Jfz: 0.04, hf: 0.35,
   mw: 1.5, Ja: 0.03, Jd: 0.015, r: 0.3, L: 1.1, g: 9.81}
inputs: [tau, tau_s]
frames:
  A: {rotation: [{own_z: psi}]}
  F: {parent: A, origin: Pf, rotation: [{own_z: delta}]}
  Wr: {parent: A, rotation: [{own_y: phi_r}]}
  Wf: {parent: F, rotation: [{own_y: phi_f}]}
points:
  P: {at: [x, y, z]}                       # rear axle centre
  Pf: {from: P, frame: A, at: [L, 0, 0]}   # front axle centre
  Gc: {from: P, frame: A, at: [c, 0, h]}   # chassis mass centre
  Gf: {frame: F, at: [0, 0, hf]}           # fork mass centre (from F's origin Pf)
bodies:
  - {name: chassis, type: rigid, mass: mc, inertia: [Jcx, Jcy, Jcz], point: Gc, frame: A}
  - {name: fork, type: rigid, mass: mf, inertia: [Jfx, Jfy, Jfz], point: Gf, frame: F}
  - {name: rear_wheel, type: rigid, mass: mw, inertia: [Jd, Ja, Jd], point: P, frame: Wr}
  - {name: front_wheel, type: rigid, mass: mw, inertia: [Jd, Ja, Jd], point: Pf, frame: Wf}
potential_energy: "g*(mc*(z + h) + mf*(z + hf) + 2*mw*z)"
torques:
  - {body: rear_wheel, torque: [0, tau, 0], frame: Wr}
  - {body: chassis, torque: [0, "-tau", 0], frame: A}
  - {body: fork, torque: [0, 0, tau_s], frame: F}
  - {body: chassis, torque: [0, 0, "-tau_s"], frame: A}
wheels:
  rear: {body: rear_wheel, centre: P, axle: {frame: Wr, axis: y}, radius: r, rows: wheel}
  front: {body: front_wheel, centre: Pf, axle: {frame: Wf, axis: y}, radius: r, rows: wheel}
quasi_velocities:
  steer: "delta'"
  drive: "phi_r'"
