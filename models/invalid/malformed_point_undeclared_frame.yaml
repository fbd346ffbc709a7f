# A point whose offset is given in a frame that is never declared.
name: point_undeclared_frame
coordinates: [th]
parameters: {m: 1.0, l: 1.0}
frames:
  R: {rotation: [{own_z: th}]}
points:
  B: {frame: Q, at: [0, "-l", 0]}
bodies:
  - {name: bob, type: particle, mass: m, point: B}
