// The optimize stage (common subexpressions, pair factoring) must compute what it was given and
// never cost more operations than no elimination at all. Each kernel is evaluated numerically,
// assignment by assignment, against its input expressions (with the derivation's steps bound in
// order), on adversarial shapes and on every library model.
#include <fmt/format.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "derive/derive.hpp"
#include "optimize/kernel.hpp"
#include "optimize/optimize.hpp"
#include "parse/parse.hpp"
#include "support/random.hpp"
#include "support/tolerance.hpp"

using namespace GiNaC;

namespace {

using ExDouble = std::unordered_map<ex, double, std::hash<ex>, ex_is_equal>;

// Double-precision value of an expression DAG, every distinct node once (a tree walk, as
// GiNaC's subs + evalf do, is exponential on the deeply shared shapes below).
class Evaluator {
 public:
  void bind(const ex& s, double v) { leaves_[s] = v; }
  double operator()(const ex& e) {
    if (is_a<numeric>(e)) return ex_to<numeric>(e).to_double();
    if (is_a<symbol>(e)) {
      auto it = leaves_.find(e);
      if (it == leaves_.end()) throw std::runtime_error("unbound symbol " + ex_to<symbol>(e).get_name());
      return it->second;
    }
    if (auto it = memo_.find(e); it != memo_.end()) return it->second;
    double v;
    if (is_a<add>(e)) {
      v = 0;
      for (size_t i = 0; i < e.nops(); ++i) v += (*this)(e.op(i));
    } else if (is_a<mul>(e)) {
      v = 1;
      for (size_t i = 0; i < e.nops(); ++i) v *= (*this)(e.op(i));
    } else if (is_a<power>(e)) {
      v = std::pow((*this)(e.op(0)), (*this)(e.op(1)));
    } else {  // a function (or constant) of numeric arguments, by GiNaC's evalf
      struct Args : map_function {
        Evaluator& ev;
        explicit Args(Evaluator& x) : ev(x) {}
        ex operator()(const ex& x) override { return numeric(ev(x)); }
      } args(*this);
      ex r = evalf(e.map(args));
      if (!is_a<numeric>(r) || !ex_to<numeric>(r).is_real()) throw std::runtime_error("not a real number");
      v = ex_to<numeric>(r).to_double();
    }
    memo_.emplace(e, v);
    return v;
  }

