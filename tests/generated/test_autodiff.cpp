// The emitted kernels on automatic-differentiation scalars (issue 15: autodiff-ready code), and the
// emitted jacobian / input_jacobian against them and against a closed form.
#include <catch2/catch.hpp>
#include <cmath>

#include "autodiff_models.hpp"
#include "emitted_models.hpp"
#include "support/random.hpp"
#include "support/tolerance.hpp"

using maggi::test::AutodiffModel;
using maggi::test::emitted_model;
using maggi::test::EmittedModel;

namespace {

struct Draw : maggi::test::Draw {
  Draw() : maggi::test::Draw(20261215) {}
};

// A random state and input: coordinates and speeds in [-1.2, 1.2] (as the Jacobian test of
// test_generated.cpp: away from the library models' singular sets), inputs in [-2, 2].
void random_point(Draw& d, int ns, int nu, std::vector<double>& x, std::vector<double>& u) {
  x.resize(ns);
  u.resize(nu);
  for (auto& v : x) v = d(-1.2, 1.2);
  for (auto& v : u) v = d(-2, 2);
}

// Richardson-extrapolated central differences of rhs in the inputs (as the state Jacobian test of
// test_generated.cpp): truncation O(h^4) ~ 1e-12 at h = 1e-3, rounding ~ eps/h ~ 1e-13.
std::vector<double> input_differences(const EmittedModel& M, const std::vector<double>& x,
                                      const std::vector<double>& p, const std::vector<double>& u) {
  const int ns = M.n + M.k, r = M.n_inputs;
  std::vector<double> B(ns * r), fp(ns), fm(ns);
  for (int j = 0; j < r; ++j) {
    auto diff = [&](double h) {
      std::vector<double> up = u, out(ns);
      up[j] = u[j] + h;
      M.rhs(0.1, x.data(), p.data(), up.data(), fp.data());
      up[j] = u[j] - h;
      M.rhs(0.1, x.data(), p.data(), up.data(), fm.data());
      for (int i = 0; i < ns; ++i) out[i] = (fp[i] - fm[i]) / (2 * h);
      return out;
    };
    std::vector<double> d1 = diff(1e-3), d2 = diff(5e-4);
    for (int i = 0; i < ns; ++i) B[i * r + j] = (4 * d2[i] - d1[i]) / 3;
  }
  return B;
}

}  // namespace

// The emitted jacobian (symbolic or the header's own forward-mode AD, jacobian_kind) and Eigen's
// AutoDiffScalar on rhs differentiate the same function exactly, in different operation orders:
// they differ by rounding only, a few ulps per operation along the longest chain (at most a few
// hundred operations here) relative to the Jacobian's largest entry. 1e-12 relative to that scale
// leaves about 3 orders above double rounding (2.2e-16 x a few hundred) and is 4 orders below the
// 1e-8 at which the finite-difference test of test_generated.cpp would notice a wrong term.
TEST_CASE("emitted jacobian equals Eigen AutoDiffScalar's on rhs", "[generated][autodiff]") {
  for (const AutodiffModel& A : maggi::test::autodiff_models()) {
    const EmittedModel& M = emitted_model(A.name);
    DYNAMIC_SECTION(A.name << " (" << M.jacobian_kind << ")") {
      Draw d;
      const int ns = A.n_state;
      for (int trial = 0; trial < 20; ++trial) {
        std::vector<double> x, u, p = A.parameter_defaults;
        random_point(d, ns, A.n_inputs, x, u);
        std::vector<double> J(ns * ns), Jad(ns * ns), Bad(ns * A.n_inputs), col(ns);
        M.jacobian(0.1, x.data(), p.data(), u.data(), J.data());
        A.eigen_jacobians(0.1, x.data(), p.data(), u.data(), Jad.data(), Bad.data());
        MAGGI_CHECK_VECTORS_SCALED(J, Jad, 1e-12, A.name + " jacobian vs AutoDiffScalar", 1.0);
        // the test's own one-direction dual number gives the same columns (same tolerance)
        for (int j = 0; j < ns; ++j) {
          A.dual_column(0.1, x.data(), p.data(), u.data(), j, col.data());
          std::vector<double> Jj(ns);
          for (int i = 0; i < ns; ++i) Jj[i] = Jad[i * ns + j];
          MAGGI_CHECK_VECTORS_SCALED(col, Jj, 1e-12, A.name + " dual column " + std::to_string(j), 1.0);
        }
      }
    }
  }
}

