// Issue 11, item 5: one model written with quasi_velocities and with dependent: (the Hadamard
// form) gives the same motion and the same reactions, and each header's pivots are det a_D; the
// Cartesian four-bar (a coupled block of 6 rows, solved by structured elimination in the emitted
// code) moves on its constraint manifold and conserves its energy. Both are also in the Routh-Voss
// comparison of every emitted model (test_generated.cpp).
#include <catch2/catch.hpp>

#include <Eigen/Dense>

#include <cmath>

#include "emitted_models.hpp"
#include "support/random.hpp"
#include "support/tolerance.hpp"

using maggi::test::emitted_model;
using maggi::test::EmittedModel;

namespace {

struct Draw : maggi::test::Draw {
  Draw() : maggi::test::Draw(1111) {}
};

std::vector<double> rhs(const EmittedModel& M, const std::vector<double>& x, const std::vector<double>& p,
                        const std::vector<double>& u) {
  std::vector<double> xd(M.n + M.k);
  M.rhs(0.2, x.data(), p.data(), u.data(), xd.data());
  return xd;
}

// The model's rows a (m x n) at x.
Eigen::MatrixXd rows(const EmittedModel& M, const std::vector<double>& x, const std::vector<double>& p,
                     const std::vector<double>& u) {
  std::vector<double> a(M.m * M.n);
  M.constraint_matrix(0.2, x.data(), p.data(), u.data(), a.data());
  Eigen::MatrixXd A(M.m, M.n);
  for (int r = 0; r < M.m; ++r)
    for (int c = 0; c < M.n; ++c) A(r, c) = a[r * M.n + c];
  return A;
}

// A state of the model away from its singular set: q in (-3, 3), speeds in (-2, 2).
std::vector<double> draw_state(const EmittedModel& M, Draw& d) {
  std::vector<double> x(M.n + M.k);
  for (int i = 0; i < M.n; ++i) x[i] = d(-3, 3);
  for (int b = 0; b < M.k; ++b) x[M.n + b] = d(-2, 2);
  if (M.name.rfind("vehicle", 0) == 0) x[4] = d(-1.2, 1.2);  // cos(delta) = 0
  if (M.name.rfind("fourbar", 0) == 0)                       // sin(th2 - th3) = 0
    while (std::abs(std::sin(x[5] - x[8])) < 0.3) x[8] = d(-3, 3);
  return x;
}

}  // namespace

TEST_CASE("quasi-velocity and Hadamard forms of one model: the same motion and reactions", "[generated][hadamard]") {
  for (const auto& [quasi, dep, dependent] :
       {std::tuple<const char*, const char*, std::vector<int>>{"vehicle", "vehicle_dependent", {0, 1, 2, 3, 6}},
        {"fourbar_cartesian", "fourbar_cartesian_dependent", {0, 1, 3, 4, 5, 6, 7, 8}}}) {
    DYNAMIC_SECTION(dep) {
      const EmittedModel& Q = emitted_model(quasi);
      const EmittedModel& H = emitted_model(dep);
      REQUIRE(H.formulation_kind == "hadamard");
      REQUIRE(Q.formulation_kind == "maggi");
      REQUIRE(Q.n == H.n);
      REQUIRE(Q.k == H.k);
      // Q's quasi-velocities are the independent q' in coordinate order, H's speeds: the state
      // maps by the identity (the names differ: steer, drive vs delta_dot, phi_r_dot)
      REQUIRE(Q.parameter_defaults == H.parameter_defaults);
      Draw d;
      for (int trial = 0; trial < 200; ++trial) {
        std::vector<double> x = draw_state(Q, d), p = Q.parameter_defaults, u(Q.n_inputs);
        for (auto& pi : p) pi *= d(0.7, 1.4);
        for (auto& ui : u) ui = d(-3, 3);
        // The same solve of a in a different order of operations; 1e-10 relative to the vector
        // (the Routh-Voss bound) leaves four orders of magnitude above the rounding of either.
        MAGGI_CHECK_VECTORS(rhs(H, x, p, u), rhs(Q, x, p, u), 1e-10, std::string(dep) + " xdot");
        // Q's lambda are the multipliers of the model's rows, H's those of the normalized rows
        // a_D^{-1} a of Eq. (40): lambda_H = a_D^T lambda
        std::vector<double> lq(Q.m), lh(H.m);
        Q.reactions(0.2, x.data(), p.data(), u.data(), lq.data());
        H.reactions(0.2, x.data(), p.data(), u.data(), lh.data());
        Eigen::MatrixXd A = rows(Q, x, p, u), aD(Q.m, Q.m);
        for (int j = 0; j < Q.m; ++j) aD.col(j) = A.col(dependent[j]);
        Eigen::VectorXd mapped = aD.transpose() * Eigen::Map<Eigen::VectorXd>(lq.data(), Q.m);
        MAGGI_CHECK_VECTORS(lh, std::vector<double>(mapped.data(), mapped.data() + Q.m), 1e-10,
                            std::string(dep) + " lambda");
        // the header's pivots are the factors of det a_D: here one block pivot, det a_D up to sign
        REQUIRE(H.n_pivots == 1);
        REQUIRE(Q.n_pivots == 1);
        double piv_h = 0, piv_q = 0;
        H.pivots(0.2, x.data(), p.data(), u.data(), &piv_h);
        Q.pivots(0.2, x.data(), p.data(), u.data(), &piv_q);
        const double det = aD.determinant();
        CHECK(std::abs(piv_h) == Approx(std::abs(det)).epsilon(1e-12));
        CHECK(piv_q == Approx(piv_h).epsilon(1e-12));
      }
    }
  }
}

