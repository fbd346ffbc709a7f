// Issue 16, item 4: the Euler-parameter conventions of parse/quaternion.hpp as maggi-gen forms them
// for a body (detail::body_kinematics) and the completion (the parser's rows): R(e) is Eigen's
// rotation of the same unit quaternion, R' R^T = [omega]x and R^T R' = [omega_b]x along an
// admissible velocity (e.e' = 0), the quasi-velocity rows are omega_b, the norm row is a
// holonomic constraint, and the block [2 e^T; 2 G] of a times the inverse the solve uses is 1.
#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <random>

#include "derive/derive.hpp"
#include "derive/detail/assemble.hpp"
#include "parse/parse.hpp"
#include "parse/quaternion.hpp"

using namespace GiNaC;

namespace {

double value(const ex& e, const exmap& at) {
  return ex_to<numeric>(e.subs(at).evalf()).to_double();
}

maggi::ModelSpec load(const std::string& file) {
  maggi::Diagnostics d;
  auto spec = maggi::parse_model(std::string(MAGGI_SOURCE_DIR) + "/models/" + file, d);
  INFO(maggi::format(d));
  REQUIRE(spec);
  return *spec;
}

}  // namespace

TEST_CASE("quaternion kinematics: R is Eigen's, R' R^T = [omega]x, R^T R' = [omega_b]x",
          "[assemble][quaternion]") {
  const auto spec = load("rigid_body_quaternion.yaml");
  REQUIRE(spec.bodies.size() == 1);
  const auto& b = spec.bodies[0];
  REQUIRE(b.quaternion);
  const auto k = maggi::detail::body_kinematics(spec, b);
  // R' as the total derivative of R's entries (the q' free symbols, as everywhere in derive)
  std::array<std::array<ex, 3>, 3> Rd;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) Rd[i][j] = maggi::detail::total_derivative(spec, k.R[i][j]);
  std::mt19937 rng(16);
  std::normal_distribution<double> N(0, 1);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::Vector4d e(N(rng), N(rng), N(rng), N(rng));
    e.normalize();
    Eigen::Vector4d ed(N(rng), N(rng), N(rng), N(rng));
    ed -= e.dot(ed) * e;  // tangent to |e| = 1
    exmap at;
    for (int j = 0; j < 4; ++j) {
      at[spec.coordinates[b.quaternion->coordinate[j]].q] = e[j];
      at[spec.coordinates[b.quaternion->coordinate[j]].qd] = ed[j];
    }
    Eigen::Matrix3d R, Rdot;
    Eigen::Vector3d w, wb;
    for (int i = 0; i < 3; ++i) {
      w[i] = value(k.omega[i], at);
      wb[i] = value(k.omega_b[i], at);
      for (int j = 0; j < 3; ++j) R(i, j) = value(k.R[i][j], at), Rdot(i, j) = value(Rd[i][j], at);
    }
    auto skew = [](const Eigen::Vector3d& v) {
      Eigen::Matrix3d S;
      S << 0, -v[2], v[1], v[2], 0, -v[0], -v[1], v[0], 0;
      return S;
    };
    // Entries are O(1) sums of a few products of O(1) numbers: 1e-14 is a few roundings.
    const Eigen::Matrix3d eigen_R = Eigen::Quaterniond(e[0], e[1], e[2], e[3]).toRotationMatrix();
    CHECK((R - eigen_R).cwiseAbs().maxCoeff() < 1e-14);
    CHECK((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-14);
    CHECK((Rdot * R.transpose() - skew(w)).cwiseAbs().maxCoeff() < 1e-13 * (1 + ed.norm()));
    CHECK((R.transpose() * Rdot - skew(wb)).cwiseAbs().maxCoeff() < 1e-13 * (1 + ed.norm()));
    CHECK((R * wb - w).cwiseAbs().maxCoeff() < 1e-13 * (1 + ed.norm()));
    // the speeds the parser formed are omega_b
    for (int i = 0; i < 3; ++i)
      CHECK(std::abs(value(spec.quasi_velocities[b.quaternion->first_speed + i].expr.value, at) - wb[i]) <
            1e-14 * (1 + ed.norm()));
  }
}

