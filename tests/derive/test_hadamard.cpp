// Issue 11, item 5: the Hadamard form (dependent:) solves a with the same block-triangular solve as
// the quasi-velocity form, blocks of more than 4 rows by structured elimination, and its summary
// and singular sets agree. Checked here at the derive/optimize level; the emitted headers of the
// same models are compared with Routh-Voss and with each other in tests/generated/test_hadamard.cpp.
#include <catch2/catch.hpp>

#include <Eigen/Dense>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <random>

#include "derive/derive.hpp"
#include "optimize/optimize.hpp"
#include "parse/parse.hpp"

using namespace GiNaC;

namespace {

struct Derived {
  maggi::ModelSpec spec;
  maggi::MaggiSystem sys;
  double derive_s = 0;
};

Derived derive_text(const std::string& text, const std::string& name) {
  maggi::Diagnostics d;
  auto spec = maggi::parse_model_text(text, name, d);
  INFO(maggi::format(d));
  REQUIRE(spec);
  auto t0 = std::chrono::steady_clock::now();
  auto sys = maggi::derive(*spec, d);
  auto t1 = std::chrono::steady_clock::now();
  INFO(maggi::format(d));
  REQUIRE(sys);
  return {*spec, *sys, std::chrono::duration<double>(t1 - t0).count()};
}

Derived derive_file(const std::string& file) {
  maggi::Diagnostics d;
  auto spec = maggi::parse_model(std::string(MAGGI_SOURCE_DIR) + "/models/" + file, d);
  INFO(file << ": " << maggi::format(d));
  REQUIRE(spec);
  auto t0 = std::chrono::steady_clock::now();
  auto sys = maggi::derive(*spec, d);
  auto t1 = std::chrono::steady_clock::now();
  INFO(file << ": " << maggi::format(d));
  REQUIRE(sys);
  return {*spec, *sys, std::chrono::duration<double>(t1 - t0).count()};
}

bool depends_on_configuration(const ex& e, const maggi::MaggiSystem& s) {
  if (e.has(s.t)) return true;
  for (const auto& q : s.q)
    if (e.has(q)) return true;
  return false;
}

// Values for every model symbol at a random point (q, speeds, parameters, inputs, t).
exmap random_point(const Derived& D, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.3, 1.2);
  exmap v;
  v[D.sys.t] = u(rng);
  for (const auto& q : D.sys.q) v[q] = u(rng);
  for (const auto& w : D.sys.w) v[w] = u(rng);
  for (const auto& p : D.spec.parameters) v[p.sym] = u(rng);
  for (const auto& in : D.spec.inputs) v[in.sym] = u(rng);
  return v;
}

double value(const ex& e, const exmap& v) { return ex_to<numeric>(e.subs(v).evalf()).to_double(); }

// The steps evaluated in order at a point: the emitted code's arithmetic, without emitting it.
exmap with_steps(const maggi::MaggiSystem& S, exmap v) {
  for (const auto& st : S.steps) v[st.lhs] = ex_to<numeric>(st.rhs.subs(v).evalf());
  return v;
}

// det a_D (the dependent columns of the model's rows) at a point.
double det_dependent_block(const maggi::MaggiSystem& S, const exmap& v) {
  Eigen::MatrixXd aD(S.m, S.m);
  for (int r = 0; r < S.m; ++r)
    for (int j = 0; j < S.m; ++j) aD(r, j) = value(S.rows(r, S.dependent[j]), v);
  return aD.determinant();
}

// q' from the derivation's steps against a numerical solve of a q' = [0; w] - a_t with the
// model's rows: checks the block solve (closed-form blocks, structured elimination, its pivots).
void check_kinematics(const Derived& D, int points) {
  const auto& S = D.sys;
  std::mt19937 rng(11);
  for (int trial = 0; trial < points; ++trial) {
    exmap v = random_point(D, rng);
    exmap all = with_steps(S, v);
    Eigen::MatrixXd a(S.n, S.n);
    Eigen::VectorXd rhs(S.n);
    for (int r = 0; r < S.n; ++r) {
      for (int c = 0; c < S.n; ++c) a(r, c) = value(S.a(r, c), v);
      rhs(r) = (r < S.m ? 0.0 : value(S.w[r - S.m], v)) - value(S.a_t[r], v);
    }
    Eigen::VectorXd qd = a.fullPivLu().solve(rhs);
    for (int i = 0; i < S.n; ++i) {
      double got = value(ex(S.qd[i]).subs(S.qd_alias), all);
      // a few dozen operations on O(1) values, a of condition ~1e2 at these points: 1e-11
      CHECK(std::abs(got - qd(i)) <= 1e-11 * (1 + qd.lpNorm<Eigen::Infinity>()));
    }
  }
}

}  // namespace

