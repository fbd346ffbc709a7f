// The model library (models/*.yaml built from bodies and physical constraints), emitted and
// compiled, against closed-form results of each system that do not come from the Maggi pipeline:
// the same sled from a planar body, the pendulum's string force, the double pendulum's textbook
// accelerations, the ball on the turntable (2/7 of the table's rate), the rolling disk's steady
// circular motion, and the differential drive's straight run and turn in place.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <random>

#include "emitted_models.hpp"
#include "support/random.hpp"
#include "support/tolerance.hpp"

using maggi::test::emitted_model;
using maggi::test::EmittedModel;

namespace {

// One seed per file: the draws of a failing test replay exactly.
struct Draw : maggi::test::Draw {
  Draw() : maggi::test::Draw(4711) {}
};

std::vector<double> rhs(const EmittedModel& M, const std::vector<double>& x, const std::vector<double>& p,
                        const std::vector<double>& u, double t = 0) {
  std::vector<double> xd(M.n + M.k);
  M.rhs(t, x.data(), p.data(), u.data(), xd.data());
  return xd;
}
std::vector<double> reactions(const EmittedModel& M, const std::vector<double>& x, const std::vector<double>& p,
                              const std::vector<double>& u, double t = 0) {
  std::vector<double> l(M.m);
  M.reactions(t, x.data(), p.data(), u.data(), l.data());
  return l;
}

}  // namespace

TEST_CASE("sled_bodies (T from a planar body) gives the sled's equations", "[generated][models][sled]") {
  const EmittedModel& A = emitted_model("sled");
  const EmittedModel& B = emitted_model("sled_bodies");
  REQUIRE(A.state_names == B.state_names);
  REQUIRE(A.parameter_defaults == B.parameter_defaults);
  Draw d;
  for (int trial = 0; trial < 2000; ++trial) {
    std::vector<double> x{d(-10, 10), d(-10, 10), d(-M_PI, M_PI), d(-3, 3), d(-3, 3)};
    std::vector<double> p{d(0.2, 5), d(0.1, 3), d(-1, 1)}, u{d(-5, 5), d(-5, 5), d(-5, 5)};
    // The same few dozen operations in a different order: 1e-12 relative is three orders above rounding.
    MAGGI_CHECK_VECTORS(rhs(B, x, p, u), rhs(A, x, p, u), 1e-12, "xdot");
    MAGGI_CHECK_VECTORS_SCALED(reactions(B, x, p, u), reactions(A, x, p, u), 1e-12, "lambda", 10.0);
  }
}

TEST_CASE("Cartesian pendulum: Q^(r) = lambda (2x, 2y) is the string force m (l w^2 + g cos(theta))", "[generated][models]") {
  const EmittedModel& M = emitted_model("cartesian_pendulum");
  REQUIRE(M.state_names == std::vector<std::string>{"x", "y", "v"});
  Draw d;
  for (int trial = 0; trial < 1000; ++trial) {
    double m = d(0.2, 5), l = d(0.3, 3), g = d(1, 20), th = d(-M_PI, M_PI), w = d(-4, 4);
    std::vector<double> x{l * std::sin(th), -l * std::cos(th), l * w}, p{m, l, g}, u;
    auto xd = rhs(M, x, p, u);
    auto lam = reactions(M, x, p, u);
    // The string pulls the bob towards the pivot with tension m (l w^2 + g cos(theta)).
    double tension = m * (l * w * w + g * std::cos(th));
    std::vector<double> Qr{lam[0] * 2 * x[0], lam[0] * 2 * x[1]}, string{-tension * x[0] / l, -tension * x[1] / l};
    // A handful of operations on O(1..100) values: 1e-12 of the terms' magnitude.
    MAGGI_CHECK_VECTORS_SCALED(Qr, string, 1e-12, "Q^(r)", m * (l * w * w + g));
    // and the motion along the circle: x' = l w cos(theta), y' = l w sin(theta), (l theta')' = -g sin(theta)
    std::vector<double> expected{l * w * std::cos(th), l * w * std::sin(th), -g * std::sin(th)};
    MAGGI_CHECK_VECTORS_SCALED(xd, expected, 1e-12, "xdot", g + l * w * w);
  }
}

