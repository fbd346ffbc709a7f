# Point pendulum in Cartesian coordinates with its holonomic constraint x^2 + y^2 = l^2:
# the index-3 DAE of E. Hairer, G. Wanner, "Solving Ordinary Differential Equations II",
# 2nd ed., Springer 1996, Sec. VII.1 (the pendulum, Eq. 1.46). The pivot is at the origin, y is up,
# the bob has mass m; the speed v = (x y' - y x')/l is the bob's velocity along the circle
# (v = l theta' with x = l sin(theta), y = -l cos(theta)). The string force is the reaction
# Q^(r) = lambda (2x, 2y) (Eq. 16), of magnitude m (l theta'^2 + g cos(theta)).
name: cartesian_pendulum
coordinates: [x, y]
parameters: {m: 1.0, l: 1.0, g: 9.81}
bodies:
  - {name: bob, type: particle, mass: m, position: [x, y]}
potential_energy: "m*g*y"
holonomic_constraints:
  - {name: string, expression: "x^2 + y^2 - l^2"}
quasi_velocities:
  v: "(x*y' - y*x')/l"