TEST_CASE("emitted input_jacobian equals Eigen AutoDiffScalar's on rhs", "[generated][autodiff]") {
  for (const AutodiffModel& A : maggi::test::autodiff_models()) {
    const EmittedModel& M = emitted_model(A.name);
    DYNAMIC_SECTION(A.name) {
      REQUIRE(M.input_jacobian_kind == "forward-mode AD");
      Draw d;
      const int ns = A.n_state, r = A.n_inputs;
      for (int trial = 0; trial < 20; ++trial) {
        std::vector<double> x, u, p = A.parameter_defaults;
        random_point(d, ns, r, x, u);
        std::vector<double> B(ns * r), Bad(ns * r), Jad(ns * ns);
        M.input_jacobian(0.1, x.data(), p.data(), u.data(), B.data());
        A.eigen_jacobians(0.1, x.data(), p.data(), u.data(), Jad.data(), Bad.data());
        // both exact to rounding (tolerance as for the state Jacobian above)
        MAGGI_CHECK_VECTORS_SCALED(B, Bad, 1e-12, A.name + " input_jacobian vs AutoDiffScalar", 1.0);
      }
    }
  }
}

// Eqs. (84)-(86): m v' = K + m s w^2, I w' = M - m s v w with K = cos(phi) X + sin(phi) Y, so
// dv'/dX = cos(phi)/m, dv'/dY = sin(phi)/m, dw'/dM = 1/I and every other entry is 0 (the forces do
// not enter the kinematics). A few operations each: 1e-14 relative is ~50 ulps.
TEST_CASE("sled input_jacobian is the closed form of Eqs. (84)-(86)", "[generated][autodiff][sled]") {
  for (const char* name : {"sled", "sled_ns"}) {
    const EmittedModel& M = emitted_model(name);
    REQUIRE(M.input_names == std::vector<std::string>{"X", "Y", "M"});
    Draw d;
    for (int trial = 0; trial < 200; ++trial) {
      const int ns = M.n + M.k;
      std::vector<double> x, u, p{d(0.2, 5), d(0.1, 3), d(-1, 1)};
      random_point(d, ns, 3, x, u);
      const double m = p[0], I = p[1], s = p[2], phi = x[2];
      std::vector<double> B(ns * 3), expected(ns * 3, 0.0);
      if (M.formulation_kind == std::string("maggi")) {
        // x = [x, y, phi, v, w]
        expected[3 * 3 + 0] = std::cos(phi) / m;
        expected[3 * 3 + 1] = std::sin(phi) / m;
        expected[4 * 3 + 2] = 1 / I;
      } else {
        // x = [x, y, phi, x', y', phi']: x'' = cos(phi) v' + ..., so d(x'')/dX = cos^2(phi)/m +
        // sin^2(phi) s^2/I ... is not as short; check the (v, w) rows through the kinematics instead:
        // v' = cos(phi) x'' + sin(phi) y'' + (terms free of the inputs), w' = phi''.
        M.input_jacobian(0.1, x.data(), p.data(), u.data(), B.data());
        for (int j = 0; j < 3; ++j) {
          const double dv = std::cos(phi) * B[3 * 3 + j] + std::sin(phi) * B[4 * 3 + j], dw = B[5 * 3 + j];
          const double ev = j == 0   ? std::cos(phi) / m
                            : j == 1 ? std::sin(phi) / m
                                     : 0.0,
                       ew = j == 2 ? 1 / I : 0.0;
          const double scale = 1 / m + 1 / I;
          INFO(name << " input " << j << ": dv'/du " << dv << " vs " << ev << ", dw'/du " << dw << " vs "
                    << ew);
          CHECK(std::abs(dv - ev) <= 1e-13 * scale);
          CHECK(std::abs(dw - ew) <= 1e-13 * scale);
        }
        (void)s;
        continue;
      }
      M.input_jacobian(0.1, x.data(), p.data(), u.data(), B.data());
      MAGGI_CHECK_VECTORS_SCALED(B, expected, 1e-14, std::string(name) + " input_jacobian", 1 / m + 1 / I);
    }
  }
}