TEST_CASE("double pendulum: the textbook accelerations", "[generated][models]") {
  const EmittedModel& M = emitted_model("double_pendulum");
  Draw d;
  for (int trial = 0; trial < 1000; ++trial) {
    double m1 = d(0.2, 3), m2 = d(0.2, 3), l1 = d(0.3, 2), l2 = d(0.3, 2), g = d(1, 20);
    double t1 = d(-M_PI, M_PI), t2 = d(-M_PI, M_PI), w1 = d(-3, 3), w2 = d(-3, 3);
    std::vector<double> x{t1, t2, w1, w2}, p{m1, m2, l1, l2, g}, u;
    // Eliminated form of Taylor's (11.41), e.g. as in myphysicslab's double pendulum.
    double den = 2 * m1 + m2 - m2 * std::cos(2 * t1 - 2 * t2);
    double a1 = (-g * (2 * m1 + m2) * std::sin(t1) - m2 * g * std::sin(t1 - 2 * t2) -
                 2 * std::sin(t1 - t2) * m2 * (w2 * w2 * l2 + w1 * w1 * l1 * std::cos(t1 - t2))) /
                (l1 * den);
    double a2 = 2 * std::sin(t1 - t2) *
                (w1 * w1 * l1 * (m1 + m2) + g * (m1 + m2) * std::cos(t1) + w2 * w2 * l2 * m2 * std::cos(t1 - t2)) /
                (l2 * den);
    // den >= 2 m1 > 0.4 keeps the division tame: 1e-11 relative to the terms (g/l up to ~70).
    MAGGI_CHECK_VECTORS_SCALED(rhs(M, x, p, u), (std::vector<double>{w1, w2, a1, a2}), 1e-11, "xdot",
                               (g + 9 * (l1 + l2)) / std::min(l1, l2));
  }
}

TEST_CASE("ball on a turntable: the centre's acceleration is 2/7 Omega e_z x v", "[generated][models][turntable]") {
  const EmittedModel& M = emitted_model("turntable_ball");
  REQUIRE(M.state_names == std::vector<std::string>{"x", "y", "a", "b", "c", "wx", "wy", "wz"});
  Draw d;
  for (int trial = 0; trial < 1000; ++trial) {
    double m = d(0.2, 5), r = d(0.05, 2), Om = d(-5, 5), t = d(0, 10);
    std::vector<double> x{d(-2, 2), d(-2, 2), d(-3, 3), d(-1.2, 1.2), d(-3, 3), d(-5, 5), d(-5, 5), d(-5, 5)};
    std::vector<double> p{m, r, Om}, u;
    auto xd = rhs(M, x, p, u, t);
    // v from the rolling constraints, its derivative through w' = xd[5..7]:
    // x' = r wy - Omega y, y' = -r wx + Omega x.
    double vx = xd[0], vy = xd[1];
    double ax = r * xd[6] - Om * vy, ay = -r * xd[5] + Om * vx;
    double k = 2.0 / 7.0 * Om;
    // 1/cos(b) <= 2.8 amplifies rounding in the angle rates only: 1e-11 relative.
    double scale = std::abs(Om) * (std::abs(vx) + std::abs(vy)) + r * 5;
    MAGGI_CHECK_VECTORS_SCALED((std::vector<double>{ax, ay, xd[7]}), (std::vector<double>{-k * vy, k * vx, 0.0}), 1e-11,
                               "centre acceleration, wz'", scale);
  }
}

