// The null-space formulation (issue 6): state (q, q'), Maggi's equations projected in the emitted
// code on an orthonormal null-space basis of a from a Householder QR. Checked against the
// Routh-Voss multiplier formulation in the same state, and at the singular set of the Hadamard
// partition, where it has none. Also the kernels every header has: potential_energy,
// position_residuals, constraint_matrix and pivots.
#include <catch2/catch.hpp>

#include <Eigen/Dense>
#include <cmath>

#include "emitted_models.hpp"
#include "support/random.hpp"
#include "support/routh_voss.hpp"
#include "support/tolerance.hpp"

using maggi::test::emitted_model;
using maggi::test::EmittedModel;

namespace {

struct Draw : maggi::test::Draw {
  Draw() : maggi::test::Draw(20261215) {}
};

// A state [q, q'] with q' admissible: a random q' minus its least-squares misfit a^+ (a q' + a_t).
std::vector<double> admissible_state(const EmittedModel& M, std::vector<double> q, const std::vector<double>& p,
                                     const std::vector<double>& u, Draw& d) {
  const int n = M.n, m = M.m;
  std::vector<double> x(2 * n, 0.0), a(m * n), r(m);
  std::copy(q.begin(), q.end(), x.begin());
  for (int i = 0; i < n; ++i) x[n + i] = d(-2, 2);
  if (m == 0) return x;
  M.constraint_matrix(0.3, x.data(), p.data(), u.data(), a.data());
  M.constraint_residuals(0.3, x.data(), p.data(), u.data(), r.data());
  Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> A(a.data(), m, n);
  Eigen::VectorXd dq = A.completeOrthogonalDecomposition().solve(Eigen::Map<Eigen::VectorXd>(r.data(), m));
  for (int i = 0; i < n; ++i) x[n + i] -= dq(i);
  return x;
}

}  // namespace

TEST_CASE("null-space headers agree with the Routh-Voss multiplier formulation", "[generated][null-space]") {
  for (const auto& M : maggi::test::null_space_models()) {
    DYNAMIC_SECTION(M.name) {
      REQUIRE(M.formulation_kind == "null_space");
      REQUIRE(M.k == M.n);  // the speeds are the q'
      maggi::test::RouthVoss rv(std::string(MAGGI_SOURCE_DIR) + "/models/" + M.model_file);
      Draw d;
      for (int trial = 0; trial < 30; ++trial) {
        std::vector<double> q(M.n), p = M.parameter_defaults, u(M.n_inputs);
        for (auto& qi : q) qi = d(-3, 3);
        if (M.name == "turntable_ball_ns") q[3] = d(-1.2, 1.2);  // cos(b) = 0: the Euler angles' own singularity
        if (M.name == "rolling_disk_ns") q[3] = d(-1.2, 1.2);    // (T degenerates there, in any formulation)
        for (auto& pi : p) pi *= d(0.7, 1.4);
        for (auto& ui : u) ui = d(-3, 3);
        std::vector<double> x = admissible_state(M, q, p, u, d);
        std::vector<double> xd(2 * M.n), lam(M.m), rxd, rlam, res(M.m);
        M.rhs(0.3, x.data(), p.data(), u.data(), xd.data());
        M.reactions(0.3, x.data(), p.data(), u.data(), lam.data());
        rv.evaluate_rates(0.3, x, p, u, rxd, rlam);
        // QR + LDL^T against Eigen's full-pivot LU of the saddle-point matrix: both backward
        // stable, O(n^2) rounding steps on O(1) data: 1e-10 relative leaves two decades of margin
        // for the condition of the saddle-point matrix at these random states.
        MAGGI_CHECK_VECTORS(xd, rxd, 1e-10, M.name + " xdot");
        MAGGI_CHECK_VECTORS(lam, rlam, 1e-10, M.name + " lambda");
        M.constraint_residuals(0.3, x.data(), p.data(), u.data(), res.data());
        for (double ri : res) CHECK(std::abs(ri) < 1e-12);  // the state was made admissible to rounding
      }
    }
  }
}

