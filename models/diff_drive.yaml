# Differential-drive mobile robot: a chassis on two independently driven wheels on one axle.
# Sources: R. Dhaouadi, A. Abu Hatab, "Dynamic modelling of differential-drive mobile robots using
# Lagrange and Newton-Euler methodologies: a unified framework", Adv. Robot. Autom. 2:107 (2013);
# B. Siciliano et al., "Robotics: Modelling, Planning and Control", Springer 2009, Sec. 11.2.
# (x, y) is the axle midpoint, theta the heading, phiR, phiL the wheel angles; the chassis' mass
# centre lies d ahead of the axle; wheels of radius r at +-b along the axle, axial inertia Ja,
# diametral Jd. The motor torques tau_R, tau_L act between chassis and wheel. Constraints: no
# lateral slip (one, the two wheels share it) and rolling of each wheel.
name: diff_drive
coordinates: [x, y, theta, phiR, phiL]
parameters: {mc: 10.0, Ic: 0.5, d: 0.1, mw: 0.5, Ja: 0.01, Jd: 0.005, r: 0.1, b: 0.25}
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
torques:   # about the axle (body y): on each wheel, and the reaction on the chassis
  - {body: wheel_R, torque: [0, tau_R, 0], frame: body}
  - {body: wheel_L, torque: [0, tau_L, 0], frame: body}
  - {body: chassis, torque: [0, "-tau_R - tau_L", 0], frame: body}
rolling:
  - body: wheel_R
    contact: ["x + b*sin(theta)", "y - b*cos(theta)", 0]
    directions: [["cos(theta)", "sin(theta)", 0], ["-sin(theta)", "cos(theta)", 0]]
    names: [roll_R, no_slip]
  - {names: [roll_L], body: wheel_L, contact: ["x - b*sin(theta)", "y + b*cos(theta)", 0], directions: [["cos(theta)", "sin(theta)", 0]]}
quasi_velocities:
  v: "cos(theta)*x' + sin(theta)*y'"
  w: "theta'"