TEST_CASE("ball on a turntable: RK4 over one period 7 pi / Omega returns the centre to its start",
          "[generated][models][turntable]") {
  const EmittedModel& M = emitted_model("turntable_ball");
  // r = 1 keeps the rolling rates ~0.1 rad/s, far from the Euler angles' singular set cos(b) = 0.
  const double Om = 2.0, r = 1.0;
  std::vector<double> p{1.0, r, Om}, u;
  std::vector<double> x{0.05, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};  // ball at rest, the table turning under it
  const double period = 2 * M_PI / (2.0 / 7.0 * Om);
  const int steps = 20000;
  const double h = period / steps;
  auto f = [&](double t, const std::vector<double>& y) { return rhs(M, y, p, u, t); };
  double t = 0, max_dev = 0, bmax = 0;
  // The circle: p + J v / k is its centre (J the quarter turn about z), constant along the motion.
  auto centre = [&](double tt, const std::vector<double>& y) {
    auto yd = f(tt, y);
    double k = 2.0 / 7.0 * Om;
    return std::array<double, 2>{y[0] - yd[1] / k, y[1] + yd[0] / k};
  };
  auto c0 = centre(0, x);
  for (int s = 0; s < steps; ++s) {
    auto k1 = f(t, x);
    std::vector<double> y(x.size());
    for (size_t i = 0; i < x.size(); ++i) y[i] = x[i] + h / 2 * k1[i];
    auto k2 = f(t + h / 2, y);
    for (size_t i = 0; i < x.size(); ++i) y[i] = x[i] + h / 2 * k2[i];
    auto k3 = f(t + h / 2, y);
    for (size_t i = 0; i < x.size(); ++i) y[i] = x[i] + h * k3[i];
    auto k4 = f(t + h, y);
    for (size_t i = 0; i < x.size(); ++i) x[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    t += h;
    auto c = centre(t, x);
    max_dev = std::max(max_dev, std::hypot(c[0] - c0[0], c[1] - c0[1]));
    bmax = std::max(bmax, std::abs(x[3]));
  }
  INFO("max |centre(t) - centre(0)| = " << max_dev << ", max |b| = " << bmax << ", end (" << x[0] << ", " << x[1] << ")");
  REQUIRE(bmax < 1.4);  // cos(b) > 0.17: the Euler angles stay clear of their singular set
  // RK4 with h = period / 20000 ~ 5e-4: local error ~h^5, global ~1e-13 over the period; 1e-9 m on a
  // circle of radius 0.175 m leaves a wide margin and still rules out any other rate than 2/7.
  CHECK(max_dev < 1e-9);
  CHECK(std::hypot(x[0] - 0.05, x[1]) < 1e-9);
}

TEST_CASE("rolling disk: steady circular motion satisfies the classical lean-spin-turn relation",
          "[generated][models][disk]") {
  const EmittedModel& M = emitted_model("rolling_disk");
  REQUIRE(M.state_names == std::vector<std::string>{"x", "y", "psi", "theta", "phi", "yaw_rate", "lean_rate", "spin_rate"});
  Draw d;
  for (int trial = 0; trial < 500; ++trial) {
    double m = d(0.2, 5), r = d(0.1, 2), g = d(1, 20);
    double th = d(-1.2, 1.2), Om = d(0.5, 5) * (d(0, 1) < 0.5 ? -1 : 1);
    double A = m * r * r / 4, C = m * r * r / 2;
    // (C + m r^2) (phi' + Omega sin th) Omega cos th = A Omega^2 sin th cos th - m g r sin th
    double w2 = (A * Om * Om * std::sin(th) * std::cos(th) - m * g * r * std::sin(th)) / ((C + m * r * r) * Om * std::cos(th));
    double spin = w2 - Om * std::sin(th);
    std::vector<double> x{d(-3, 3), d(-3, 3), d(-3, 3), th, d(-3, 3), Om, 0.0, spin}, p{m, r, g}, u;
    auto xd = rhs(M, x, p, u);
    // The accelerations vanish up to rounding of terms of size g/r and Omega^2, spin^2.
    double scale = g / r + Om * Om + spin * spin;
    for (int a = 5; a < 8; ++a) CHECK(std::abs(xd[a]) < 1e-11 * scale);
    // and off the relation the lean accelerates: the check is not vacuous.
    x[7] = spin + 0.5;
    auto off = rhs(M, x, p, u);
    CHECK(std::abs(off[6]) > 1e-6 * scale);
  }
}

TEST_CASE("differential drive: straight run and turn in place", "[generated][models][diff_drive]") {
  const EmittedModel& M = emitted_model("diff_drive");
  REQUIRE(M.state_names == std::vector<std::string>{"x", "y", "theta", "phiR", "phiL", "v", "w"});
  Draw d;
  for (int trial = 0; trial < 500; ++trial) {
    std::vector<double> p = M.parameter_defaults;
    for (auto& pi : p) pi *= d(0.7, 1.4);
    double mc = p[0], Ic = p[1], dd = p[2], mw = p[3], Ja = p[4], Jd = p[5], r = p[6], b = p[7];
    double tau = d(-2, 2);
    std::vector<double> x{d(-3, 3), d(-3, 3), d(-3, 3), d(-3, 3), d(-3, 3), d(-2, 2), 0.0};
    // Equal torques, no turning: (mc + 2 mw + 2 Ja / r^2) v' = 2 tau / r, w' = 0.
    auto xd = rhs(M, x, p, {tau, tau});
    double vdot = 2 * tau / r / (mc + 2 * mw + 2 * Ja / (r * r));
    MAGGI_CHECK_VECTORS_SCALED((std::vector<double>{xd[5], xd[6]}), (std::vector<double>{vdot, 0.0}), 1e-12, "v', w'",
                               std::abs(vdot));
    // Opposite torques from rest in translation: (Ic + mc d^2 + 2 mw b^2 + 2 Jd + 2 Ja b^2/r^2) w' = 2 b tau / r.
    x[5] = 0;
    x[6] = d(-2, 2);
    xd = rhs(M, x, p, {tau, -tau});
    double wdot = 2 * b * tau / r / (Ic + mc * dd * dd + 2 * mw * b * b + 2 * Jd + 2 * Ja * b * b / (r * r));
    CHECK(std::abs(xd[6] - wdot) < 1e-12 * (std::abs(wdot) + 1));
    // and the chassis' offset mass centre pulls v by mc d w^2 / (mc + 2 mw + 2 Ja / r^2)
    double vcen = mc * dd * x[6] * x[6] / (mc + 2 * mw + 2 * Ja / (r * r));
    CHECK(std::abs(xd[5] - vcen) < 1e-12 * (std::abs(vcen) + 1));
  }
}
