// The tape evaluator (src/run/evaluator.hpp) against the compiled header, kernel by kernel, on
// every library model in its own formulation and the null-space one; a simulated trajectory; no
// allocation per call; and the compile cache's code identity and damage handling (issue 11 item
// 6, issue 13 "cache damage").
#include <fmt/format.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "run/evaluator.hpp"
#include "run/integrate.hpp"
#include "run/session.hpp"
#include "support.hpp"
#include "support/allocation_counter.hpp"

using namespace maggi::run;
using namespace maggi::run::test;
namespace fs = std::filesystem;

namespace {

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path fresh_dir(const char* name) {
  const fs::path d = fs::path(MAGGI_TEST_CACHE_DIR).parent_path() / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

maggi::tape::Tape tape_of(const std::string& model_relative, const maggi::HeaderOptions& options) {
  std::string diagnostics;
  auto sources = memoized_model(source_path(model_relative), options, default_cache_dir(), &diagnostics);
  INFO(diagnostics);
  REQUIRE(sources);
  std::string error;
  auto tp = maggi::tape::parse_tape(sources->tape, &error);
  INFO(error);
  REQUIRE(tp);
  return *tp;
}

// |a_i - b_i| <= tol (1 + max_j |b_j|) for every i (both NaN counts as equal): the scale of
// the whole output vector, since a solve spreads the rounding of its largest entries to all.
template <class S>
void check_close(const char* what, const std::vector<S>& a, const std::vector<S>& b, double tol) {
  REQUIRE(a.size() == b.size());
  double scale = 0;
  for (S v : b)
    if (std::isfinite(double(v))) scale = std::max(scale, std::abs(double(v)));
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::isnan(double(a[i])) && std::isnan(double(b[i]))) continue;
    const double err = std::abs(double(a[i]) - double(b[i]));
    INFO(what << "[" << i << "]: evaluator " << double(a[i]) << ", compiled " << double(b[i]) << ", |diff| "
              << err << " > " << tol << " (1 + " << scale << ")");
    CHECK(err <= tol * (1 + scale));
  }
}

struct Case {
  const char* model;
  const char* formulation;
};

}  // namespace

