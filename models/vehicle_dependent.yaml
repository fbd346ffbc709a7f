# Four-body vehicle on two rolling wheels (a bicycle-like cart that cannot lean): a chassis, a
# steering fork, a rear and a front wheel. (x, y, z) is the rear axle centre, psi the chassis
# heading, delta the steering angle of the fork about the vertical, phi_r, phi_f the wheel spins
# (about each wheel's axle, body y). Wheels of radius r, wheelbase L; the chassis' mass centre is
# c ahead of the rear axle and h above it, the fork's hf above the front axle.
# Constraints: the contact height z = r (a holonomic row, its reaction the normal load) and, for
# each wheel, rolling without slip along its heading and no lateral slip: 5 rows, 2 degrees of
# freedom (steering rate and rear spin). This file is the Hadamard form (Eqs. 36-43): the rows are
# solved for the dependent x', y', z', psi', phi_f', the speeds are delta' and phi_r'; a_D is 5 x 5
# and depends on q (det a_D = L r cos(delta): the front wheel across the wheelbase). Everything
# but the completion is models/vehicle.yaml (the two must give the same motion; a test checks).
# Gravity is along -z; tau drives the rear wheel against the chassis, tau_s steers the fork.
name: vehicle_dependent
coordinates: [x, y, z, psi, delta, phi_r, phi_f]
parameters:
  {mc: 20.0, Jcx: 0.8, Jcy: 1.5, Jcz: 1.8, c: 0.45, h: 0.3, mf: 2.0, Jfx: 0.05, Jfy: 0.05, Jfz: 0.04, hf: 0.35,
   mw: 1.5, Ja: 0.03, Jd: 0.015, r: 0.3, L: 1.1, g: 9.81}
inputs: [tau, tau_s]
bodies:
  - name: chassis
    type: rigid
    mass: mc
    inertia: [Jcx, Jcy, Jcz]
    position: ["x + c*cos(psi)", "y + c*sin(psi)", "z + h"]
    orientation: [{body_z: psi}]
  - name: fork
    type: rigid
    mass: mf
    inertia: [Jfx, Jfy, Jfz]
    position: ["x + L*cos(psi)", "y + L*sin(psi)", "z + hf"]
    orientation: [{body_z: psi}, {body_z: delta}]
  - name: rear_wheel
    type: rigid
    mass: mw
    inertia: [Jd, Ja, Jd]
    position: [x, y, z]
    orientation: [{body_z: psi}, {body_y: phi_r}]
  - name: front_wheel
    type: rigid
    mass: mw
    inertia: [Jd, Ja, Jd]
    position: ["x + L*cos(psi)", "y + L*sin(psi)", z]
    orientation: [{body_z: psi}, {body_z: delta}, {body_y: phi_f}]
potential_energy: "g*(mc*(z + h) + mf*(z + hf) + 2*mw*z)"
torques:
  - {body: rear_wheel, torque: [0, tau, 0], frame: body}
  - {body: chassis, torque: [0, "-tau", 0], frame: body}
  - {body: fork, torque: [0, 0, tau_s], frame: body}
  - {body: chassis, torque: [0, 0, "-tau_s"], frame: body}
holonomic_constraints:
  - {name: contact_height, expression: "z - r"}
rolling:
  - body: rear_wheel
    contact: [x, y, "z - r"]
    directions: [["cos(psi)", "sin(psi)", 0], ["-sin(psi)", "cos(psi)", 0]]
    names: [roll_r, slip_r]
  - body: front_wheel
    contact: ["x + L*cos(psi)", "y + L*sin(psi)", "z - r"]
    directions: [["cos(psi + delta)", "sin(psi + delta)", 0], ["-sin(psi + delta)", "cos(psi + delta)", 0]]
    names: [roll_f, slip_f]
dependent: [x, y, z, psi, phi_f]
