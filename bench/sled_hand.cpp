// Hand-written right-hand side of the Chaplygin sleigh (knife edge), the reference point for the
// per-call time of the emitted code.  Papastavridis, Sec. V, eqs. (85)-(86):
//   m v' - m s w^2 = cos(phi) X + sin(phi) Y          (85)
//   m s v w + I w' = M,   I about the contact point C  (86)
// kinematics x' = cos(phi) v, y' = sin(phi) v, phi' = w.  State x = (x, y, phi, v, w) as emitted.
#include <cmath>

namespace {
double m = 1, I = 0.4, s = 0.25, X = 0, Y = 0, M = 0;
}

// p = (m, I, s), u = (X, Y, M)
extern "C" void hand_set(const double* p, const double* u) {
  m = p[0], I = p[1], s = p[2];
  X = u[0], Y = u[1], M = u[2];
}

extern "C" void hand_rhs(double /*t*/, const double* x, double* xdot) {
  const double c = std::cos(x[2]), sn = std::sin(x[2]), v = x[3], w = x[4];
  xdot[0] = c * v;
  xdot[1] = sn * v;
  xdot[2] = w;
  xdot[3] = (c * X + sn * Y) / m + s * w * w;  // (85)
  xdot[4] = (M - m * s * v * w) / I;           // (86)
}
