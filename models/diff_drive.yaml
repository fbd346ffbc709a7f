# Differential-drive mobile robot: a chassis on two independently driven wheels on one axle.
# Sources: R. Dhaouadi, A. Abu Hatab, "Dynamic modelling of differential-drive mobile robots using
# Lagrange and Newton-Euler methodologies: a unified framework", Adv. Robot. Autom. 2:107 (2013);
# B. Siciliano et al., "Robotics: Modelling, Planning and Control", Springer 2009, Sec. 11.2.
# (x, y) is the axle midpoint, theta the heading, phiR, phiL the wheel angles; the chassis' mass
# centre lies d ahead of the axle; wheels of radius r at +-b along the axle, axial inertia Ja,
# diametral Jd. The motor torques tau_R, tau_L act between chassis and wheel. Constraints: no
# lateral slip (one, the two wheels share it) and rolling of each wheel.
# Effects (a scene enables some, models/scenes/diff_drive_*.yaml): drive (the motor torques),
# rolling_resistance, drag (quadratic air drag) and slope (gravity on a plane inclined by alpha
# about the y axis, rising along x). Their coefficients default to 0 (level ground, no losses),
# so the model's defaults are the drive alone; scenes set them.
name: diff_drive
coordinates: [x, y, theta, phiR, phiL]
parameters:
  {mc: 10.0, Ic: 0.5, d: 0.1, mw: 0.5, Ja: 0.01, Jd: 0.005, r: 0.1, b: 0.25,
   g: 9.81, alpha: 0, Crr: 0, we: 0.1, rho: 1.2, CdA: 0, ve: 0.1}
inputs: [tau_R, tau_L]
bodies:
  - {name: chassis, type: planar, mass: mc, inertia: Ic, position: ["x + d*cos(theta)", "y + d*sin(theta)"], heading: theta}
  - name: wheel_R
    type: rigid
    mass: mw
    inertia: [Jd, Ja, Jd]
    position: ["x + b*sin(theta)", "y - b*cos(theta)", r]
    orientation: [{body_z: theta}, {body_y: phiR}]
  - name: wheel_L
    type: rigid
    mass: mw
    inertia: [Jd, Ja, Jd]
    position: ["x - b*sin(theta)", "y + b*cos(theta)", r]
    orientation: [{body_z: theta}, {body_y: phiL}]
effects:
  drive:
    description: the motor torques, about the axle (body y) on each wheel, and their reaction on the chassis
    torques:
      - {body: wheel_R, torque: [0, tau_R, 0], frame: body}
      - {body: wheel_L, torque: [0, tau_L, 0], frame: body}
      - {body: chassis, torque: [0, "-tau_R - tau_L", 0], frame: body}
  rolling_resistance:
    # Coulomb-like: Crr times each wheel's normal load (mc + 2 mw) g cos(alpha) / 2 at the contact,
    # i.e. a torque Crr N r against the wheel's spin; sign(phi') smoothed as phi'/sqrt(phi'^2 + we^2)
    # so the right-hand side (and its Jacobian) stays smooth through rest.
    description: rolling resistance of each wheel, Crr N r against its spin
    torques:
      - {body: wheel_R, frame: body, torque: [0, "-Crr*(mc + 2*mw)*g*cos(alpha)/2*r*phiR'/sqrt(phiR'^2 + we^2)", 0]}
      - {body: wheel_L, frame: body, torque: [0, "-Crr*(mc + 2*mw)*g*cos(alpha)/2*r*phiL'/sqrt(phiL'^2 + we^2)", 0]}
  drag:
    # F = -rho/2 CdA |v| v at the axle midpoint (taken as the centre of pressure), with
    # |v| = sqrt(x'^2 + y'^2 + ve^2) smoothed at rest like the rolling resistance's sign.
    description: quadratic air drag on the chassis
    forces:
      - body: chassis
        point: [x, y]
        force: ["-rho/2*CdA*sqrt(x'^2 + y'^2 + ve^2)*x'", "-rho/2*CdA*sqrt(x'^2 + y'^2 + ve^2)*y'"]
  slope:
    # the plane rises by sin(alpha) per unit of x: V = g sin(alpha) (sum of mass times x of the mass centres)
    description: gravity along a plane inclined by alpha (rising along x)
    potential_energy: "g*sin(alpha)*(mc*(x + d*cos(theta)) + 2*mw*x)"
rolling:
  - body: wheel_R
    contact: ["x + b*sin(theta)", "y - b*cos(theta)", 0]
    directions: [["cos(theta)", "sin(theta)", 0], ["-sin(theta)", "cos(theta)", 0]]
    names: [roll_R, no_slip]
  - {names: [roll_L], body: wheel_L, contact: ["x - b*sin(theta)", "y + b*cos(theta)", 0], directions: [["cos(theta)", "sin(theta)", 0]]}
quasi_velocities:
  v: "cos(theta)*x' + sin(theta)*y'"
  w: "theta'"