TEST_CASE("the tape evaluator gives the compiled header's values for every library model", "[evaluator]") {
  const Case cases[] = {
      {"models/sled.yaml", ""},
      {"models/sled.yaml", "null_space"},
      {"models/sled_bodies.yaml", ""},
      {"models/sled_bodies.yaml", "null_space"},
      {"models/sled_dependent.yaml", ""},
      {"models/sled_dependent.yaml", "null_space"},
      {"models/sled_spring.yaml", ""},
      {"models/sled_spring.yaml", "null_space"},
      {"models/cartesian_pendulum.yaml", ""},
      {"models/cartesian_pendulum.yaml", "null_space"},
      {"models/diff_drive.yaml", ""},
      {"models/diff_drive.yaml", "null_space"},
      {"models/double_pendulum.yaml", ""},
      {"models/double_pendulum.yaml", "null_space"},
      {"models/rolling_disk.yaml", ""},
      {"models/rolling_disk.yaml", "null_space"},
      {"models/turntable_ball.yaml", ""},
      {"models/turntable_ball.yaml", "null_space"},
      {"models/ntrailer/ntrailer_N4.yaml", ""},
      {"models/ntrailer/ntrailer_N4.yaml", "null_space"},
      {"models/ntrailer/ntrailer_N16.yaml", ""},
      {"models/ntrailer/ntrailer_N16.yaml", "null_space"},
  };
  for (const Case& c : cases) {
    const maggi::HeaderOptions options{c.formulation};
    INFO(c.model << " formulation '" << c.formulation << "'");
    auto compiled = emitted_model(c.model, options);
    std::string error;
    auto interpreted = interpreted_model(tape_of(c.model, options), &error);
    INFO(error);
    REQUIRE(interpreted);
    const CompiledModel& A = *interpreted;
    const CompiledModel& B = *compiled;
    REQUIRE(A.n_state == B.n_state);
    CHECK(A.state_names == B.state_names);
    CHECK(A.parameter_names == B.parameter_names);
    CHECK(A.input_names == B.input_names);
    CHECK(A.reaction_names == B.reaction_names);
    CHECK(A.pivot_names == B.pivot_names);
    CHECK(A.holonomic_rows == B.holonomic_rows);
    CHECK(A.formulation_kind == B.formulation_kind);
    CHECK(A.has_potential_energy == B.has_potential_energy);
    for (std::size_t i = 0; i < A.default_parameters.size(); ++i)
      CHECK(A.default_parameters[i] == Approx(B.default_parameters[i]).epsilon(1e-15));
    const int n = A.n_state, nq = A.n_coordinates, m = A.n_constraints, r = A.n_inputs;
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> U(-1, 1);
    for (int trial = 0; trial < 5; ++trial) {
      INFO("trial " << trial);
      std::vector<double> x(static_cast<std::size_t>(n)), u(static_cast<std::size_t>(r));
      for (auto& v : x) v = U(rng);
      for (auto& v : u) v = U(rng);
      const std::vector<double>& p = B.default_parameters;
      const double t = 0.3;
      const auto vec = [&](const Kernels<double>::Vector& k, int size) {
        std::vector<double> out(std::size_t(size), -7.0);
        k(t, x.data(), p.data(), u.data(), out.data());
        return out;
      };
      // Tolerances. Both sides run the same operations in the same order (the tape follows
      // CppPrinter's term order, dense_solve.hpp the header's solve loops, no -ffast-math), so
      // they differ only where libm's pow and g++'s expansion of pow(x, n) round differently, by
      // an ulp or so, amplified by the solves. Measured (this test at tol 1e-15): every kernel
      // within 1e-15 of its vector's scale except the null-space reactions of ntrailer_N16
      // (1e-14, a back substitution through 16 rows of R); 1e-12 leaves a factor 100.
      const double tol = 1e-12;
      check_close("rhs", vec(A.f64.rhs, n), vec(B.f64.rhs, n), tol);
      check_close("kinematics", vec(A.f64.kinematics, nq), vec(B.f64.kinematics, nq), tol);
      if (B.f64.reactions) check_close("reactions", vec(A.f64.reactions, m), vec(B.f64.reactions, m), tol);
      if (B.f64.constraint_residuals)
        check_close("constraint_residuals", vec(A.f64.constraint_residuals, m),
                    vec(B.f64.constraint_residuals, m), tol);
      if (B.f64.position_residuals)
        check_close("position_residuals", vec(A.f64.position_residuals, B.n_holonomic),
                    vec(B.f64.position_residuals, B.n_holonomic), tol);
      if (B.f64.constraint_matrix)
        check_close("constraint_matrix", vec(A.f64.constraint_matrix, m * nq),
                    vec(B.f64.constraint_matrix, m * nq), tol);
      if (B.f64.pivots)
        check_close("pivots", vec(A.f64.pivots, B.n_pivots), vec(B.f64.pivots, B.n_pivots), tol);
      if (B.f64.kinetic_energy) {
        CHECK(A.f64.kinetic_energy(t, x.data(), p.data(), u.data()) ==
              Approx(B.f64.kinetic_energy(t, x.data(), p.data(), u.data())).epsilon(tol).margin(tol));
        CHECK(A.f64.potential_energy(t, x.data(), p.data(), u.data()) ==
              Approx(B.f64.potential_energy(t, x.data(), p.data(), u.data())).epsilon(tol).margin(tol));
      }
      // The jacobians: the evaluator's are forward-mode (exact up to rounding); the header's are
      // symbolic (the same up to rounding: measured within 1e-15 of the matrix scale; 1e-10
      // allows for the longer operation chains of a symbolic derivative on other models) or
      // central differences with step cbrt(eps) (truncation O(h^2) ~ 5e-11 times the third
      // derivatives plus eps/h ~ 4e-11 of rounding; measured within 1e-9: bound 1e-6).
      const double jtol = B.analytic_jacobian ? 1e-10 : 1e-6;
      INFO("compiled jacobian: " << B.jacobian_kind);
      check_close("jacobian", vec(A.f64.jacobian, n * n), vec(B.f64.jacobian, n * n), jtol);
      if (r > 0)
        check_close("input_jacobian", vec(A.f64.input_jacobian, n * r), vec(B.f64.input_jacobian, n * r),
                    1e-6);
      // long double: the same kernels one precision up, against the compiled long double ones
      std::vector<long double> xl(x.begin(), x.end()), pl(p.begin(), p.end()), ul(u.begin(), u.end());
      std::vector<long double> fa(static_cast<std::size_t>(n)), fb(static_cast<std::size_t>(n));
      A.f80.rhs(0.3L, xl.data(), pl.data(), ul.data(), fa.data());
      B.f80.rhs(0.3L, xl.data(), pl.data(), ul.data(), fb.data());
      check_close("rhs (long double)", fa, fb, 1e-14);  // as for double, ~1e5 ulps of long double
    }
  }
}