 private:
  ExDouble leaves_, memo_;
};

void symbols_of(const ex& e, std::unordered_set<ex, std::hash<ex>, ex_is_equal>& seen, std::vector<ex>& out) {
  if (!seen.insert(e).second) return;
  if (is_a<symbol>(e)) out.push_back(e);
  for (size_t i = 0; i < e.nops(); ++i) symbols_of(e.op(i), seen, out);
}

// The free symbols of outputs + steps (those no step defines), each given a value in [lo, hi].
void bind_free(Evaluator& ev, const std::vector<ex>& outputs, const std::vector<maggi::Assignment>& steps,
               std::unordered_map<std::string, double>& values, maggi::test::Draw& draw, double lo,
               double hi) {
  std::unordered_set<ex, std::hash<ex>, ex_is_equal> seen, defined;
  std::vector<ex> syms;
  for (const auto& o : outputs) symbols_of(o, seen, syms);
  for (const auto& s : steps) {
    symbols_of(s.rhs, seen, syms);
    defined.insert(s.lhs);
  }
  for (const auto& s : syms) {
    if (defined.count(s)) continue;
    const std::string& name = ex_to<symbol>(s).get_name();
    if (!values.count(name)) values[name] = draw(lo, hi);
    ev.bind(s, values[name]);
  }
}

// Outputs of the input expressions (steps bound in order) and of the kernel (body in order).
struct Values {
  std::vector<double> before, after;
};

Values evaluate_both(const maggi::Kernel& k, const std::vector<ex>& outputs,
                     const std::vector<maggi::Assignment>& steps, unsigned seed, double lo = 0.4,
                     double hi = 1.3) {
  maggi::test::Draw draw(seed);
  std::unordered_map<std::string, double> values;  // by name: the kernel keeps the model's symbols
  Values r;
  Evaluator in;
  bind_free(in, outputs, steps, values, draw, lo, hi);
  for (const auto& s : steps) in.bind(s.lhs, in(s.rhs));
  for (const auto& o : outputs) r.before.push_back(in(o));
  Evaluator out;
  bind_free(out, k.outputs, k.body, values, draw, lo, hi);
  for (const auto& a : k.body) out.bind(a.lhs, out(a.rhs));
  for (const auto& o : k.outputs) r.after.push_back(out(o));
  return r;
}

// Operations without any elimination: the steps the outputs use and the outputs, each counted
// on its own (count_ops shares nodes within one expression only, as a compiler would not
// across statements).
int ops_without_cse(const std::vector<ex>& outputs, const std::vector<maggi::Assignment>& steps) {
  std::unordered_set<ex, std::hash<ex>, ex_is_equal> seen, used;
  std::vector<ex> syms;
  for (const auto& o : outputs) symbols_of(o, seen, syms);
  used.insert(syms.begin(), syms.end());
  int ops = 0;
  for (const auto& o : outputs) ops += maggi::count_ops(o);
  for (auto it = steps.rbegin(); it != steps.rend(); ++it) {
    if (!used.count(it->lhs)) continue;
    ops += maggi::count_ops(it->rhs);
    syms.clear();
    symbols_of(it->rhs, seen, syms);
    used.insert(syms.begin(), syms.end());
  }
  return ops;
}

int recount(const maggi::Kernel& k) {
  int ops = 0;
  for (const auto& a : k.body) ops += maggi::count_ops(a.rhs);
  for (const auto& o : k.outputs) ops += maggi::count_ops(o);
  return ops;
}

// Reassociating a sum or product (pair factoring writes a*b*c as (a*b)*c) changes its rounding by
// about one unit in the last place per operation; with at most ~1e5 operations on values of the
// outputs' magnitude that is below 1e5 * 1.1e-16 ~ 1e-11 of that magnitude. 1e-10 leaves a
// factor 10 for cancellation inside the block solves; a wrong temporary changes values at O(1).
constexpr double kTol = 1e-10;

void check_kernel(const std::string& what, const maggi::Kernel& k, const std::vector<ex>& outputs,
                  const std::vector<maggi::Assignment>& steps, unsigned seed) {
  INFO(what);
  REQUIRE(k.outputs.size() == outputs.size());
  auto v = evaluate_both(k, outputs, steps, seed);
  MAGGI_CHECK_VECTORS(v.after, v.before, kTol, what);
  CHECK(k.ops == recount(k));
  CHECK(k.ops <= ops_without_cse(outputs, steps));
}

void check_both_ways(const std::string& what, const std::vector<ex>& outputs,
                     const std::vector<maggi::Assignment>& steps = {}) {
  for (bool pairs : {false, true}) {
    auto k = maggi::build_kernel(what, outputs, steps, pairs);
    check_kernel(what + (pairs ? " (pair factoring)" : ""), k, outputs, steps, 11);
  }
}

}  // namespace

TEST_CASE("cse: a deeply shared DAG (a tree of 2^60 nodes) is eliminated exactly", "[optimize][cse]") {
  symbol a("a"), b("b"), c("c");
  std::vector<ex> x{a};
  for (int k = 0; k < 60; ++k) x.push_back(sin(a * x.back() + b * pow(x.back(), 2)) + c * cos(x.back()));
  std::vector<ex> outputs{x[60], x[30] * x[60], x[59] + x[60], pow(x[45], -1) * x[20]};
  check_both_ways("deep", outputs);
  // every level is a temporary once: the kernel stays proportional to the depth
  auto k = maggi::build_kernel("deep", outputs, {}, true);
  CHECK(k.ops <= 10 * 61);
  CHECK(maggi::dag_size(outputs) < 1000);
}

