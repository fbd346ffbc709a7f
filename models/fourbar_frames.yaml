# The four-bar linkage of models/fourbar_cartesian.yaml (same coordinates, parameters, speed) with
# its pin joints stated as closures between named points: each bar i is a frame Fi turned by thi,
# its ends the points at -+Li/2 along Fi's x from its mass centre Gi; the closures O, B, C, D give
# the same 8 holonomic rows (the z components vanish identically and are dropped).
name: fourbar_frames
coordinates: [x1, y1, th1, x2, y2, th2, x3, y3, th3]
parameters: {m1: 0.6, m2: 2.0, m3: 1.6, L1: 0.3, L2: 1.0, L3: 0.8, d: 1.0, g: 9.81}
inputs: [tau]
frames:
  F1: {rotation: [{own_z: th1}]}
  F2: {rotation: [{own_z: th2}]}
  F3: {rotation: [{own_z: th3}]}
points:
  G1: {at: [x1, y1, 0]}
  G2: {at: [x2, y2, 0]}
  G3: {at: [x3, y3, 0]}
  A1: {from: G1, frame: F1, at: ["-L1/2", 0, 0]}
  B1: {from: G1, frame: F1, at: ["L1/2", 0, 0]}
  B2: {from: G2, frame: F2, at: ["-L2/2", 0, 0]}
  C2: {from: G2, frame: F2, at: ["L2/2", 0, 0]}
  C3: {from: G3, frame: F3, at: ["-L3/2", 0, 0]}
  D3: {from: G3, frame: F3, at: ["L3/2", 0, 0]}
  Dg: {at: [d, 0, 0]}
bodies:
  - {name: crank, type: planar, mass: m1, inertia: "m1*L1^2/12", point: G1, heading: th1}
  - {name: coupler, type: planar, mass: m2, inertia: "m2*L2^2/12", point: G2, heading: th2}
  - {name: rocker, type: planar, mass: m3, inertia: "m3*L3^2/12", point: G3, heading: th3}
potential_energy: "g*(m1*y1 + m2*y2 + m3*y3)"
generalized_forces: {th1: tau}
closures:
  O: {points: [A1, O]}
  B: {points: [B1, B2]}
  C: {points: [C2, C3]}
  D: {points: [D3, Dg]}
quasi_velocities:
  w_crank: "th1'"