TEST_CASE("a trajectory on the tape evaluator is the compiled one", "[evaluator]") {
  for (const char* scene : {"models/scenes/sled_free.yaml", "models/scenes/diff_drive_full.yaml",
                            "models/scenes/pendulum_projected.yaml"}) {
    INFO(scene);
    Scene sc;
    maggi::Diagnostics diags;
    auto loaded = load_scene(source_path(scene), diags);
    REQUIRE(loaded);
    maggi::HeaderOptions options;
    options.formulation = loaded->formulation;
    options.scene = loaded->request;
    std::string diagnostics, error;
    auto sources = memoized_model(loaded->model_path, options, default_cache_dir(), &diagnostics);
    INFO(diagnostics);
    REQUIRE(sources);
    auto tp = maggi::tape::parse_tape(sources->tape, &error);
    REQUIRE(tp);
    auto compiled = build_model(sources->header, model_name(loaded->model_path), BuildOptions::defaults(),
                                nullptr, &error);
    INFO(error);
    REQUIRE(compiled);
    auto interpreted = interpreted_model(*tp, &error);
    REQUIRE(interpreted);
    const Problem pa = bound_scene(scene, interpreted, &sc);
    const Problem pb = bound_scene(scene, compiled);
    const RunSettings rs = RunSettings::from(sc);
    Trajectory<double> ta, tb;
    const RunStats sa = integrate(pa, rs, ta);
    const RunStats sb = integrate(pb, rs, tb);
    REQUIRE(ta.t.size() == tb.t.size());
    // the rhs agree to ~1e-13 relative (above); an adaptive method can take another step where
    // an error estimate sits at its threshold, so the states are compared at the scene's
    // tolerance (100 x rtol relative to the state's scale) rather than bitwise
    double scale = 0, err = 0;
    for (std::size_t k = 0; k < ta.t.size(); ++k)
      for (int i = 0; i < pa.model->n_state; ++i) {
        scale = std::max(scale, std::abs(tb.row(k)[i]));
        err = std::max(err, std::abs(ta.row(k)[i] - tb.row(k)[i]));
      }
    INFO("max |x_tape - x_compiled| = " << err << ", state scale " << scale << ", steps " << sa.steps
                                        << " vs " << sb.steps);
    CHECK(err <= 100 * rs.rtol * (1 + scale));
  }
}