TEST_CASE("Hadamard and quasi-velocity forms of one model cost the same", "[derive][hadamard]") {
  for (const auto& [quasi, dep] : {std::pair<std::string, std::string>{"vehicle.yaml", "vehicle_dependent.yaml"},
                                   {"fourbar_cartesian.yaml", "fourbar_cartesian_dependent.yaml"}}) {
    DYNAMIC_SECTION(dep) {
      Derived Q = derive_file(quasi), H = derive_file(dep);
      REQUIRE(H.sys.hadamard);
      REQUIRE(!Q.sys.hadamard);
      REQUIRE(Q.sys.k == H.sys.k);
      const int ops_q = maggi::optimize(Q.sys).rhs.ops, ops_h = maggi::optimize(H.sys).rhs.ops;
      // Timings are reported, not asserted (bench/hadamard measures them side by side).
      WARN(dep << ": rhs ops " << ops_h << " (Hadamard) vs " << ops_q << " (quasi-velocities); derive "
                << H.derive_s << " s vs " << Q.derive_s << " s");
      CHECK(ops_h <= 1.5 * ops_q);
      CHECK(ops_q <= 1.5 * ops_h);
      // the same a (the model's rows, then the independent q' in coordinate order): the same plan
      CHECK(H.sys.strategy == Q.sys.strategy);
      CHECK(H.sys.singular.size() == Q.sys.singular.size());
    }
  }
}

TEST_CASE("the n-trailer with x', th0' independent: Hadamard and quasi-velocity forms cost the same",
          "[derive][hadamard]") {
  // a_D = the rows' columns y, th1..thN: lower triangular with cos(th0) and -L_k on the diagonal.
  // Forming its inverse symbolically (the old path) took > 300 s at N = 8; solved by blocks, the
  // two forms are the same a.
  for (int N : {4, 8}) {
    DYNAMIC_SECTION("N = " << N) {
      std::ifstream in(std::string(MAGGI_SOURCE_DIR) + "/models/ntrailer/ntrailer_N" + std::to_string(N) + ".yaml");
      std::stringstream ss;
      ss << in.rdbuf();
      const std::string text = ss.str(), body = text.substr(0, text.find("quasi_velocities:"));
      std::string dependent = "dependent: [y";
      for (int i = 1; i <= N; ++i) dependent += ", th" + std::to_string(i);
      Derived Q = derive_text(body + "quasi_velocities:\n  xd: \"x'\"\n  w: \"th0'\"\n", "q.yaml");
      Derived H = derive_text(body + dependent + "]\n", "h.yaml");
      REQUIRE(H.sys.hadamard);
      const int ops_q = maggi::optimize(Q.sys).rhs.ops, ops_h = maggi::optimize(H.sys).rhs.ops;
      WARN("n-trailer N = " << N << ": rhs ops " << ops_h << " (Hadamard) vs " << ops_q << " (quasi-velocities); derive "
                            << H.derive_s << " s vs " << Q.derive_s << " s");
      CHECK(ops_h <= 1.5 * ops_q);
      CHECK(ops_q <= 1.5 * ops_h);
      REQUIRE(H.sys.singular.size() == 1);  // cos(th0): the tractor across x
      CHECK(H.sys.strategy.find("1 pivot determinant depends on q") != std::string::npos);
      check_kinematics(H, 3);
    }
  }
}

TEST_CASE("the summary and the singular sets agree, for every model of the library", "[derive][hadamard]") {
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(std::string(MAGGI_SOURCE_DIR) + "/models"))
    if (e.path().extension() == ".yaml") files.push_back(e.path().filename().string());
  for (const char* nt : {"ntrailer/ntrailer_N1.yaml", "ntrailer/ntrailer_N4.yaml"}) files.push_back(nt);
  std::sort(files.begin(), files.end());
  REQUIRE(files.size() >= 14);
  for (const auto& f : files) {
    DYNAMIC_SECTION(f) {
      Derived D = derive_file(f);
      const auto& S = D.sys;
      if (S.formulation == maggi::Formulation::null_space) continue;
      int pivots = 0, elimination = 0;
      for (const auto& s : S.singular) {
        INFO(s.what << ": " << s.expression);
        CHECK(depends_on_configuration(s.expression, S));  // a set in q or t, never a parameter's
        (s.what.rfind("elimination pivot", 0) == 0 ? elimination : pivots) += 1;
      }
      INFO(S.strategy);
      if (pivots == 0 && elimination == 0) {
        CHECK(S.strategy.find("no pivot depends on q") != std::string::npos);
      } else {
        CHECK(S.strategy.find("no pivot depends on q") == std::string::npos);
        CHECK(S.strategy.find(std::to_string(pivots) + " pivot determinant") != std::string::npos);
        if (elimination > 0)
          CHECK(S.strategy.find(std::to_string(elimination) + " elimination pivot") != std::string::npos);
      }
      if (S.hadamard) {
        // The block pivots are the factors of det a_D (Eq. 36): their product over det a_D is a
        // function of the parameters alone, the same at two configurations with equal parameters.
        std::mt19937 rng(5);
        exmap v1 = random_point(D, rng), v2 = random_point(D, rng);
        for (const auto& p : D.spec.parameters) v2[p.sym] = v1[p.sym];
        auto ratio = [&](const exmap& v) {
          double prod = 1;
          for (const auto& s : S.singular) prod *= value(s.expression, v);
          return prod / det_dependent_block(S, v);
        };
        CHECK(ratio(v1) == Approx(ratio(v2)).epsilon(1e-12));
      }
    }
  }
}

