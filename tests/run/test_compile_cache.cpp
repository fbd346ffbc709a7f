#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "run/session.hpp"
#include "support.hpp"

using namespace maggi::run;
using namespace maggi::run::test;
namespace fs = std::filesystem;

namespace {
std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  REQUIRE(at != std::string::npos);
  return s.replace(at, from.size(), to);
}
fs::path fresh_dir(const char* name) {
  const fs::path d = fs::path(MAGGI_TEST_CACHE_DIR).parent_path() / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}
}  // namespace

TEST_CASE("the compile cache is reused for an unchanged model and rebuilt for a changed one",
          "[compile_cache]") {
  BuildOptions opt = BuildOptions::defaults();
  opt.cache_dir = fresh_dir("cache-test").string();
  const std::string header = read(source_path("tests/run/fixtures/sled_hand.hpp"));

  BuildInfo first, second, changed;
  std::string error;
  auto a = build_model(header, "sled", opt, &first, &error);
  INFO(error);
  REQUIRE(a);
  CHECK_FALSE(first.cache_hit);
  CHECK(fs::exists(fs::path(first.directory) / "model.so"));
  CHECK(fs::exists(fs::path(first.directory) / "shim.cpp"));

  auto b = build_model(header, "sled", opt, &second, &error);
  REQUIRE(b);
  CHECK(second.cache_hit);
  CHECK(second.directory == first.directory);

  // a different default parameter is a different model: new entry, new object, new defaults
  const std::string header2 = replaced(header, "Scalar m = 1, I = 0.4", "Scalar m = 1, I = 0.5");
  auto c = build_model(header2, "sled", opt, &changed, &error);
  REQUIRE(c);
  CHECK_FALSE(changed.cache_hit);
  CHECK(changed.directory != first.directory);
  CHECK(a->default_parameters[1] == 0.4);
  CHECK(c->default_parameters[1] == 0.5);

  // other compiler flags are another entry too
  BuildOptions opt2 = opt;
  opt2.flags.push_back("-DMAGGI_TEST_FLAG=1");
  BuildInfo flagged;
  REQUIRE(build_model(header, "sled", opt2, &flagged, &error));
  CHECK_FALSE(flagged.cache_hit);
}

TEST_CASE("a compile error is reported with the compiler's output", "[compile_cache]") {
  BuildOptions opt = BuildOptions::defaults();
  opt.cache_dir = fresh_dir("cache-test-broken").string();
  std::string error;
  CHECK_FALSE(build_model("namespace sled { int oops = ; }", "sled", opt, nullptr, &error));
  CHECK(error.find("compiling the model failed") != std::string::npos);
  CHECK(error.find("error") != std::string::npos);
}

TEST_CASE("emitted headers are memoized per model text", "[compile_cache]") {
  const fs::path dir = fresh_dir("memo-test");
  const fs::path model = dir / "sled.yaml";
  fs::copy_file(source_path("models/sled.yaml"), model);
  std::string diags;
  const auto h1 = memoized_model_header(model.string(), {}, (dir / "cache").string(), &diags);
  INFO(diags);
  REQUIRE(h1);
  CHECK(memoized_model_header(model.string(), {}, (dir / "cache").string(), &diags) == h1);
  const std::string changed = replaced(read(model), "s: 0.25", "s: 0.3125");
  std::ofstream(model) << changed;
  const auto h2 = memoized_model_header(model.string(), {}, (dir / "cache").string(), &diags);
  REQUIRE(h2);
  CHECK(*h2 != *h1);
  CHECK(h2->find("0.3125") != std::string::npos);
}

