// Simplification that pays and what a person reads (issue 14): on every library model the
// simplified steps never cost more operations after CSE, the readable equations are the kernels'
// own quantities, and singular sets come out in their simplest form.
#include <catch2/catch.hpp>
#include <filesystem>
#include <random>

#include "derive/derive.hpp"
#include "parse/parse.hpp"
#include "support/symbolic.hpp"

using namespace GiNaC;

namespace {

// The library's models; `large`: only the n-trailers with N >= 16 (their own [large] test case,
// which the sanitizer stage leaves out: under ASan they take most of its time), else all others.
std::vector<std::string> library_models(bool large = false) {
  std::vector<std::string> out;
  for (const char* dir : {"/models", "/models/ntrailer"})
    for (const auto& f : std::filesystem::directory_iterator(std::string(MAGGI_SOURCE_DIR) + dir)) {
      if (f.path().extension() != ".yaml") continue;
      const std::string stem = f.path().stem().string();
      const bool is_large = stem.rfind("ntrailer_N", 0) == 0 && std::stoi(stem.substr(10)) >= 16;
      if (is_large == large) out.push_back(f.path().string());
    }
  std::sort(out.begin(), out.end());
  return out;
}

struct Derived {
  maggi::ModelSpec spec;
  maggi::MaggiSystem sys;
};

Derived derive_model(const std::string& path, bool simplify) {
  maggi::Diagnostics d;
  auto spec = maggi::parse_model(path, d);
  INFO(maggi::format(d));
  REQUIRE(spec);
  maggi::DeriveOptions o;
  o.simplify = simplify;
  auto sys = maggi::derive(*spec, d, o);
  INFO(maggi::format(d));
  REQUIRE(sys);
  return {*spec, *sys};
}

// Numeric values at a point of every step (in order), then of every readable definition: linear
// in the number of steps (inlining them symbolically would swell past use on the large models).
exmap with_steps(exmap p, const std::vector<maggi::Assignment>& steps) {
  for (const auto& st : steps) p[st.lhs] = evalf(st.rhs.subs(p, subs_options::no_pattern));
  return p;
}

// Every symbol of the model at a random value in [0.3, 1.7] (away from the pivots' zeros).
exmap random_point(const maggi::ModelSpec& spec, const maggi::MaggiSystem& S, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.3, 1.7);
  exmap p;
  p[S.t] = u(rng);
  for (const auto& c : spec.coordinates) p[c.q] = u(rng);
  for (const auto& w : S.w) p[w] = u(rng);
  for (const auto& w : S.wd) p[w] = u(rng);
  for (const auto& x : spec.parameters) p[x.sym] = u(rng);
  for (const auto& x : spec.inputs) p[x.sym] = u(rng);
  return p;
}

double value(const ex& e, const exmap& p) {
  const ex v = evalf(e.subs(p, subs_options::no_pattern));
  REQUIRE(is_a<numeric>(v));
  return ex_to<numeric>(v).to_double();
}

}  // namespace

// That simplification never increases the operations after CSE is a CLI test over every library
// model (tests/cli/simplify_never_worse.sh): in one process the second derivation's symbols come
// in another order, and GiNaC's term order moves CSE's counts by a few percent on the largest models.

TEST_CASE("simplification: the sled's mass-matrix entry m sin^2 + m cos^2 is m", "[derive][simplify]") {
  const auto d = derive_model(std::string(MAGGI_SOURCE_DIR) + "/models/sled.yaml", true);
  const auto& m = d.spec.parameters[0].sym;
  CHECK(maggi::inline_steps(d.sys.Mbar(0, 0), d.sys.steps).is_equal(m));
}