TEST_CASE("a coupled block of 6 rows (Cartesian four-bar) is solved by structured elimination", "[derive][hadamard]") {
  for (const char* f : {"fourbar_cartesian.yaml", "fourbar_cartesian_dependent.yaml"}) {
    DYNAMIC_SECTION(f) {
      Derived D = derive_file(f);
      INFO(D.sys.strategy);
      CHECK(D.sys.strategy.find("the coupled block of 6 rows by structured elimination at run time (4 pivots, 4 of "
                                "them free of q and t, then a closed-form 2x2 Schur complement)") != std::string::npos);
      // its one singular set is coupler and rocker aligned: L2 L3 sin(th3 - th2) up to sign
      REQUIRE(D.sys.singular.size() == 1);
      const auto& c = D.spec.coordinates;
      auto parameter = [&](const std::string& name) {
        for (const auto& p : D.spec.parameters)
          if (p.name == name) return ex(p.sym);
        FAIL("no parameter " << name);
        return ex(0);
      };
      const ex L2 = parameter("L2"), L3 = parameter("L3");
      const ex expected = L2 * L3 * sin(c[8].q - c[5].q);
      std::mt19937 rng(3);
      for (int trial = 0; trial < 5; ++trial) {
        exmap v = random_point(D, rng);
        CHECK(std::abs(value(D.sys.singular[0].expression, v)) == Approx(std::abs(value(expected, v))).epsilon(1e-12));
      }
      check_kinematics(D, 5);
    }
  }
}

TEST_CASE("structured elimination with pivots that depend on q reports each of them", "[derive][hadamard]") {
  // Five rows coupled in a cycle, every entry depending on q6: no pivot free of q exists, and
  // det = cos(q6)^5 + sin(q6)^5 (a circulant). The elimination divides by q-dependent pivots, each
  // a singular set of its own (where it vanishes while det does not, the form is still singular).
  const std::string text =
      "name: cycle\n"
      "coordinates: [q1, q2, q3, q4, q5, q6]\n"
      "kinetic_energy: \"(q1'^2 + q2'^2 + q3'^2 + q4'^2 + q5'^2 + q6'^2)/2\"\n"
      "constraints:\n"
      "  - \"cos(q6)*q1' + sin(q6)*q2' - q6'\"\n"
      "  - \"cos(q6)*q2' + sin(q6)*q3'\"\n"
      "  - \"cos(q6)*q3' + sin(q6)*q4'\"\n"
      "  - \"cos(q6)*q4' + sin(q6)*q5'\"\n"
      "  - \"cos(q6)*q5' + sin(q6)*q1'\"\n"
      "dependent: [q1, q2, q3, q4, q5]\n";
  Derived D = derive_text(text, "cycle.yaml");
  INFO(D.sys.strategy);
  CHECK(D.sys.strategy.find("5 rows by structured elimination") != std::string::npos);
  int elimination = 0, pivots = 0;
  for (const auto& s : D.sys.singular) (s.what.rfind("elimination pivot", 0) == 0 ? elimination : pivots) += 1;
  CHECK(elimination >= 1);
  CHECK(pivots == 1);
  CHECK(D.sys.strategy.find(std::to_string(elimination) + " elimination pivot") != std::string::npos);
  // the block determinant is the circulant's
  std::mt19937 rng(9);
  for (int trial = 0; trial < 5; ++trial) {
    exmap v = random_point(D, rng);
    double q6 = ex_to<numeric>(v[D.spec.coordinates[5].q]).to_double();
    for (const auto& s : D.sys.singular)
      if (s.what.rfind("pivot of the dependent", 0) == 0)
        CHECK(std::abs(value(s.expression, v)) ==
              Approx(std::abs(std::pow(std::cos(q6), 5) + std::pow(std::sin(q6), 5))).epsilon(1e-12));
  }
  check_kinematics(D, 5);
}

TEST_CASE("the vehicle's Hadamard form: the pivot is det a_D = L r cos(delta), q' as solved numerically",
          "[derive][hadamard]") {
  Derived D = derive_file("vehicle_dependent.yaml");
  REQUIRE(D.sys.singular.size() == 1);
  REQUIRE(D.sys.m == 5);
  std::mt19937 rng(4);
  for (int trial = 0; trial < 5; ++trial) {
    exmap v = random_point(D, rng);
    CHECK(std::abs(value(D.sys.singular[0].expression, v)) == Approx(std::abs(det_dependent_block(D.sys, v))).epsilon(1e-12));
  }
  check_kinematics(D, 5);
}
