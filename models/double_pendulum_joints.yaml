# The double pendulum of models/double_pendulum.yaml (same coordinates, parameters, speeds) built
# from revolute joints: the upper rod turns by th1 about N's z at O, the lower one by th2 (from the
# downward vertical, as there) about N's z at the upper bob; each bob hangs at its rod's length
# along the rod frame's -y.
name: double_pendulum_joints
coordinates: [th1, th2]
parameters: {m1: 1.0, m2: 1.0, l1: 1.0, l2: 1.0, g: 9.81}
joints:
  shoulder: {type: revolute, parent: N, child: R1, axis: z, coordinate: th1}
  elbow: {type: revolute, parent: N, child: R2, at: B1, axis: z, coordinate: th2}
points:
  B1: {frame: R1, at: [0, "-l1", 0]}
  B2: {frame: R2, at: [0, "-l2", 0]}
bodies:
  - {name: bob1, type: particle, mass: m1, point: B1}
  - {name: bob2, type: particle, mass: m2, point: B2}
forces:
  - {body: bob1, force: [0, "-m1*g"]}
  - {body: bob2, force: [0, "-m2*g"]}
quasi_velocities:
  w1: "th1'"
  w2: "th2'"