TEST_CASE("cse: a large sum repeated in several outputs is computed once", "[optimize][cse]") {
  std::vector<symbol> u, w;
  for (int i = 0; i < 400; ++i) u.emplace_back(fmt::format("u{}", i));
  for (int i = 0; i < 7; ++i) w.emplace_back(fmt::format("w{}", i));
  symbol x("x"), y("y");
  // two independent constructions: equal values, distinct objects (found by value, not address)
  auto big_sum = [&] {
    ex s = 0;
    for (int i = 0; i < 400; ++i) s += (i % 5 + 1) * u[i] * w[i % 7] * (i % 3 == 0 ? ex(x) : ex(1));
    return s;
  };
  ex S1 = big_sum(), S2 = big_sum();
  REQUIRE(S1.is_equal(S2));
  std::vector<ex> outputs{S1, S2 * x, sin(S2), S1 * S2, pow(S1, -1) * y, 3 * S2 * y, pow(S2, 2)};
  check_both_ways("sums", outputs);
  auto k = maggi::build_kernel("sums", outputs, {}, true);
  INFO("ops " << k.ops << ", one sum " << maggi::count_ops(S1));
  CHECK(k.ops <= maggi::count_ops(S1) + 20);
  // S + y and -S are new sums to GiNaC (it flattens sums and distributes a number over one):
  // node-level elimination cannot see S in them; they must still come out right and no dearer
  outputs.push_back(S1 + y);
  outputs.push_back(-S2);
  check_both_ways("sums and flattened sums", outputs);
}

TEST_CASE("cse: shared pairs of factors and terms, coefficients, steps (used and dead)", "[optimize][cse]") {
  symbol a("a"), b("b"), c("c"), d("d"), e("e"), f("f"), t("t");
  std::vector<symbol> w;
  for (int i = 0; i < 12; ++i) w.emplace_back(fmt::format("w{}", i));
  symbol s1("s1"), s2("s2"), s3("s3");
  std::vector<maggi::Assignment> steps{{s1, a * b * c + d * e + sin(t)},
                                       {s2, pow(s1, 2) * a * b + s1 * d},
                                       {s3, s2 * s1 * 12345}};  // dead: no output uses s3
  std::vector<ex> outputs;
  for (int i = 0; i < 12; ++i) {
    outputs.push_back(a * b * w[i] + c * d * w[i] * s2 + e + f + w[i] * w[(i + 1) % 12]);
    outputs.push_back(2 * a * b * w[i] - a * b * w[(i + 3) % 12] + 3 * e * f * s1 - (e + f + w[i]) * s2);
    outputs.push_back(pow(e + f + s1, -1) * w[i] + sqrt(a * b + w[i]) + cos(a * b * w[i]));
  }
  check_both_ways("pairs", outputs, steps);
  auto with = maggi::build_kernel("pairs", outputs, steps, true);
  auto without = maggi::build_kernel("pairs", outputs, steps, false);
  CHECK(with.ops <= without.ops);
  for (const auto& st : with.body) CHECK_FALSE(st.lhs.is_equal(s3));
}

TEST_CASE("cse: every library model's kernels compute their inputs with no more operations",
          "[optimize][cse]") {
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(std::string(MAGGI_SOURCE_DIR) + "/models"))
    if (entry.path().extension() == ".yaml") files.push_back(entry.path().string());
  for (int N : {1, 2, 4, 8})
    files.push_back(fmt::format("{}/models/ntrailer/ntrailer_N{}.yaml", MAGGI_SOURCE_DIR, N));
  std::sort(files.begin(), files.end());
  for (const auto& file : files) {
    INFO(file);
    maggi::Diagnostics d;
    auto spec = maggi::parse_model(file, d);
    REQUIRE(spec);
    auto sys = maggi::derive(*spec, d);
    REQUIRE(sys);
    const auto& s = *sys;
    if (s.formulation != maggi::Formulation::maggi) continue;
    auto ks = maggi::optimize(s);
    // the rhs layout of optimize.hpp: q', Mbar lower triangle, f
    std::vector<ex> rhs;
    for (int i = 0; i < s.n; ++i) rhs.push_back(ex(s.qd[i]).subs(s.qd_alias));
    std::vector<ex> reac;
    for (int a = 0; a < s.k; ++a)
      for (int b = 0; b <= a; ++b) rhs.push_back(s.Mbar(a, b));
    for (int a = 0; a < s.k; ++a) rhs.push_back(s.f[a]);
    check_kernel(file + ": rhs", ks.rhs, rhs, s.steps, 5);
    if (s.m > 0) {
      reac.assign(rhs.begin() + s.n, rhs.end());
      for (int j = 0; j < s.m; ++j) reac.push_back(s.lambda0[j]);
      for (int j = 0; j < s.m; ++j)
        for (int b = 0; b < s.k; ++b) reac.push_back(s.lambda_w(j, b));
      check_kernel(file + ": reactions", ks.reactions, reac, s.steps, 6);
    }
    std::vector<ex> qd(rhs.begin(), rhs.begin() + s.n);
    check_kernel(file + ": kinematics", ks.kinematics, qd, s.steps, 7);
    check_kernel(file + ": kinetic_energy", ks.kinetic_energy, {s.T.subs(s.qd_alias)}, s.steps, 8);
  }
}

