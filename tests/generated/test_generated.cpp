// The emitted headers, compiled, against (a) the paper's hand-derived sled equations (84)-(86) and
// (b) the Routh-Voss multiplier formulation assembled independently from the model file.
#include <catch2/catch.hpp>

#include <atomic>
#include <cmath>
#include <new>
#include <random>

#include "emitted_models.hpp"
#include "support/allocation_counter.hpp"
#include "support/routh_voss.hpp"
#include "support/random.hpp"
#include "support/tolerance.hpp"

using maggi::test::emitted_model;
using maggi::test::EmittedModel;

namespace {

// One seed per file: the draws of a failing test replay exactly.
struct Draw : maggi::test::Draw {
  Draw() : maggi::test::Draw(20261214) {}
};

// The paper's sled, Eqs. (84)-(86): m v' - m s w^2 = K, m s v w + I w' = M,
// N^(r) = m v w + m s w' - N, with K = cos X + sin Y and N = -sin X + cos Y.
void sled_by_hand(const double* x, double m, double I, double s, double X, double Y, double M, double* xdot,
                  double& Nr, double& Nr_terms) {
  double phi = x[2], v = x[3], w = x[4];
  double K = std::cos(phi) * X + std::sin(phi) * Y, N = -std::sin(phi) * X + std::cos(phi) * Y;
  double vd = (K + m * s * w * w) / m, wd = (M - m * s * v * w) / I;
  xdot[0] = std::cos(phi) * v;
  xdot[1] = std::sin(phi) * v;
  xdot[2] = w;
  xdot[3] = vd;
  xdot[4] = wd;
  Nr = m * v * w + m * s * wd - N;
  Nr_terms = std::abs(m * v * w) + std::abs(m * s * wd) + std::abs(N);
}

}  // namespace


TEST_CASE("emitted sled agrees with the paper's (84)-(86) at random states", "[generated][sled]") {
  const EmittedModel& M = emitted_model("sled");
  REQUIRE(M.n == 3);
  REQUIRE(M.k == 2);
  REQUIRE(M.state_names == std::vector<std::string>{"x", "y", "phi", "v", "w"});
  Draw d;
  for (int trial = 0; trial < 5000; ++trial) {
    double x[5] = {d(-10, 10), d(-10, 10), d(-M_PI, M_PI), d(-3, 3), d(-3, 3)};
    double p[3] = {d(0.2, 5), d(0.1, 3), d(-1, 1)}, u[3] = {d(-5, 5), d(-5, 5), d(-5, 5)};
    double xd[5], lam[1], ref[5], Nr, Nr_terms;
    M.rhs(0.0, x, p, u, xd);
    M.reactions(0.0, x, p, u, lam);
    sled_by_hand(x, p[0], p[1], p[2], u[0], u[1], u[2], ref, Nr, Nr_terms);
    // Both sides evaluate a few dozen operations with O(1) inputs: 1e-12 relative to the vector's
    // magnitude leaves three orders above double rounding (~1e-15) and catches any wrong term.
    MAGGI_CHECK_VECTORS(std::vector<double>(xd, xd + 5), std::vector<double>(ref, ref + 5), 1e-12, "xdot");
    MAGGI_CHECK_VECTORS_SCALED(std::vector<double>(lam, lam + 1), std::vector<double>{Nr}, 1e-12, "lambda", Nr_terms);
  }
}

TEST_CASE("emitted Hadamard-form sled agrees with (84)-(86) away from cos(phi) = 0", "[generated][sled]") {
  const EmittedModel& M = emitted_model("sled_dependent");
  REQUIRE(M.state_names == std::vector<std::string>{"x", "y", "phi", "x_dot", "phi_dot"});
  Draw d;
  for (int trial = 0; trial < 5000; ++trial) {
    double phi = d(-M_PI, M_PI);
    if (std::abs(std::cos(phi)) < 0.2) continue;  // the form's singular set, and its 1/cos amplification
    double v = d(-3, 3), w = d(-3, 3);
    double xq[5] = {d(-10, 10), d(-10, 10), phi, v, w};
    double p[3] = {d(0.2, 5), d(0.1, 3), d(-1, 1)}, u[3] = {d(-5, 5), d(-5, 5), d(-5, 5)};
    double ref[5], Nr, Nr_terms;
    sled_by_hand(xq, p[0], p[1], p[2], u[0], u[1], u[2], ref, Nr, Nr_terms);
    // the same motion in the Hadamard state [x, y, phi, x', phi']
    double xh[5] = {xq[0], xq[1], phi, std::cos(phi) * v, w};
    double expected[5] = {ref[0], ref[1], ref[2], -std::sin(phi) * w * v + std::cos(phi) * ref[3], ref[4]};
    double xd[5], lam[1];
    M.rhs(0.0, xh, p, u, xd);
    M.reactions(0.0, xh, p, u, lam);
    // 1/cos(phi) <= 5 amplifies rounding at most fivefold: 1e-12 still holds with margin.
    MAGGI_CHECK_VECTORS(std::vector<double>(xd, xd + 5), std::vector<double>(expected, expected + 5), 1e-12, "xdot");
    // Eq. (54): lambda = E_y - Q_y = Q^(r)_y = N^(r) cos(phi)
    MAGGI_CHECK_VECTORS_SCALED(std::vector<double>(lam, lam + 1), std::vector<double>{Nr * std::cos(phi)}, 1e-12,
                               "lambda", Nr_terms);
  }
}

