// Issue #6, hard cases: parameters scaled over 1e-6 .. 1e6. Masses, lengths and times are
// rescaled together (a change of units: every parameter, coordinate, speed and input is
// multiplied by mass^a length^b time^c of its dimension), and the emitted rhs and reactions
// evaluated in double must agree with the same emitted code evaluated in long double to 1e-12
// relative. Under a change of units every term of a dimensionally homogeneous sum scales alike,
// so the double's relative rounding error must not depend on the units: a term that loses digits
// at some scale (an absolute constant hidden in the code, a sum of terms whose ratio changes with
// the units, overflow or underflow of an intermediate product) shows up here.
// It found one: the null-space solve (templates/null_space_solve.hpp.in) took an orthonormal basis
// in the coordinates' own units, which mixes lengths and angles; at length unit 1e6 it lost up to
// 9 digits (diff_drive_ns 5.6e-7, rolling_disk_ns 1.4e-10, turntable_ball_ns 2.7e-11) or failed
// its rank test (ntrailer_N4_ns: NaN). It now works in coordinates scaled by sqrt(M_ii); measured
// worst errors over all models and units are now 1.2e-14 (rolling_disk), all others below 6e-15.
#include <catch2/catch.hpp>

#include <Eigen/Dense>

#include <cctype>
#include <cmath>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "emitted_models.hpp"
#include "support/random.hpp"

using maggi::test::emitted_model;
using maggi::test::EmittedModel;