static void check_readable_equations(const std::vector<std::string>& models) {
  for (const auto& path : models) {
    INFO(path);
    const auto d = derive_model(path, true);
    const auto& S = d.sys;
    const auto R = maggi::readable_equations(S);
    REQUIRE(R.qd.size() == static_cast<size_t>(S.n));
    REQUIRE(R.maggi.size() == static_cast<size_t>(S.k));
    REQUIRE(R.reactions.size() == static_cast<size_t>(S.m));
    exmap p = random_point(d.spec, S, 7);
    for (const auto& [q, v] : S.qd_alias) p[q] = evalf(v.subs(p, subs_options::no_pattern));
    p = with_steps(p, S.steps);
    const exmap pr = with_steps(p, R.defs);
    // Relative 1e-9: the two sides are the same expression in different arrangements, evaluated in
    // 17-digit floating point; the largest models sum a few thousand terms of size O(1).
    auto check = [&](const ex& readable, const ex& kernel, const std::string& what) {
      const double a = value(readable, pr), b = value(kernel.subs(S.qd_alias, subs_options::no_pattern), p);
      INFO(what << ": readable " << a << ", kernel " << b);
      CHECK(std::abs(a - b) <= 1e-9 * (1 + std::abs(b)));
    };
    for (int i = 0; i < S.n; ++i) check(R.qd[i], ex(S.qd[i]), "q' (20)");
    for (int a = 0; a < S.k; ++a) {
      ex e = -S.f[a];
      for (int b = 0; b < S.k; ++b) e += S.Mbar(a, b) * S.wd[b];
      check(R.maggi[a], e, "Maggi (35b)");
    }
    for (int j = 0; j < S.m; ++j) {
      ex e = S.lambda0[j];
      for (int b = 0; b < S.k; ++b) e += S.lambda_w(j, b) * S.wd[b];
      check(R.reactions[j], e, "reaction (50)");
    }
    // named quantities are few beside the steps: a reader follows them
    CHECK(R.defs.size() <= S.steps.size());
  }
}

TEST_CASE("readable equations are the kernels' quantities, for every library model", "[derive][readable]") {
  check_readable_equations(library_models());
}

TEST_CASE("readable equations are the kernels' quantities, n-trailers N >= 16", "[derive][readable][large]") {
  const auto models = library_models(true);
  REQUIRE(models.size() >= 3);  // N = 16, 32, 64
  check_readable_equations(models);
}

TEST_CASE("singular sets: simplest form, stated once", "[derive][singular]") {
  symbol l("l"), phi("phi"), x("x"), y("y");
  // a snakeboard-like pivot: four trig terms equal to -l cos^2(phi)
  const ex pivot = l * pow(sin(phi), 2) - l * pow(cos(phi), 2) - l * pow(sin(phi), 4) -
                   l * pow(sin(phi), 2) * pow(cos(phi), 2);
  const ex s = maggi::simplest_pivot(pivot);
  CHECK(s.is_equal(-l * pow(cos(phi), 2)));
  maggi::SingularSet set{"pivot", s, pivot};
  INFO(set.where());
  CHECK(set.where().find("phi = pi/2 + k pi") != std::string::npos);
  CHECK(set.where().find("l = 0") != std::string::npos);
  CHECK(set.where().find("cos") == std::string::npos);  // stated once, solved
  maggi::SingularSet circle{"pivot", maggi::simplest_pivot(2 * (x * x + y * y) / l), 0};
  CHECK((circle.where() == "x^2+y^2 = 0" || circle.where() == "y^2+x^2 = 0"));  // GiNaC orders the terms
  // bounded: a long factor is cut, with the count of operations and where the full form is
  ex big = 0;
  for (int i = 1; i <= 40; ++i) big += i * pow(x, i) * sin(y * i);
  maggi::SingularSet long_set{"pivot", big, big};
  CHECK(long_set.where().size() <= maggi::SingularSet::kMaxWhere + 60);
  CHECK(long_set.where().find("--stats") != std::string::npos);
}

TEST_CASE("reaction names carry the constraint names", "[derive][names]") {
  const auto d = derive_model(std::string(MAGGI_SOURCE_DIR) + "/models/rolling_disk.yaml", true);
  REQUIRE(d.sys.m == 2);
  CHECK(maggi::reaction_name(d.sys, 0) == "lambda_roll_x");
  CHECK(maggi::reaction_name(d.sys, 1) == "lambda_roll_y");
  maggi::MaggiSystem unnamed;
  unnamed.constraint_names = {""};
  CHECK(maggi::reaction_name(unnamed, 0) == "lambda_1");
}