TEST_CASE("every emitted model agrees with the Routh-Voss multiplier formulation", "[generated][routh-voss]") {
  for (const auto& M : maggi::test::emitted_models()) {
    DYNAMIC_SECTION(M.name) {
      maggi::test::RouthVoss rv(std::string(MAGGI_SOURCE_DIR) + "/models/" + M.model_file);
      REQUIRE(rv.n() == M.n);
      REQUIRE(rv.m() == M.m);
      Draw d;
      int states = M.n > 10 ? 8 : 40;
      for (int trial = 0; trial < states; ++trial) {
        std::vector<double> x(M.n + M.k), p = M.parameter_defaults, u(M.n_inputs);
        for (int i = 0; i < M.n; ++i) x[i] = d(-3, 3);
        if (M.name == "sled_dependent") x[2] = d(-1.2, 1.2);  // away from its singular set
        if (M.name == "turntable_ball") x[3] = d(-1.2, 1.2);  // cos(b) = 0: the Euler angles' singular set
        if (M.name == "rolling_disk") x[3] = d(-1.2, 1.2);    // cos(theta) = 0: the disk flat, yaw = spin axis
        if (M.name.rfind("vehicle", 0) == 0) x[4] = d(-1.2, 1.2);  // cos(delta) = 0: the front wheel across
        if (M.name.rfind("fourbar", 0) == 0)  // sin(th2 - th3) = 0: coupler and rocker aligned
          while (std::abs(std::sin(x[5] - x[8])) < 0.3) x[8] = d(-3, 3);
        if (M.name == "chaplygin_ball") x[3] = d(-1.2, 1.2);  // cos(theta) = 0: the Euler angles' singular set
        for (int b = 0; b < M.k; ++b) x[M.n + b] = d(-2, 2);
        for (auto& pi : p) pi *= d(0.7, 1.4);  // perturbed defaults keep masses and lengths positive
        for (auto& ui : u) ui = d(-3, 3);
        std::vector<double> xd(M.n + M.k), lam(M.m), rxd, rlam;
        M.rhs(0.3, x.data(), p.data(), u.data(), xd.data());
        M.reactions(0.3, x.data(), p.data(), u.data(), lam.data());
        rv.evaluate(0.3, x, p, u, rxd, rlam);
        // Two formulations, each with O(n^2) rounding steps and a saddle-point solve whose
        // condition number grows with N: 1e-10 relative (the bound) has ample margin.
        MAGGI_CHECK_VECTORS(xd, rxd, 1e-10, M.name + " xdot");
        MAGGI_CHECK_VECTORS(lam, rlam, 1e-10, M.name + " lambda");
        std::vector<double> res(M.m);
        M.constraint_residuals(0.3, x.data(), p.data(), u.data(), res.data());
        for (double r : res) CHECK(std::abs(r) < 1e-12);  // w_dep = 0 by construction, up to rounding
      }
    }
  }
}

TEST_CASE("no spurious singularity: rhs is finite and smooth across th0 = pi/2 (phi = pi/2)", "[generated][singular]") {
  for (const char* name : {"sled", "ntrailer_N1", "ntrailer_N4", "ntrailer_N16"}) {
    const EmittedModel& M = emitted_model(name);
    DYNAMIC_SECTION(name) {
      Draw d;
      std::vector<double> x(M.n + M.k), p = M.parameter_defaults, u(M.n_inputs, 0.7);
      for (int i = 0; i < M.n; ++i) x[i] = d(-1, 1);
      for (int b = 0; b < M.k; ++b) x[M.n + b] = d(0.5, 1.5);
      const int heading = 2;  // phi of the sled, th0 of the trailer
      auto at = [&](double angle) {
        std::vector<double> y = x, xd(M.n + M.k);
        y[heading] = angle;
        M.rhs(0.0, y.data(), p.data(), u.data(), xd.data());
        return xd;
      };
      const double eps = 1e-6;
      auto mid = at(M_PI / 2), lo = at(M_PI / 2 - eps), hi = at(M_PI / 2 + eps);
      std::vector<double> avg(mid.size());
      for (size_t i = 0; i < mid.size(); ++i) {
        CHECK(std::isfinite(mid[i]));
        avg[i] = 0.5 * (lo[i] + hi[i]);
      }
      // A smooth function differs from the mean of its neighbours at +-eps by O(eps^2) = 1e-12;
      // a 1/cos(th0) pole would differ by O(1). The bound 1e-8 is the issue's.
      MAGGI_CHECK_VECTORS(mid, avg, 1e-8, std::string(name) + " at pi/2");
    }
  }
}

