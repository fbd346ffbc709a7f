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