// Every emitted header (maggi, hadamard, null space, the part-function N = 16) has input_jacobian;
// against Richardson differences of rhs in the inputs, whose error is ~1e-12 (see above): 1e-8
// relative is far above it and far below any wrong term.
TEST_CASE("emitted input_jacobian agrees with finite differences of rhs", "[generated][autodiff]") {
  std::vector<const EmittedModel*> all;
  for (const auto& M : maggi::test::emitted_models()) all.push_back(&M);
  for (const auto& M : maggi::test::null_space_models()) all.push_back(&M);
  for (const EmittedModel* Mp : all) {
    const EmittedModel& M = *Mp;
    DYNAMIC_SECTION(M.name) {
      Draw d;
      for (int trial = 0; trial < 3; ++trial) {
        std::vector<double> x, u, p = M.parameter_defaults;
        random_point(d, M.n + M.k, M.n_inputs, x, u);
        std::vector<double> B((M.n + M.k) * M.n_inputs);
        M.input_jacobian(0.1, x.data(), p.data(), u.data(), B.data());
        MAGGI_CHECK_VECTORS(B, input_differences(M, x, p, u), 1e-8, M.name + " input_jacobian");
      }
    }
  }
}

// kinetic_energy compiles on AutoDiffScalar too: its gradient in the speeds is the generalized
// momentum, and it is symmetric in the sense T = 1/2 w . dT/dw for a T quadratic in the speeds
// (the library models here have no a_t terms): Euler's theorem, a check independent of the header.
TEST_CASE("kinetic_energy on AutoDiffScalar: Euler's theorem for T quadratic in the speeds",
          "[generated][autodiff]") {
  for (const AutodiffModel& A : maggi::test::autodiff_models()) {
    const EmittedModel& M = emitted_model(A.name);
    DYNAMIC_SECTION(A.name) {
      Draw d;
      const int ns = A.n_state;
      std::vector<double> x, u, p = A.parameter_defaults, g(ns);
      random_point(d, ns, A.n_inputs, x, u);
      A.eigen_energy_gradient(0.1, x.data(), p.data(), u.data(), g.data());
      double wg = 0;
      for (int i = M.n; i < ns; ++i) wg += x[i] * g[i];
      const double T = M.kinetic_energy(0.1, x.data(), p.data(), u.data());
      // a few dozen operations on O(1) values: 1e-13 relative to |T| + |w . dT/dw|
      CHECK(std::abs(T - wg / 2) <= 1e-13 * (std::abs(T) + std::abs(wg)));
    }
  }
}