namespace {

struct Draw : maggi::test::Draw {
  Draw() : maggi::test::Draw(60606) {}
};

// Exponents of mass, length and time.
struct Dim {
  int M = 0, L = 0, T = 0;
};
// "1", "M", "L", "ML2", "LT-2", "T-1", "ML2T-2", ...
Dim dim(const std::string& s) {
  Dim d;
  for (std::size_t i = 0; i < s.size();) {
    const char c = s[i++];
    if (c == '1') continue;
    std::size_t len = 0;
    int e = 1;
    if (i < s.size() && (s[i] == '-' || std::isdigit(static_cast<unsigned char>(s[i])))) e = std::stoi(s.substr(i), &len);
    i += len;
    (c == 'M' ? d.M : c == 'L' ? d.L : d.T) += e;
  }
  return d;
}

const Dim kForce = dim("MLT-2"), kTorque = dim("ML2T-2");

// The physical dimension of everything the kernels read and write, per model. Speeds are the
// models' quasi-velocities (a rate of a length: L T^-1; of an angle: T^-1). A reaction is the
// multiplier of its constraint row: lambda times the row's rate is a power (M L^2 T^-3), so a row
// that is a velocity (L T^-1) has a force as its multiplier, and the pendulum's differentiated
// x^2 + y^2 - l^2 (rate L^2 T^-1) has M T^-2.
struct Dimensions {
  std::map<std::string, std::string> parameters, inputs;
  std::vector<std::string> state, reactions;
};

const std::map<std::string, Dimensions>& dimensions() {
  static const std::map<std::string, Dimensions> table = [] {
    std::map<std::string, Dimensions> t;
    const Dimensions sled{{{"m", "M"}, {"I", "ML2"}, {"s", "L"}},
                          {{"X", "MLT-2"}, {"Y", "MLT-2"}, {"M", "ML2T-2"}},
                          {"L", "L", "1", "LT-1", "T-1"},
                          {"MLT-2"}};
    t["sled"] = sled;
    t["sled_dependent"] = sled;  // speeds x' (L T^-1) and phi' (T^-1): the same dimensions
    Dimensions trailer{{}, {{"F", "MLT-2"}, {"tau", "ML2T-2"}}, {"L", "L"}, {}};
    for (int j = 0; j <= 4; ++j) {
      trailer.parameters["m" + std::to_string(j)] = "M";
      trailer.parameters["J" + std::to_string(j)] = "ML2";
      trailer.parameters["s" + std::to_string(j)] = "L";
      if (j > 0) trailer.parameters["L" + std::to_string(j)] = "L";
      trailer.state.push_back("1");  // th_j
      trailer.reactions.push_back("MLT-2");
    }
    trailer.state.push_back("LT-1");  // v
    trailer.state.push_back("T-1");   // w
    t["ntrailer_N4"] = trailer;
    t["rolling_disk"] = {{{"m", "M"}, {"r", "L"}, {"g", "LT-2"}},
                         {},
                         {"L", "L", "1", "1", "1", "T-1", "T-1", "T-1"},
                         {"MLT-2", "MLT-2"}};
    t["double_pendulum"] = {{{"m1", "M"}, {"m2", "M"}, {"l1", "L"}, {"l2", "L"}, {"g", "LT-2"}},
                            {},
                            {"1", "1", "T-1", "T-1"},
                            {}};
    t["turntable_ball"] = {{{"m", "M"}, {"r", "L"}, {"Omega", "T-1"}},
                           {},
                           {"L", "L", "1", "1", "1", "T-1", "T-1", "T-1"},
                           {"MLT-2", "MLT-2"}};
    t["diff_drive"] = {{{"mc", "M"}, {"Ic", "ML2"}, {"d", "L"}, {"mw", "M"}, {"Ja", "ML2"}, {"Jd", "ML2"},
                        {"r", "L"}, {"b", "L"}},
                       {{"tau_R", "ML2T-2"}, {"tau_L", "ML2T-2"}},
                       {"L", "L", "1", "1", "1", "LT-1", "T-1"},
                       {"MLT-2", "MLT-2", "MLT-2"}};
    t["cartesian_pendulum"] = {{{"m", "M"}, {"l", "L"}, {"g", "LT-2"}}, {}, {"L", "L", "LT-1"}, {"MT-2"}};
    return t;
  }();
  return table;
}

struct Units {
  double mass, length, time;
  double of(const Dim& d) const { return std::pow(mass, d.M) * std::pow(length, d.L) * std::pow(time, d.T); }
  double of(const std::string& d) const { return of(dim(d)); }
};

// One evaluation point of a model in units `U`: the dimensionless draw times the units.
struct Point {
  double t;
  std::vector<double> x, p, u;
};

// A state on the model's range (the singular sets of the coordinates avoided, as in the
// Routh-Voss test), parameters the perturbed defaults, inputs of order one, all dimensionless.
// `base` is the model's name without the formulation suffix _ns.
Point dimensionless_point(const EmittedModel& M, const std::string& base, Draw& d) {
  Point pt{d(0, 2), std::vector<double>(M.n + M.k), M.parameter_defaults, std::vector<double>(M.n_inputs)};
  for (int i = 0; i < M.n; ++i) pt.x[i] = d(-3, 3);
  if (base == "sled_dependent") pt.x[2] = d(-1.2, 1.2);  // cos(phi) = 0: its pivot
  if (base == "turntable_ball" || base == "rolling_disk") pt.x[3] = d(-1.2, 1.2);  // cos = 0: Euler angles
  if (base == "cartesian_pendulum") {  // on the circle x^2 + y^2 = l^2
    const double th = d(-M_PI, M_PI);
    pt.p[1] *= d(0.7, 1.4);
    pt.x[0] = pt.p[1] * std::sin(th), pt.x[1] = -pt.p[1] * std::cos(th);
  }
  for (int b = 0; b < M.k; ++b) pt.x[M.n + b] = d(-2, 2);
  for (int i = 0; i < int(pt.p.size()); ++i)
    if (!(base == "cartesian_pendulum" && i == 1)) pt.p[i] *= d(0.7, 1.4);
  for (auto& ui : pt.u) ui = d(-3, 3);
  if (M.formulation_kind == "null_space" && M.m > 0) {
    // speeds q' admissible: minus the least-squares misfit a^+ (a q' + a_t), as in test_null_space
    std::vector<double> a(M.m * M.n), r(M.m);
    M.constraint_matrix(pt.t, pt.x.data(), pt.p.data(), pt.u.data(), a.data());
    M.constraint_residuals(pt.t, pt.x.data(), pt.p.data(), pt.u.data(), r.data());
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> A(a.data(), M.m, M.n);
    const Eigen::VectorXd dq = A.completeOrthogonalDecomposition().solve(Eigen::Map<Eigen::VectorXd>(r.data(), M.m));
    for (int i = 0; i < M.n; ++i) pt.x[M.n + i] -= dq(i);
  }
  return pt;
}

struct Scaled {
  Point pt;
  std::vector<double> state_unit, rate_unit, reaction_unit;  // x_i, xdot_i, lambda_k
};

Scaled in_units(const EmittedModel& M, const Dimensions& D, const Point& pt, const Units& U) {
  Scaled s{pt, {}, {}, {}};
  s.pt.t = pt.t * U.time;
  for (std::size_t i = 0; i < pt.p.size(); ++i) s.pt.p[i] = pt.p[i] * U.of(D.parameters.at(M.parameter_names[i]));
  for (std::size_t i = 0; i < pt.u.size(); ++i) s.pt.u[i] = pt.u[i] * U.of(D.inputs.at(M.input_names[i]));
  for (std::size_t i = 0; i < pt.x.size(); ++i) {
    const Dim d = dim(D.state[i]);
    s.state_unit.push_back(U.of(d));
    s.rate_unit.push_back(U.of(Dim{d.M, d.L, d.T - 1}));
    s.pt.x[i] = pt.x[i] * s.state_unit.back();
  }
  for (const auto& r : D.reactions) s.reaction_unit.push_back(U.of(r));
  return s;
}

struct Evaluation {
  std::vector<double> rhs, reactions;
  std::vector<long double> rhs_long, reactions_long;
};

Evaluation evaluate(const EmittedModel& M, const Point& pt) {
  Evaluation e{std::vector<double>(M.n + M.k), std::vector<double>(M.m), std::vector<long double>(M.n + M.k),
               std::vector<long double>(M.m)};
  M.rhs(pt.t, pt.x.data(), pt.p.data(), pt.u.data(), e.rhs.data());
  M.reactions(pt.t, pt.x.data(), pt.p.data(), pt.u.data(), e.reactions.data());
  // the same double inputs, widened exactly: only the arithmetic differs
  std::vector<long double> x(pt.x.begin(), pt.x.end()), p(pt.p.begin(), pt.p.end()), u(pt.u.begin(), pt.u.end());
  M.rhs_long(pt.t, x.data(), p.data(), u.data(), e.rhs_long.data());
  M.reactions_long(pt.t, x.data(), p.data(), u.data(), e.reactions_long.data());
  return e;
}

// The error measure: each component is divided by its unit (the scaled vector becomes the
// dimensionless one, whose components are commensurable), and the largest deviation is taken
// relative to the largest dimensionless component of the long-double result:
//   max_i |f_i - F_i| / unit_i  /  max_j |F_j| / unit_j.
// A norm-wise relative error: rounding in a backward-stable evaluation is bounded by it, while a
// component that happens to be near zero (a rate that vanishes at this state) is not asked for
// digits it cannot have. Without the units the norm would mix, e.g., m/s with 1/s, and at
// length unit 1e6 the angular rates would vanish from it.
double relative_error(const std::vector<double>& f, const std::vector<long double>& F, const std::vector<double>& unit) {
  long double err = 0, scale = 0;
  for (std::size_t i = 0; i < f.size(); ++i) {
    err = std::max(err, std::abs(f[i] - F[i]) / unit[i]);
    scale = std::max(scale, std::abs(F[i]) / unit[i]);
  }
  return double(err / scale);
}

// The long-double result in units U, made dimensionless, against the long-double result at unit
// scale: a check of the dimension table above (a wrong entry gives O(1) differences).
double covariance_error(const std::vector<long double>& scaled, const std::vector<double>& unit,
                        const std::vector<long double>& base) {
  long double err = 0, scale = 0;
  for (std::size_t i = 0; i < base.size(); ++i) {
    err = std::max(err, std::abs(scaled[i] / unit[i] - base[i]));
    scale = std::max(scale, std::abs(base[i]));
  }
  return double(err / scale);
}

}  // namespace