TEST_CASE("emitted rhs allocates nothing", "[generated][alloc]") {
  for (const auto& M : maggi::test::emitted_models()) {
    std::vector<double> x(M.n + M.k, 0.3), xd(M.n + M.k), p = M.parameter_defaults, u(M.n_inputs, 0.1);
    std::vector<double> lam(std::max(M.m, 1));
    long before = maggi::test::allocation_count();
    for (int i = 0; i < 10; ++i) {
      M.rhs(0.0, x.data(), p.data(), u.data(), xd.data());
      M.reactions(0.0, x.data(), p.data(), u.data(), lam.data());
    }
    long after = maggi::test::allocation_count();  // read before INFO, which allocates its message
    INFO(M.name);
    CHECK(after == before);
  }
}

TEST_CASE("emitted code is scalar-generic: long double and float agree with double", "[generated][scalar]") {
  for (const auto& M : maggi::test::emitted_models()) {
    const int ns = M.n + M.k;
    std::vector<double> x(ns), xd(ns), p = M.parameter_defaults, u(M.n_inputs, 0.4);
    for (int i = 0; i < ns; ++i) x[i] = 0.1 * (i + 1);
    std::vector<long double> xl(x.begin(), x.end()), xdl(ns), pl(p.begin(), p.end()), ul(u.begin(), u.end());
    std::vector<float> xf(x.begin(), x.end()), xdf(ns), pf(p.begin(), p.end()), uf(u.begin(), u.end());
    M.rhs(0.0, x.data(), p.data(), u.data(), xd.data());
    M.rhs_long(0.0L, xl.data(), pl.data(), ul.data(), xdl.data());
    M.rhs_float(0.0f, xf.data(), pf.data(), uf.data(), xdf.data());
    std::vector<double> from_long(xdl.begin(), xdl.end()), from_float(xdf.begin(), xdf.end());
    // long double is the more accurate: double must agree to its own rounding (1e-13 relative);
    // float to its (~1e-7, with a factor 50 for the operations of the larger models).
    MAGGI_CHECK_VECTORS(xd, from_long, 1e-13, M.name + " double vs long double");
    MAGGI_CHECK_VECTORS(from_float, xd, 5e-5, M.name + " float vs double");
  }
}

TEST_CASE("emitted Jacobian agrees with finite differences of rhs", "[generated][jacobian]") {
  for (const auto& M : maggi::test::emitted_models()) {
    DYNAMIC_SECTION(M.name) {
      const int ns = M.n + M.k;
      Draw d;
      for (int trial = 0; trial < 5; ++trial) {
        std::vector<double> x(ns), p = M.parameter_defaults, u(M.n_inputs);
        for (auto& xi : x) xi = d(-1.2, 1.2);
        // near sin(th2 - th3) = 0 the four-bar's rates grow like 1/sin^k and so does the
        // differences' truncation error: keep the states where the check is meaningful
        if (M.name.rfind("fourbar", 0) == 0)
          while (std::abs(std::sin(x[5] - x[8])) < 0.5) x[8] = d(-3, 3);
        for (auto& ui : u) ui = d(-2, 2);
        std::vector<double> J(ns * ns), fd(ns * ns), fp(ns), fm(ns);
        M.jacobian(0.1, x.data(), p.data(), u.data(), J.data());
        // Richardson-extrapolated central differences: truncation O(h^4) = 1e-12 at h = 1e-3,
        // rounding ~ eps/h = 1e-13; a 1e-8 tolerance (relative to the Jacobian's scale) is
        // far below any wrong term and far above both errors.
        for (int j = 0; j < ns; ++j) {
          auto diff = [&](double h, std::vector<double>& out) {
            std::vector<double> y = x;
            y[j] = x[j] + h;
            M.rhs(0.1, y.data(), p.data(), u.data(), fp.data());
            y[j] = x[j] - h;
            M.rhs(0.1, y.data(), p.data(), u.data(), fm.data());
            out.resize(ns);
            for (int i = 0; i < ns; ++i) out[i] = (fp[i] - fm[i]) / (2 * h);
          };
          std::vector<double> d1, d2;
          diff(1e-3, d1);
          diff(5e-4, d2);
          for (int i = 0; i < ns; ++i) fd[i * ns + j] = (4 * d2[i] - d1[i]) / 3;
        }
        double tol = M.jacobian_kind == "symbolic" ? 1e-8 : 1e-6;  // central differences in the header: O(eps^(2/3))
        MAGGI_CHECK_VECTORS(J, fd, tol, M.name + " jacobian (" + M.jacobian_kind + ")");
      }
    }
  }
}