TEST_CASE("an evaluator call allocates nothing", "[evaluator]") {
  std::string error;
  for (const char* formulation : {"", "null_space"}) {
    auto model =
        interpreted_model(tape_of("models/diff_drive.yaml", maggi::HeaderOptions{formulation}), &error);
    REQUIRE(model);
    const int n = model->n_state, m = model->n_constraints;
    std::vector<double> x(static_cast<std::size_t>(n), 0.1), f(static_cast<std::size_t>(n)),
        J(static_cast<std::size_t>(n * n)), l(static_cast<std::size_t>(m) + 1),
        B(std::size_t(n * model->n_inputs) + 1), u(std::size_t(model->n_inputs), 0.2);
    const auto& p = model->default_parameters;
    const auto all = [&] {
      model->f64.rhs(0, x.data(), p.data(), u.data(), f.data());
      model->f64.jacobian(0, x.data(), p.data(), u.data(), J.data());
      model->f64.input_jacobian(0, x.data(), p.data(), u.data(), B.data());
      if (model->f64.reactions) model->f64.reactions(0, x.data(), p.data(), u.data(), l.data());
    };
    all();  // warm
    const long before = maggi::test::allocation_count();
    all();
    CHECK(maggi::test::allocation_count() == before);
  }
}

TEST_CASE("headers that differ only in comments (the scene's file name) share one compiled object",
          "[compile_cache]") {
  // Two scene files differing in initial state, inputs, t_end, tolerances and name give headers
  // that differ in the comment naming the scene only (through the CLI, where the term order is
  // reproducible: tests/cli/backends_and_cache_damage.sh). Within one process a second
  // derivation may order terms differently, so here the second header is the first one with
  // another scene file in its comments.
  const fs::path dir = fresh_dir("code-identity-test");
  const std::string base = read(source_path("models/scenes/sled_free.yaml"));
  const std::string model_line = "model: " + source_path("models/sled.yaml");
  std::string text;
  std::istringstream in(base);
  for (std::string line; std::getline(in, line);)
    text += (line.rfind("model:", 0) == 0 ? model_line : line) + "\n";
  std::ofstream(dir / "a.yaml") << text;
  maggi::Diagnostics diags;
  auto sc = load_scene((dir / "a.yaml").string(), diags);
  INFO(maggi::format(diags));
  REQUIRE(sc);
  maggi::HeaderOptions options;
  options.formulation = sc->formulation;
  options.scene = sc->request;
  auto e = maggi::emit_model_for(sc->model_path, diags, options);
  REQUIRE(e);
  const std::string a = e->header;
  const std::string scene_a = (dir / "a.yaml").string();
  REQUIRE(a.find(scene_a) != std::string::npos);
  std::string b = a;
  for (std::size_t at; (at = b.find(scene_a)) != std::string::npos;)
    b.replace(at, scene_a.size(), "/elsewhere/b.yaml");
  CHECK(a != b);
  CHECK(code_identity(a) == code_identity(b));
  BuildOptions opt = BuildOptions::defaults();
  opt.cache_dir = (dir / "cache").string();
  opt.jacobian = opt.long_double = false;
  CHECK(cache_entry(a, "sled", opt) == cache_entry(b, "sled", opt));
  BuildInfo first, second;
  std::string error;
  REQUIRE(build_model(a, "sled", opt, &first, &error));
  REQUIRE(build_model(b, "sled", opt, &second, &error));
  CHECK_FALSE(first.cache_hit);
  CHECK(second.cache_hit);
  // code is code: another default value is another object, and so is another kernel set
  const std::string i_default = "Scalar I = static_cast<Scalar>(0.4L);";
  const auto at = a.find(i_default);
  REQUIRE(at != std::string::npos);
  std::string c = a;
  c.replace(at, i_default.size(), "Scalar I = static_cast<Scalar>(0.5L);");
  CHECK(cache_entry(c, "sled", opt) != cache_entry(a, "sled", opt));
  BuildOptions with_jacobian = opt;
  with_jacobian.jacobian = true;
  CHECK(cache_entry(a, "sled", with_jacobian) != cache_entry(a, "sled", opt));
  // a comment is not code, but a string literal holding "//" is
  CHECK(code_identity("int a; // x\n") == code_identity("int a; // y\n"));
  CHECK(code_identity("const char* s = \"//x\";\n") != code_identity("const char* s = \"//y\";\n"));
}