TEST_CASE("parameters scaled over 1e-6 .. 1e6: double agrees with long double to 1e-12", "[generated][scaling]") {
  const double powers[] = {1e-6, 1e-3, 1.0, 1e3, 1e6};
  // Each model in Maggi's formulation (its header's speeds) and in the null-space one (_ns, state [q, q']).
  std::vector<std::pair<std::string, std::string>> models;
  for (const char* name : {"sled", "sled_dependent", "ntrailer_N4", "rolling_disk", "double_pendulum",
                           "turntable_ball", "diff_drive", "cartesian_pendulum"})
    for (const char* suffix : {"", "_ns"}) models.emplace_back(name, suffix);
  for (const auto& [name, suffix] : models) {
    const EmittedModel& M = emitted_model(name + suffix);
    Dimensions D = dimensions().at(name);
    if (M.formulation_kind == "null_space") {  // the speeds are the coordinates' rates
      D.state.resize(std::size_t(M.n));
      for (int i = 0; i < M.n; ++i) {
        const Dim q = dim(D.state[std::size_t(i)]);
        D.state.push_back("M" + std::to_string(q.M) + "L" + std::to_string(q.L) + "T" + std::to_string(q.T - 1));
      }
    }
    REQUIRE(int(D.state.size()) == M.n + M.k);
    REQUIRE(int(D.reactions.size()) == M.m);
    DYNAMIC_SECTION(M.name) {
      Draw d;
      double worst_rhs = 0, worst_reactions = 0;
      std::string worst_at;
      for (int trial = 0; trial < 12; ++trial) {
        const Point base = dimensionless_point(M, name, d);
        const Evaluation at_one = evaluate(M, base);
        for (double mass : powers)
          for (double length : powers)
            for (double time : {1e-3, 1.0, 1e3}) {
              const Units U{mass, length, time};
              const Scaled s = in_units(M, D, base, U);
              const Evaluation e = evaluate(M, s.pt);
              std::ostringstream where;
              where << M.name << " trial " << trial << ", units mass " << mass << ", length " << length << ", time "
                    << time;
              INFO(where.str());
              // The scaled inputs are rounded to double, a relative change of 1e-16 that the
              // kernels amplify by their condition number (< 1e3 at these draws): 1e-11.
              CHECK(covariance_error(e.rhs_long, s.rate_unit, at_one.rhs_long) < 1e-11);
              const double erhs = relative_error(e.rhs, e.rhs_long, s.rate_unit);
              // 1e-12 (the bound): the kernels' few hundred operations round to ~1e-15
              // at any units, so 1e-12 leaves a factor 1000 and still catches a lost digit
              // triple (a cancellation of terms 1e3 above the result).
              CHECK(erhs < 1e-12);
              if (erhs > worst_rhs) worst_rhs = erhs, worst_at = where.str();
              if (M.m > 0) {
                CHECK(covariance_error(e.reactions_long, s.reaction_unit, at_one.reactions_long) < 1e-11);
                const double ereac = relative_error(e.reactions, e.reactions_long, s.reaction_unit);
                CHECK(ereac < 1e-12);
                worst_reactions = std::max(worst_reactions, ereac);
              }
            }
      }
      WARN(M.name << ": worst relative error rhs " << worst_rhs << " (" << worst_at << "), reactions "
                << worst_reactions);
    }
  }
}