TEST_CASE("quaternion completion: the norm row, three speeds, and a block of a inverted without division",
          "[assemble][quaternion]") {
  const auto spec = load("rolling_ball_quaternion.yaml");
  const auto& qo = *spec.bodies[0].quaternion;
  REQUIRE(spec.holonomic_constraints.size() == 1);
  CHECK(spec.holonomic_constraints[0].name == "ball_norm");
  CHECK(qo.norm_row == 0);
  CHECK(spec.completion == maggi::Completion::quasi_velocities);
  REQUIRE(spec.quasi_velocities.size() == 3);
  CHECK(spec.quasi_velocities[0].name == "w1");
  CHECK(spec.quasi_velocities[0].expr.text == "2*(-e1*e0' + e0*e1' + e3*e2' - e2*e3')");
  maggi::Diagnostics d;
  auto sys = maggi::derive(spec, d);
  INFO(maggi::format(d));
  REQUIRE(sys);
  CHECK(sys->n == 6);
  CHECK(sys->m == 3);
  CHECK(sys->k == 3);
  CHECK(sys->speed_names == std::vector<std::string>{"w1", "w2", "w3"});
  // no singular set: the solve of a divides by nothing that depends on q
  CHECK(sys->singular.empty());
  INFO(sys->strategy);
  CHECK(sys->strategy.find("the quaternion of ball inverted as the transpose over 4") != std::string::npos);
  CHECK(sys->strategy.find("no pivot depends on q or t") != std::string::npos);
  // a = 2 [e^T; G] in the quaternion's columns; [e, G^T]/2 is its inverse at |e| = 1 (and only there)
  {
    maggi::quaternion::Row4 e;
    for (int j = 0; j < 4; ++j) e[j] = spec.coordinates[qo.coordinate[j]].q;
    const auto G = maggi::quaternion::G(e);
    matrix block(4, 4), inv(4, 4);
    const int rows[4] = {0, 3, 4, 5};  // the norm row (holonomic, first of m = 3), then the speeds
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) block(r, c) = sys->a(rows[r], qo.coordinate[c]);
    for (int i = 0; i < 4; ++i) {
      inv(i, 0) = e[i] / 2;
      for (int j = 0; j < 3; ++j) inv(i, j + 1) = G[j][i] / 2;
    }
    const ex n2 = pow(e[0], 2) + pow(e[1], 2) + pow(e[2], 2) + pow(e[3], 2);
    const matrix prod = block.mul(inv);
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) CHECK((prod(r, c) - (r == c ? n2 : ex(0))).expand().is_zero());
  }
}

namespace {

// x' = [q', wdot] and the reactions of a derived system at (q, w), parameters at their defaults:
// the steps evaluated in order (what the kernels compute), then Mbar wdot = f solved.
struct Evaluated {
  std::vector<double> xdot, lambda, Mbar;
};
Evaluated evaluate(const maggi::ModelSpec& spec, const maggi::MaggiSystem& S, const std::vector<double>& q,
                   const std::vector<double>& w) {
  exmap at;
  for (const auto& p : spec.parameters) at[p.sym] = p.default_value;
  for (int i = 0; i < S.n; ++i) at[S.q[i]] = q[i];
  for (int b = 0; b < S.k; ++b) at[S.w[b]] = w[b];
  at[S.t] = 0.0;
  auto num = [&](const ex& e) { return value(e.subs(S.qd_alias).subs(at), at); };
  for (const auto& st : S.steps) at[st.lhs] = num(st.rhs);
  Evaluated out;
  for (int i = 0; i < S.n; ++i) out.xdot.push_back(num(S.qd[i]));
  Eigen::MatrixXd M(S.k, S.k);
  Eigen::VectorXd f(S.k);
  for (int a = 0; a < S.k; ++a) {
    f(a) = num(S.f[a]);
    for (int b = 0; b < S.k; ++b) out.Mbar.push_back(M(a, b) = num(S.Mbar(a, b)));
  }
  const Eigen::VectorXd wd = M.partialPivLu().solve(f);
  for (int a = 0; a < S.k; ++a) out.xdot.push_back(wd(a));
  for (int j = 0; j < S.m; ++j) {
    double l = num(S.lambda0[j]);
    for (int b = 0; b < S.k; ++b) l += num(S.lambda_w(j, b)) * wd(b);
    out.lambda.push_back(l);
  }
  return out;
}

double largest(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s = std::max(s, std::abs(x));
  return s;
}

}  // namespace