TEST_CASE("a damaged model.so in the cache is detected and rebuilt", "[compile_cache]") {
  const fs::path dir = fresh_dir("cache-damage-test");
  BuildOptions opt = BuildOptions::defaults();
  opt.cache_dir = dir.string();
  opt.jacobian = opt.long_double = false;
  const std::string header = read(source_path("tests/run/fixtures/sled_hand.hpp"));
  BuildInfo info;
  std::string error;
  REQUIRE(build_model(header, "sled", opt, &info, &error));
  const fs::path so = fs::path(info.directory) / "model.so";
  const std::string good = read(so);
  REQUIRE(good.size() > 1000);
  int variant = 0;
  for (const std::string& damage :
       {good.substr(0, good.size() / 2), std::string("garbage, not an ELF file\n")}) {
    // each damage in a cache of its own: a process never dlopens a path twice (glibc matches an
    // already loaded object by its name), so the damaged file must be at a path not yet loaded
    BuildOptions o = opt;
    o.cache_dir = (dir / fmt::format("damaged{}", variant++)).string();
    const fs::path bad = fs::path(cache_entry(header, "sled", o)) / "model.so";
    fs::create_directories(bad.parent_path());
    std::ofstream(bad, std::ios::binary | std::ios::trunc) << damage;
    std::string damaged;
    CHECK_FALSE(load_cached(header, "sled", o, nullptr, &damaged));
    CHECK(damaged.find("cannot load") != std::string::npos);
    CHECK_FALSE(fs::exists(bad));  // removed, so the next build replaces it
    std::ofstream(bad, std::ios::binary | std::ios::trunc) << damage;
    BuildInfo again;
    auto model = build_model(header, "sled", o, &again, &error);
    INFO(error);
    REQUIRE(model);
    INFO(again.rebuilt);
    CHECK(again.rebuilt.find("cannot load") != std::string::npos);
    CHECK_FALSE(again.cache_hit);
    double x[5] = {0, 0, 0, 0.3, 2}, p[3] = {1, 0.4, 0.25}, u[3] = {0, 0, 0}, f[5];
    model->f64.rhs(0, x, p, u, f);
    CHECK(std::isfinite(f[4]));
  }
}

TEST_CASE("a damaged memoized header or tape is detected and derived again", "[compile_cache]") {
  const fs::path dir = fresh_dir("memo-damage-test");
  const std::string model = source_path("models/sled.yaml");
  std::string diagnostics, damaged;
  auto good = memoized_model(model, {}, dir.string(), &diagnostics, &damaged);
  REQUIRE(good);
  CHECK(damaged.empty());
  fs::path hpp, tape;
  for (const auto& e : fs::directory_iterator(dir / "headers"))
    (e.path().extension() == ".hpp" ? hpp : tape) = e.path();
  REQUIRE(!hpp.empty());
  REQUIRE(!tape.empty());
  // derived again (in this process the term order may differ from the first derivation's, so
  // the texts are checked for being whole, not for equality) and stored again
  const auto again = [&] {
    auto s = memoized_model(model, {}, dir.string(), &diagnostics, &damaged);
    REQUIRE(s);
    CHECK(s->header.find("}  // namespace sled") != std::string::npos);
    CHECK(maggi::tape::parse_tape(s->tape, nullptr));
    CHECK(read(hpp) == s->header);
    CHECK(read(tape) == s->tape);
  };
  std::ofstream(hpp, std::ios::trunc) << good->header.substr(0, good->header.size() / 2);
  again();
  CHECK(damaged.find("not a maggi-gen header") != std::string::npos);
  std::ofstream(tape, std::ios::trunc) << good->tape.substr(0, good->tape.size() / 2);
  again();
  CHECK(damaged.find("not a maggi-gen tape") != std::string::npos);
  std::ofstream(tape, std::ios::trunc) << "\x7f"
                                          "ELF garbage";
  again();
  CHECK_FALSE(damaged.empty());
  again();
  CHECK(damaged.empty());  // replaced
}
