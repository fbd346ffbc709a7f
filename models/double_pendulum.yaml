# Planar double pendulum of two point masses on massless rods, angles from the downward vertical:
# J. R. Taylor, "Classical Mechanics", University Science Books 2005, Sec. 11.4 (Eqs. 11.38-11.41).
# No constraints: Maggi's equations reduce to Lagrange's (m = 0, A = 1). Gravity as applied forces.
name: double_pendulum
coordinates: [th1, th2]
parameters: {m1: 1.0, m2: 1.0, l1: 1.0, l2: 1.0, g: 9.81}
bodies:
  - {name: bob1, type: particle, mass: m1, position: ["l1*sin(th1)", "-l1*cos(th1)"]}
  - {name: bob2, type: particle, mass: m2, position: ["l1*sin(th1) + l2*sin(th2)", "-l1*cos(th1) - l2*cos(th2)"]}
forces:
  - {body: bob1, force: [0, "-m1*g"]}
  - {body: bob2, force: [0, "-m2*g"]}
quasi_velocities:
  w1: "th1'"
  w2: "th2'"
