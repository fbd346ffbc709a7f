# The double pendulum hanging at rest (maggi-gen linearize --second-order): two normal modes,
# omega^2 = (g/l) (2 -+ sqrt(2)) for equal masses and lengths (Taylor, Sec. 11.4).
model: ../../double_pendulum.yaml
operating_point:
  coordinates: {th1: 0, th2: 0}
  speeds: {w1: 0, w2: 0}