// reactions continue rhs (extend_kernel): the header computes rhs's temporaries once for both, so
// reactions' leading temporaries must be rhs's own (same symbol, same expression, rhs's order),
// its own ones must not share a name with any of rhs's (the unsplit header declares both in one
// function), and it must still compute Mbar, f, lambda0, lambda_w (or M, h, a, gamma) of the
// derivation: checked numerically at kTol, as the other kernels, in both formulations.
TEST_CASE("cse: reactions continue rhs's temporaries and compute what they did (both formulations)",
          "[optimize][cse][reactions]") {
  std::vector<std::string> files;
  for (const char* f : {"sled.yaml", "cartesian_pendulum.yaml", "rolling_disk.yaml", "vehicle.yaml",
                        "vehicle_dependent.yaml", "fourbar_cartesian.yaml", "ntrailer/ntrailer_N4.yaml"})
    files.push_back(fmt::format("{}/models/{}", MAGGI_SOURCE_DIR, f));
  for (const auto& file : files)
    for (auto formulation : {maggi::Formulation::maggi, maggi::Formulation::null_space}) {
      const bool ns = formulation == maggi::Formulation::null_space;
      INFO(file << (ns ? " (null space)" : ""));
      maggi::Diagnostics d;
      auto spec = maggi::parse_model(file, d);
      REQUIRE(spec);
      spec->formulation = formulation;
      auto sys = maggi::derive(*spec, d);
      REQUIRE(sys);
      const auto& s = *sys;
      REQUIRE(s.m > 0);
      auto ks = maggi::optimize(s);
      const maggi::Kernel& r = ks.reactions;
      CHECK(r.base == "rhs");
      REQUIRE(r.base_body <= r.body.size());
      std::unordered_map<std::string, size_t> in_rhs;  // name -> index in rhs's body
      for (size_t i = 0; i < ks.rhs.body.size(); ++i) in_rhs[ks.rhs.body[i].lhs.get_name()] = i;
      size_t last = 0;
      for (size_t i = 0; i < r.base_body; ++i) {
        auto it = in_rhs.find(r.body[i].lhs.get_name());
        REQUIRE(it != in_rhs.end());
        const auto& a = ks.rhs.body[it->second];
        CHECK(a.lhs.is_equal(r.body[i].lhs));
        CHECK(a.rhs.is_equal(r.body[i].rhs));
        CHECK((i == 0 || it->second > last));
        last = it->second;
      }
      for (size_t i = r.base_body; i < r.body.size(); ++i) CHECK(in_rhs.count(r.body[i].lhs.get_name()) == 0);
      // the layout of optimize.hpp, from the derivation
      std::vector<ex> reac;
      if (ns) {
        for (int i = 0; i < s.n; ++i)
          for (int j = 0; j <= i; ++j) reac.push_back(s.M(i, j));
        for (int i = 0; i < s.n; ++i) reac.push_back(s.h[i]);
        for (int j = 0; j < s.m; ++j)
          for (int i = 0; i < s.n; ++i) reac.push_back(s.rows(j, i));
        for (int j = 0; j < s.m; ++j) reac.push_back(s.gamma[j]);
      } else {
        for (int a = 0; a < s.k; ++a)
          for (int b = 0; b <= a; ++b) reac.push_back(s.Mbar(a, b));
        for (int a = 0; a < s.k; ++a) reac.push_back(s.f[a]);
        for (int j = 0; j < s.m; ++j) reac.push_back(s.lambda0[j]);
        for (int j = 0; j < s.m; ++j)
          for (int b = 0; b < s.k; ++b) reac.push_back(s.lambda_w(j, b));
      }
      check_kernel(file + ": reactions", r, reac, s.steps, 9);
    }
}