TEST_CASE("the emitted sled header agrees with the hand-written one", "[contract]") {
  // Both follow docs/CONTRACT.md: same names, sizes, defaults; same values at random states.
  auto emitted = emitted_model("models/sled.yaml");
  auto hand = fixture_model("sled_hand.hpp");
  CHECK(emitted->state_names == hand->state_names);
  CHECK(emitted->parameter_names == hand->parameter_names);
  CHECK(emitted->input_names == hand->input_names);
  CHECK(emitted->reaction_names == hand->reaction_names);
  CHECK(emitted->default_parameters == hand->default_parameters);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-2, 2);
  // tolerance: both are a few dozen flops from the same formulas; 1e-12 relative covers the
  // differing operation order (and the emitted LDLT solve) with a wide margin
  const auto close = [](double a, double b) { return std::abs(a - b) <= 1e-12 * (1 + std::abs(b)); };
  for (int trial = 0; trial < 20; ++trial) {
    const double x[5] = {U(rng), U(rng), U(rng), U(rng), U(rng)};
    const double p[3] = {1 + U(rng) / 4, 0.4 + U(rng) / 10, 0.25 + U(rng) / 10};
    const double u[3] = {U(rng), U(rng), U(rng)};
    double fe[5], fh[5], le[1], lh[1];
    emitted->f64.rhs(0.3, x, p, u, fe);
    hand->f64.rhs(0.3, x, p, u, fh);
    emitted->f64.reactions(0.3, x, p, u, le);
    hand->f64.reactions(0.3, x, p, u, lh);
    for (int i = 0; i < 5; ++i) {
      INFO("trial " << trial << " xdot[" << i << "]: emitted " << fe[i] << ", hand " << fh[i]);
      CHECK(close(fe[i], fh[i]));
    }
    INFO("lambda_1: emitted " << le[0] << ", hand " << lh[0]);
    CHECK(close(le[0], lh[0]));
    CHECK(close(emitted->f64.kinetic_energy(0.3, x, p, u), hand->f64.kinetic_energy(0.3, x, p, u)));
    // the Jacobian: symbolic in the emitted header, by hand in the fixture; a central-difference
    // one (for large models) is only good to ~1e-10, hence the looser bound there
    double Je[25], Jh[25];
    emitted->f64.jacobian(0.3, x, p, u, Je);
    hand->f64.jacobian(0.3, x, p, u, Jh);
    const double jtol = emitted->analytic_jacobian ? 1e-12 : 1e-7;
    for (int i = 0; i < 25; ++i) {
      INFO("J[" << i / 5 << "][" << i % 5 << "]: emitted " << Je[i] << ", hand " << Jh[i] << " ("
                << emitted->jacobian_kind << ")");
      CHECK(std::abs(Je[i] - Jh[i]) <= jtol * (1 + std::abs(Jh[i])));
    }
    // long double kernels agree with the double ones to double precision
    long double xl[5], pl[3], ul[3], fl[5];
    for (int i = 0; i < 5; ++i) xl[i] = x[i];
    for (int i = 0; i < 3; ++i) pl[i] = p[i], ul[i] = u[i];
    emitted->f80.rhs(0.3L, xl, pl, ul, fl);
    for (int i = 0; i < 5; ++i) CHECK(close(double(fl[i]), fe[i]));
  }
}

TEST_CASE("input_jacobian: the shim's central differences in the inputs match the sled's (85)-(86)",
          "[compile_cache]") {
  // Sled, x = [x, y, phi, v, w], u = [X, Y, M]: m v' = m s w^2 + X cos(phi) + Y sin(phi) (85),
  // (I) w' = -m s v w + M (86, with I the header's inertia about the contact point), so
  // dv'/dX = cos(phi)/m, dv'/dY = sin(phi)/m, dw'/dM = 1/I, and q' does not depend on u.
  auto model = emitted_model("models/sled.yaml");
  REQUIRE(model->f64.input_jacobian);
  REQUIRE(model->n_inputs == 3);
  const double x[5] = {0.3, -0.2, 0.7, 1.1, -0.4};
  const auto& p = model->default_parameters;  // m, I, s
  const double u[3] = {0.5, -1.5, 2.0};
  double B[5 * 3];
  model->f64.input_jacobian(0.0, x, p.data(), u, B);
  // xdot is linear in u: central differences are exact up to rounding of the step, about
  // eps / cbrt(eps) ~ 4e-11 relative.
  const double tol = 1e-9;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) CHECK(std::abs(B[i * 3 + j]) < tol);
  CHECK(std::abs(B[3 * 3 + 0] - std::cos(x[2]) / p[0]) < tol);
  CHECK(std::abs(B[3 * 3 + 1] - std::sin(x[2]) / p[0]) < tol);
  CHECK(std::abs(B[3 * 3 + 2]) < tol);
  CHECK(std::abs(B[4 * 3 + 0]) < tol);
  CHECK(std::abs(B[4 * 3 + 1]) < tol);
  CHECK(std::abs(B[4 * 3 + 2] - 1.0 / p[1]) < tol);
}
