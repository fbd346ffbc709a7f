# must fail: an input expression nested 65 levels deep (the limit is 64; 2e5 would overflow the stack)
model: ../../sled.yaml
inputs: {X: 0, M: "(((((((((((((((((((((((((((((((((((((((((((((((((((((((((((((((((0.1)))))))))))))))))))))))))))))))))))))))))))))))))))))))))))))))))"}
initial: {x: 0, y: 0, phi: 0, v: 0.3, w: 2.0}
t_end: 2
output_interval: 0.1
