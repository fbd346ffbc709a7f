# The Chaplygin sleigh (models/sled.yaml) moving straight ahead at v = 1 (maggi-gen linearize):
# eigenvalues 0 (the speed v, conserved to first order) and -m s v / I (Papastavridis' (85)-(86)
# linearized at w = 0): stable for s > 0 (mass centre ahead of the blade), unstable for s < 0.
#   build/maggi-gen linearize models/scenes/linearize/sled_straight.yaml --sweep s=-0.5:0.5:101
model: ../../sled.yaml
parameters: {m: 1.0, I: 0.4, s: 0.25}
operating_point:
  coordinates: {x: 0, y: 0, phi: 0}
  speeds: {v: 1, w: 0}