TEST_CASE("null space: no singular set where the Hadamard partition has one (sled at phi = pi/2)",
          "[generated][null-space][singular]") {
  const EmittedModel& H = emitted_model("sled_dependent");
  const EmittedModel& N = emitted_model("sled_dependent_ns");
  REQUIRE(H.formulation_kind == "hadamard");
  REQUIRE(H.n_pivots == 1);
  REQUIRE(N.n_pivots == 0);
  maggi::test::RouthVoss rv(std::string(MAGGI_SOURCE_DIR) + "/models/sled_dependent.yaml");
  std::vector<double> p = N.parameter_defaults, u{0.3, -0.2, 0.1};
  for (double phi : {M_PI / 2, -M_PI / 2, 3 * M_PI / 2}) {
    // the blade along y: y' carries all the motion, x' = 0
    std::vector<double> x{0.4, -0.1, phi, 0.0, 0.8 * std::sin(phi), 1.3}, xd(6), lam(1), rxd, rlam;
    N.rhs(0.0, x.data(), p.data(), u.data(), xd.data());
    N.reactions(0.0, x.data(), p.data(), u.data(), lam.data());
    rv.evaluate_rates(0.0, x, p, u, rxd, rlam);
    MAGGI_CHECK_VECTORS(xd, rxd, 1e-12, "xdot at the Hadamard singular set");  // well conditioned there
    MAGGI_CHECK_VECTORS(lam, rlam, 1e-12, "lambda at the Hadamard singular set");
    // the Hadamard form's pivot is cos(phi): zero to rounding here
    std::vector<double> xh{0.4, -0.1, phi, 0.0, 1.3}, piv(1);
    H.pivots(0.0, xh.data(), p.data(), u.data(), piv.data());
    CHECK(std::abs(piv[0]) < 1e-15);
  }
}

TEST_CASE("kernels of every header: V, f(q,t), the rows of a, pivots", "[generated][kernels]") {
  const EmittedModel& P = emitted_model("cartesian_pendulum");
  const EmittedModel& PN = emitted_model("cartesian_pendulum_ns");
  std::vector<double> p = P.parameter_defaults, u;  // m, l, g
  p = {1.7, 1.3, 9.81};
  for (const EmittedModel* M : {&P, &PN}) {
    REQUIRE(M->n_holonomic == 1);
    std::vector<double> x(M->n + M->k, 0.25);
    x[0] = 0.6, x[1] = -1.1;
    double f = 0;
    std::vector<double> a(2);
    M->position_residuals(0, x.data(), p.data(), u.data(), &f);
    M->constraint_matrix(0, x.data(), p.data(), u.data(), a.data());
    // exact arithmetic on short decimal data: a few ulps
    CHECK(std::abs(f - (0.6 * 0.6 + 1.1 * 1.1 - 1.3 * 1.3)) < 1e-15);
    CHECK(std::abs(a[0] - 1.2) < 1e-15);
    CHECK(std::abs(a[1] + 2.2) < 1e-15);
    CHECK(std::abs(M->potential_energy(0, x.data(), p.data(), u.data()) - 1.7 * 9.81 * -1.1) < 1e-13);
  }
  // a row that vanishes (the bob at the pivot: grad f = 0) is rank loss: NaN, never a finite guess
  std::vector<double> x0{0, 0, 0.1, 0.2}, xd(4);
  PN.rhs(0, x0.data(), p.data(), u.data(), xd.data());
  CHECK(std::isnan(xd[2]));
  CHECK(std::isnan(xd[3]));
  const EmittedModel& S = emitted_model("sled");
  CHECK(S.n_pivots == 0);
  CHECK(S.n_holonomic == 0);
  CHECK(S.potential_energy(0, std::vector<double>(5, 0.5).data(), S.parameter_defaults.data(),
                           std::vector<double>(3, 0.0).data()) == 0.0);
}
