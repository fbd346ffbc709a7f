# Knife edge / Chaplygin sleigh from a planar body: Papastavridis, "Maggi's equations of motion and
# the determination of constraint reactions", J. Guidance 13(2), 1990, Sec. V, Eqs. (55)-(86).
# The same system, parameters and speeds as models/sled.yaml, with T formed from the body:
# G lies a distance s from the contact point C = (x, y) along the blade, I is the moment of
# inertia about C (so the central one is I - m s^2), and the blade forbids the velocity of the
# sled's material point at C across it (Eq. 57). X, Y act at C, M on the body.
name: sled_bodies
coordinates: [x, y, phi]
parameters: {m: 1.0, I: 0.4, s: 0.25}
inputs: [X, Y, M]
bodies:
  - {name: sled, type: planar, mass: m, inertia: "I - m*s^2", position: ["x + s*cos(phi)", "y + s*sin(phi)"], heading: phi}
forces:
  - {body: sled, point: [x, y], force: [X, Y]}
torques:
  - {body: sled, torque: M}
rolling:
  - {name: w_1, body: sled, contact: [x, y, 0], directions: [["-sin(phi)", "cos(phi)", 0]]}
quasi_velocities:
  v: "cos(phi)*x' + sin(phi)*y'"
  w: "phi'"