TEST_CASE("Cartesian four-bar: RK4 through two crank turns stays on the joints and conserves energy",
          "[generated][hadamard][fourbar]") {
  for (const char* name : {"fourbar_cartesian", "fourbar_cartesian_dependent"}) {
    DYNAMIC_SECTION(name) {
      const EmittedModel& M = emitted_model(name);
      REQUIRE(M.n == 9);
      REQUIRE(M.m == 8);
      REQUIRE(M.n_holonomic == 8);
      const std::vector<double> p = M.parameter_defaults, u(M.n_inputs, 0.0);  // tau = 0: T + V conserved
      const double L1 = p[3], L2 = p[4], L3 = p[5], dd = p[6];
      // A configuration on the joints: crank angle th1, then C at distance L2 from B and L3 from D.
      const double th1 = 0.3, Bx = L1 * std::cos(th1), By = L1 * std::sin(th1);
      const double ex = dd - Bx, ey = -By, e = std::hypot(ex, ey);
      const double along = (L2 * L2 - L3 * L3 + e * e) / (2 * e), across = std::sqrt(L2 * L2 - along * along);
      const double Cx = Bx + (along * ex - across * ey) / e, Cy = By + (along * ey + across * ex) / e;
      const double th2 = std::atan2(Cy - By, Cx - Bx), th3 = std::atan2(-Cy, dd - Cx);
      std::vector<double> x{L1 / 2 * std::cos(th1), L1 / 2 * std::sin(th1), th1, (Bx + Cx) / 2, (By + Cy) / 2, th2,
                            (Cx + dd) / 2, Cy / 2, th3, 15.0};  // crank at 15 rad/s: it turns fully
      std::vector<double> f(8);
      M.position_residuals(0, x.data(), p.data(), u.data(), f.data());
      for (double r : f) REQUIRE(std::abs(r) < 1e-14);
      auto energy = [&](const std::vector<double>& y) {
        return M.kinetic_energy(0, y.data(), p.data(), u.data()) + M.potential_energy(0, y.data(), p.data(), u.data());
      };
      const double E0 = energy(x);
      const double h = 2e-4;
      double t = 0, max_res = 0, max_dE = 0, turned = 0;
      const int ns = M.n + M.k;
      auto F = [&](const std::vector<double>& y) {
        std::vector<double> yd(ns);
        M.rhs(0, y.data(), p.data(), u.data(), yd.data());
        return yd;
      };
      while (turned < 4 * M_PI) {
        auto k1 = F(x);
        std::vector<double> y(ns);
        for (int i = 0; i < ns; ++i) y[i] = x[i] + h / 2 * k1[i];
        auto k2 = F(y);
        for (int i = 0; i < ns; ++i) y[i] = x[i] + h / 2 * k2[i];
        auto k3 = F(y);
        for (int i = 0; i < ns; ++i) y[i] = x[i] + h * k3[i];
        auto k4 = F(y);
        const double before = x[2];
        for (int i = 0; i < ns; ++i) x[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
        turned += std::abs(x[2] - before);
        t += h;
        M.position_residuals(t, x.data(), p.data(), u.data(), f.data());
        for (double r : f) max_res = std::max(max_res, std::abs(r));
        max_dE = std::max(max_dE, std::abs(energy(x) - E0) / std::abs(E0));
        REQUIRE(t < 20);  // the crank must keep turning
      }
      WARN(name << ": two crank turns in " << t << " s, max joint residual " << max_res << ", max |dE|/E " << max_dE);
      // RK4 at h = 2e-4 s on rates up to ~20/s: h w ~ 4e-3, local error ~ (h w)^5 / 120 ~ 1e-14 per
      // step over ~5e3 steps (measured: joints 7e-13, energy 4e-11). The joints are kept only at
      // velocity level, so positions drift by the integration error alone: 1e-9 (m, and relative
      // energy) is 25x above the measured drift and far below any wrong rate (a wrong term in q'
      // moves a joint by ~h |q'| ~ 1e-3 per step).
      CHECK(max_res < 1e-9);
      CHECK(max_dE < 1e-9);
    }
  }
}

TEST_CASE("vehicle at rest: the contact-height row carries the weight", "[generated][hadamard]") {
  for (const char* name : {"vehicle", "vehicle_dependent"}) {
    const EmittedModel& M = emitted_model(name);
    REQUIRE(M.parameter_names[0] == "mc");
    REQUIRE(M.parameter_names[6] == "mf");
    REQUIRE(M.parameter_names[11] == "mw");
    REQUIRE(M.parameter_names[16] == "g");
    Draw d;
    for (int trial = 0; trial < 50; ++trial) {
      std::vector<double> x = draw_state(M, d), p = M.parameter_defaults, u(M.n_inputs, 0.0), lam(M.m);
      for (int b = 0; b < M.k; ++b) x[M.n + b] = 0;  // at rest, no torques
      M.reactions(0, x.data(), p.data(), u.data(), lam.data());
      // With quasi-velocities, row 1 is z - r = 0 (holonomic rows come before rolling ones); its
      // multiplier is the upward force on z, the weight of the four bodies. In the Hadamard form
      // the rows are those of Eq. (40), one per dependent velocity (x, y, z, psi, phi_f), and
      // lambda_z = E_z - Q_z (Eq. 54) is the same force. A handful of operations on O(100)
      // values: 1e-12 relative.
      const double weight = (p[0] + p[6] + 2 * p[11]) * p[16];
      CHECK(lam[M.formulation_kind == "hadamard" ? 2 : 0] == Approx(weight).epsilon(1e-12));
    }
  }
}
