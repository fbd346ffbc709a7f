# Planar four-bar linkage in the bars' Cartesian coordinates (the "natural" or absolute coordinates
# of multibody codes): bar i has its mass centre (xi, yi) and angle thi, 9 coordinates tied by four
# pin joints, 8 holonomic rows, 1 degree of freedom. Ground pivots O = (0, 0) (crank, bar 1) and
# D = (d, 0) (rocker, bar 3); bar 2 is the coupler. Lengths L1 + L2 <= L3 + d (Grashof): the crank
# turns fully, and coupler and rocker are never aligned while it does (the singular set
# sin(th2 - th3) = 0 is outside the motion). Gravity along -y, a torque tau on the crank.
# The joint rows couple x2, y2, th2, x3, y3, th3 into one diagonal block of a of 6 rows, solved by
# structured elimination (README, "How the derivation avoids expression swell"). This file is the
# Hadamard form (Eqs. 36-43) with th1' independent; everything but the completion is
# models/fourbar_cartesian.yaml.
# Reference: P. E. Nikravesh, "Computer-Aided Analysis of Mechanical Systems", Prentice Hall 1988,
# Ch. 4-6 (absolute coordinates, revolute joint constraints).
name: fourbar_cartesian_dependent
coordinates: [x1, y1, th1, x2, y2, th2, x3, y3, th3]
parameters: {m1: 0.6, m2: 2.0, m3: 1.6, L1: 0.3, L2: 1.0, L3: 0.8, d: 1.0, g: 9.81}
inputs: [tau]
bodies:
  - {name: crank, type: planar, mass: m1, inertia: "m1*L1^2/12", position: [x1, y1], heading: th1}
  - {name: coupler, type: planar, mass: m2, inertia: "m2*L2^2/12", position: [x2, y2], heading: th2}
  - {name: rocker, type: planar, mass: m3, inertia: "m3*L3^2/12", position: [x3, y3], heading: th3}
potential_energy: "g*(m1*y1 + m2*y2 + m3*y3)"
generalized_forces: {th1: tau}
holonomic_constraints:
  - {name: O_x, expression: "x1 - L1/2*cos(th1)"}
  - {name: O_y, expression: "y1 - L1/2*sin(th1)"}
  - {name: B_x, expression: "x1 + L1/2*cos(th1) - x2 + L2/2*cos(th2)"}
  - {name: B_y, expression: "y1 + L1/2*sin(th1) - y2 + L2/2*sin(th2)"}
  - {name: C_x, expression: "x2 + L2/2*cos(th2) - x3 + L3/2*cos(th3)"}
  - {name: C_y, expression: "y2 + L2/2*sin(th2) - y3 + L3/2*sin(th3)"}
  - {name: D_x, expression: "x3 + L3/2*cos(th3) - d"}
  - {name: D_y, expression: "y3 + L3/2*sin(th3)"}
dependent: [x1, y1, x2, y2, th2, x3, y3, th3]