TEST_CASE("quaternion equations reduced modulo e.e = 1: equal on |e| = 1, the mass matrix J",
          "[quaternion]") {
  for (const char* file : {"rigid_body_quaternion.yaml", "rolling_ball_quaternion.yaml"}) {
    INFO(file);
    const auto spec = load(file);
    maggi::Diagnostics d;
    maggi::DeriveOptions off;
    off.reduce_unit_norm = false;
    auto reduced = maggi::derive(spec, d), unreduced = maggi::derive(spec, d, off);
    INFO(maggi::format(d));
    REQUIRE(reduced);
    REQUIRE(unreduced);
    const auto& qo = *spec.bodies[0].quaternion;
    std::mt19937 gen(1616);
    std::normal_distribution<double> g(0, 1);
    double worst = 0;
    std::vector<double> first_Mbar;
    for (int trial = 0; trial < 50; ++trial) {
      std::vector<double> q(reduced->n), w(reduced->k);
      for (double& v : q) v = g(gen);
      for (double& v : w) v = 2 * g(gen);
      double n2 = 0;
      for (int j = 0; j < 4; ++j) n2 += q[qo.coordinate[j]] * q[qo.coordinate[j]];
      std::vector<double> unit = q;
      for (int j = 0; j < 4; ++j) unit[qo.coordinate[j]] /= std::sqrt(n2);
      const Evaluated r = evaluate(spec, *reduced, unit, w), u = evaluate(spec, *unreduced, unit, w);
      // The two forms are the same function on |e| = 1 evaluated through different arithmetic
      // (a few dozen operations of O(1) terms): they agree to rounding, 1e-13 x (1 + |rhs|)
      // leaves a factor of ~50 over double's 2.2e-16 per operation.
      const double size = largest(u.xdot);
      for (size_t i = 0; i < u.xdot.size(); ++i) {
        INFO("trial " << trial << " x'[" << i << "]: " << r.xdot[i] << " vs " << u.xdot[i]);
        CHECK(std::abs(r.xdot[i] - u.xdot[i]) <= 1e-13 * (1 + size));
        worst = std::max(worst, std::abs(r.xdot[i] - u.xdot[i]) / (1 + size));
      }
      // the reactions too, the norm row's excepted (its multiplier depends on the extension of the
      // kinematics off |e| = 1 and has no physical meaning; README "Quaternion orientation")
      const double lsize = largest(u.lambda);
      for (size_t j = 0; j < u.lambda.size(); ++j) {
        if (static_cast<int>(j) == reduced->holonomic_rows[qo.norm_row]) continue;
        INFO("trial " << trial << " lambda[" << j << "]: " << r.lambda[j] << " vs " << u.lambda[j]);
        CHECK(std::abs(r.lambda[j] - u.lambda[j]) <= 1e-13 * (1 + lsize));
      }
      // Off |e| = 1: q' = A w is untouched (the kinematics are not reduced, so e.e' = 0 holds at
      // any |e|, the same arithmetic in both forms).
      const Evaluated r2 = evaluate(spec, *reduced, q, w), u2 = evaluate(spec, *unreduced, q, w);
      for (int i = 0; i < reduced->n; ++i) CHECK(r2.xdot[i] == u2.xdot[i]);
      // The free body's reduced mass matrix is J at every e, where unreduced it is |e|^4 J (the
      // ball's depends on e through the vertical in body axes, m r^2 (1 - n n^T), also reduced).
      if (std::string(file) != "rigid_body_quaternion.yaml") continue;
      if (first_Mbar.empty()) first_Mbar = r.Mbar;
      for (size_t i = 0; i < r2.Mbar.size(); ++i) {
        CHECK(r2.Mbar[i] == first_Mbar[i]);
        CHECK(r.Mbar[i] == first_Mbar[i]);
      }
      const double stretch = n2 * n2;  // |e|^4, far from 1 for a normal draw
      if (std::abs(stretch - 1) > 0.1) CHECK(std::abs(u2.Mbar[0] - r2.Mbar[0]) > 1e-3 * std::abs(r2.Mbar[0]));
    }
    WARN(file << ": largest difference on |e| = 1: " << worst << " x (1 + |rhs|)");
  }
}