// --jacobian tape (issue 11: Jacobians that cost no code size): rhs's kernel as a table run on
// dual numbers must give the header's own jacobian. rhs is the same code in both headers, so it
// is compared for equality (the same operations on the same inputs, in one translation unit).
// The Jacobians: the tape does the operations of rhs's code in its order with the arithmetic of
// the header's Dual, so against forward-mode AD of the code they agree to the last bit (measured:
// 0 on every model but rolling_disk and chaplygin_ball, whose libm pow and g++'s expansion of
// x^n round apart: 1e-14 of the scale); against a symbolic jacobian they differ by the rounding
// of two operation orders, as in the Eigen comparison above: 1e-12 of the Jacobian's scale.
TEST_CASE("the jacobian on rhs's tape is the header's own", "[generated][autodiff][tape]") {
  for (const maggi::test::TapeModel& T : maggi::test::tape_models()) {
    const EmittedModel& M = T.model;
    const EmittedModel& B = emitted_model(T.base);
    DYNAMIC_SECTION(M.name << " vs " << B.name << " (" << B.jacobian_kind << ")") {
      REQUIRE(M.jacobian_kind == "forward-mode AD on the rhs tape");
      REQUIRE(M.input_jacobian_kind == "forward-mode AD on the rhs tape");
      REQUIRE(M.n == B.n);
      REQUIRE(M.k == B.k);
      REQUIRE(M.n_inputs == B.n_inputs);
      Draw d;
      const int ns = M.n + M.k, r = M.n_inputs;
      for (int trial = 0; trial < 20; ++trial) {
        std::vector<double> x, u, p = M.parameter_defaults;
        random_point(d, ns, r, x, u);
        std::vector<double> f(ns), fb(ns), J(ns * ns), Jb(ns * ns), Bt(ns * r + 1), Bb(ns * r + 1);
        M.rhs(0.1, x.data(), p.data(), u.data(), f.data());
        B.rhs(0.1, x.data(), p.data(), u.data(), fb.data());
        CHECK(f == fb);
        // the tape itself, on double (the generic interpreter): rhs's value, the same operations
        // in the same order; they differ only where libm's pow and g++'s x^n round apart
        std::vector<double> ft(ns);
        T.rhs_on_tape(0.1, x.data(), p.data(), u.data(), ft.data());
        MAGGI_CHECK_VECTORS_SCALED(ft, f, 1e-12, M.name + " rhs_on_tape vs rhs", 1.0);
        M.jacobian(0.1, x.data(), p.data(), u.data(), J.data());
        B.jacobian(0.1, x.data(), p.data(), u.data(), Jb.data());
        MAGGI_CHECK_VECTORS_SCALED(J, Jb, 1e-12, M.name + " jacobian vs " + B.name, 1.0);
        M.input_jacobian(0.1, x.data(), p.data(), u.data(), Bt.data());
        B.input_jacobian(0.1, x.data(), p.data(), u.data(), Bb.data());
        MAGGI_CHECK_VECTORS_SCALED(Bt, Bb, 1e-12, M.name + " input_jacobian vs " + B.name, 1.0);
        // long double: the same derivatives one precision up (double's rounding is the difference)
        std::vector<long double> xl(x.begin(), x.end()), pl(p.begin(), p.end()), ul(u.begin(), u.end()),
            Jl(ns * ns);
        T.jacobian_long(0.1L, xl.data(), pl.data(), ul.data(), Jl.data());
        std::vector<double> Jld(Jl.begin(), Jl.end());
        MAGGI_CHECK_VECTORS_SCALED(J, Jld, 1e-12, M.name + " jacobian double vs long double", 1.0);
      }
    }
  }
}

// The rule of --jacobian auto (optimize.hpp): symbolic where it has at most 4x rhs's operations,
// else AD of rhs's code up to kTapeJacobianMinOps = 2000 rhs operations, else AD on rhs's tape.
TEST_CASE("--jacobian auto picks the tape for a large rhs only", "[generated][autodiff][tape]") {
  CHECK(emitted_model("sled").jacobian_kind == "symbolic");                                 // rhs 25 ops
  CHECK(emitted_model("ntrailer_N4").jacobian_kind == "forward-mode AD");                   // rhs 666 ops
  CHECK(emitted_model("ntrailer_N16").jacobian_kind == "forward-mode AD on the rhs tape");  // 6291 ops
  CHECK(emitted_model("ntrailer_N16").input_jacobian_kind == "forward-mode AD on the rhs tape");
  CHECK(emitted_model("ntrailer_N4").input_jacobian_kind == "forward-mode AD");
}
