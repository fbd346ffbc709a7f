// Wheels on a ground z = h(x, y) (README "Wheels on a surface z = h(x, y)", issue 16 item 3): the
// disk on an inclined plane written with `ground: {height: ...}` against the same disk with its
// contact written by hand in the incline's axes (tests/run/fixtures/rolling_disk_incline_hand.yaml);
// the curved-ground formulation (the contact's x, y as coordinates, three contact rows) on the same
// plane against the closed form; T + V conserved on the incline and, along a simulated trajectory,
// in the bowl (models/rolling_disk_bowl.yaml), whose contact rows keep their residuals small, and both
// against the Routh-Voss multiplier formulation (tests/support/routh_voss.hpp). Every
// model runs on the tape evaluator (no compile).
#include <Eigen/Dense>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "run/evaluator.hpp"
#include "run/integrate.hpp"
#include "run/report.hpp"
#include "run/session.hpp"
#include "support.hpp"
#include "support/routh_voss.hpp"
#include "support/tolerance.hpp"

using namespace maggi::run;
using namespace maggi::run::test;
using Eigen::AngleAxisd;
using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {

constexpr const char* kIncline = "models/rolling_disk_incline.yaml";
constexpr const char* kHand = "tests/run/fixtures/rolling_disk_incline_hand.yaml";
constexpr const char* kBowl = "models/rolling_disk_bowl.yaml";


std::string text_of(const std::string& relative) {
  std::ifstream in(source_path(relative));
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// models/rolling_disk_incline.yaml with `from` replaced by `to` (each must occur once), written
// beside the build's cache: a variant of the same model
std::string variant(const std::string& name, std::vector<std::pair<std::string, std::string>> edits) {
  std::string text = text_of(kIncline);
  for (const auto& [from, to] : edits) {
    const auto at = text.find(from);
    REQUIRE(at != std::string::npos);
    text.replace(at, from.size(), to);
  }
  const auto path = std::filesystem::path(default_cache_dir()) / (name + ".yaml");
  std::filesystem::create_directories(path.parent_path());
  std::ofstream(path) << text;
  return path.string();
}

double parameter(const CompiledModel& m, const char* name) {
  const int i = m.index_of_parameter(name);
  REQUIRE(i >= 0);
  return m.default_parameters[std::size_t(i)];
}

// the disk's frames of rolling_disk_incline.yaml: B = Ry(beta) Rz(psi) Rx(theta)
Matrix3d lean_axes(double beta, double psi, double theta) {
  return (AngleAxisd(beta, Vector3d::UnitY()) * AngleAxisd(psi, Vector3d::UnitZ()) *
          AngleAxisd(theta, Vector3d::UnitX()))
      .toRotationMatrix();
}

std::vector<double> rhs_of(const CompiledModel& m, const std::vector<double>& x,
                           const std::vector<double>& p) {
  std::vector<double> f(std::size_t(m.n_state));
  std::vector<double> u(std::size_t(m.n_inputs), 0.0);
  m.f64.rhs(0.0, x.data(), p.data(), u.data(), f.data());
  return f;
}

}  // namespace

TEST_CASE("a disk on an incline written with ground: {height} gives the hand-rotated incline's rhs",
          "[ground]") {
  const auto hand = tape_model_at(source_path(kHand));
  const std::pair<const char*, std::string> models[] = {
      {"rows: ground", source_path(kIncline)},
      {"rows: wheel", variant("ground_incline_rows_wheel",
                              {{"radius: r, ground:", "radius: r, rows: wheel, ground:"},
                               {"name: rolling_disk_incline", "name: rolling_disk_incline_rows_wheel"}})}};
  for (const auto& [what, path] : models) {
    INFO(what);
    const auto M = tape_model_at(path);
    REQUIRE(M->state_names == hand->state_names);
    REQUIRE(M->parameter_names == hand->parameter_names);
    REQUIRE(M->n_constraints == hand->n_constraints);
    REQUIRE(M->n_holonomic == 1);
    std::mt19937 gen(1603);
    std::uniform_real_distribution<double> u(-1, 1), scale(0.5, 1.5);
    double worst_of_all = 0;
    for (int trial = 0; trial < 200; ++trial) {
      std::vector<double> x(std::size_t(M->n_state)), par(M->default_parameters);
      for (double& v : x) v = 1.5 * u(gen);
      x[4] = 1.2 * u(gen);  // the lean: |theta| <= 1.2, cos(theta) >= 0.36, off lying flat on the incline
      for (double& v : par) v *= scale(gen);
      const auto a = rhs_of(*M, x, par), b = rhs_of(*hand, x, par);
      double size = 0;
      for (double v : b) size = std::max(size, std::abs(v));
      // The same equations, the rows scaled (the height row by 1/cos(beta)) and recombined (x, y
      // against the incline's axes), the contact point through sqrt(1 - (n.a)^2) instead of B.z:
      // double roundings amplified by the rows' solve, whose pivots divide by cos(theta) >= 0.36.
      // Measured largest |difference| / (1 + |rhs|) over the 200 states: 6.3e-15 (rows: ground) and
      // 1.6e-14 (rows: wheel), printed below (GiNaC's term order, hence the roundings, varies from
      // run to run); 1e-12 leaves a factor ~60 and still separates any modelling difference (a
      // wrong term is O(1) relative).
      double worst = 0;
      for (int i = 0; i < M->n_state; ++i) {
        const double diff = std::abs(a[std::size_t(i)] - b[std::size_t(i)]);
        worst = std::max(worst, diff / (1 + size));
        INFO("trial " << trial << " " << M->state_names[std::size_t(i)] << ": " << a[std::size_t(i)] << " vs "
                      << b[std::size_t(i)]);
        CHECK(diff <= 1e-12 * (1 + size));
      }
      worst_of_all = std::max(worst_of_all, worst);
    }
    WARN(what << ": largest |difference| / (1 + |rhs|) over 200 states " << worst_of_all);
  }
}

TEST_CASE("the disk on the incline conserves T + V with gravity along the slope", "[ground]") {
  const auto M = tape_model_at(source_path(kIncline));
  const std::vector<double>& par = M->default_parameters;
  const double beta = parameter(*M, "beta"), r = parameter(*M, "r");
  std::vector<double> in(std::size_t(M->n_inputs), 0.0);
  auto energy = [&](const std::vector<double>& x) {
    return M->f64.kinetic_energy(0, x.data(), par.data(), in.data()) +
           M->f64.potential_energy(0, x.data(), par.data(), in.data());
  };
  std::mt19937 gen(160);
  std::uniform_real_distribution<double> u(-1, 1);
  double worst = 0;
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<double> x(std::size_t(M->n_state));
    for (double& v : x) v = 1.2 * u(gen);
    // on the incline: T.z . (G - r B.z) = 0 with T.z . B.z = cos(theta)
    x[2] = (r * std::cos(x[4]) - std::sin(beta) * x[0]) / std::cos(beta);
    std::vector<double> f(x.size());
    M->f64.rhs(0, x.data(), par.data(), in.data(), f.data());
    // dE/dt = grad E . f by a central difference of step h: truncation O(h^2) ~ 1e-10, rounding
    // 1e-16 E / h ~ 1e-11 E; gravity along the slope does work m g (v_G . e_z) ~ 10 here, so a
    // missing row or a wrong normal gives dE/dt = O(1)
    const double h = 1e-5;
    std::vector<double> xp(x), xm(x);
    for (std::size_t i = 0; i < x.size(); ++i) {
      xp[i] += h * f[i];
      xm[i] -= h * f[i];
    }
    const double E = energy(x), dE = (energy(xp) - energy(xm)) / (2 * h);
    INFO("trial " << trial << ": E " << E << ", dE/dt " << dE << ", Z' " << f[2]);
    CHECK(std::abs(dE) <= 1e-7 * (1 + std::abs(E)));
    worst = std::max(worst, std::abs(dE) / (1 + std::abs(E)));
    // and gravity does work along the slope: the centre moves across the horizontal
    if (trial == 0) CHECK(std::abs(f[2]) > 1e-3);
  }
  WARN("incline: largest |dE/dt| / (1 + |E|) over 50 states " << worst);
}

TEST_CASE("the curved-ground rows (contact coordinates) on a plane give the closed form's motion",
          "[ground]") {
  const auto closed = tape_model_at(source_path(kIncline));
  const auto general = tape_model_at(variant(
      "ground_incline_contact_coordinates",
      {{"coordinates: [X, Y, Z, psi, theta, phi]", "coordinates: [X, Y, Z, psi, theta, phi, xc, yc]"},
       {"ground: {height: \"-tan(beta)*x\"}", "ground: {height: \"-tan(beta)*x\", contact: [xc, yc]}"},
       {"name: rolling_disk_incline", "name: rolling_disk_incline_contact_coordinates"}}));
  REQUIRE(general->n_state == closed->n_state + 2);
  REQUIRE(general->n_holonomic == 3);  // disk_plane, disk_rim, disk_tangent
  const std::vector<double>& par = closed->default_parameters;
  const double beta = parameter(*closed, "beta"), r = parameter(*closed, "r");
  std::mt19937 gen(1616);
  std::uniform_real_distribution<double> u(-1, 1);
  auto contact = [&](const double* q) -> Vector3d {  // C = G - r B.z (a value: no Eigen expression)
    return Vector3d(q[0], q[1], q[2]) - r * lean_axes(beta, q[3], q[4]).col(2);
  };
  double worst = 0, worst_rate = 0;
  for (int trial = 0; trial < 100; ++trial) {
    std::vector<double> x(std::size_t(closed->n_state));
    for (double& v : x) v = 1.2 * u(gen);
    x[2] = (r * std::cos(x[4]) - std::sin(beta) * x[0]) / std::cos(beta);
    const Vector3d C = contact(x.data());
    // the general state: q, xc, yc, then the speeds
    std::vector<double> xg(x.begin(), x.begin() + 6);
    xg.push_back(C.x());
    xg.push_back(C.y());
    xg.insert(xg.end(), x.begin() + 6, x.end());
    std::vector<double> pos(3);
    std::vector<double> in(std::size_t(general->n_inputs), 0.0);
    general->f64.position_residuals(0, xg.data(), par.data(), in.data(), pos.data());
    INFO("position residuals " << pos[0] << " " << pos[1] << " " << pos[2] << " at xc " << C.x() << ", yc "
                               << C.y() << ", X " << x[0] << ", Z " << x[2]);
    for (double v : pos) REQUIRE(std::abs(v) < 1e-12);  // a consistent state (the rows are O(1) off it)
    const auto a = rhs_of(*closed, x, par), b = rhs_of(*general, xg, par);
    double size = 0;
    for (double v : a) size = std::max(size, std::abs(v));
    // the common components: the same motion through other rows (3 contact rows of the two extra
    // coordinates instead of the closed form's height row); roundings amplified by the rows' solve
    // (measured largest 3.9e-15 and 8.3e-15 relative in two runs, printed below; 1e-12 leaves a
    // factor ~100)
    for (int i = 0; i < closed->n_state; ++i) {
      const int j = i < 6 ? i : i + 2;
      INFO("trial " << trial << " " << closed->state_names[std::size_t(i)] << ": " << a[std::size_t(i)]
                    << " vs " << b[std::size_t(j)]);
      CHECK(std::abs(a[std::size_t(i)] - b[std::size_t(j)]) <= 1e-12 * (1 + size));
      worst = std::max(worst, std::abs(a[std::size_t(i)] - b[std::size_t(j)]) / (1 + size));
    }
    // xc', yc' are the contact point's velocity dC/dt along q' (central difference, step 1e-5:
    // truncation ~1e-10 of |C'''| ~ 10, rounding 1e-16/1e-5; measured largest 4.6e-11, 1e-8 x (1 +
    // |rhs|) leaves a factor > 200)
    const double h = 1e-5;
    std::vector<double> qp(x.begin(), x.begin() + 6), qm(qp);
    for (int i = 0; i < 6; ++i) {
      qp[std::size_t(i)] += h * a[std::size_t(i)];
      qm[std::size_t(i)] -= h * a[std::size_t(i)];
    }
    const Vector3d rate = (contact(qp.data()) - contact(qm.data())) / (2 * h);
    INFO("trial " << trial << ": xc' " << b[6] << " vs " << rate.x() << ", yc' " << b[7] << " vs "
                  << rate.y());
    CHECK(std::abs(b[6] - rate.x()) <= 1e-8 * (1 + size));
    CHECK(std::abs(b[7] - rate.y()) <= 1e-8 * (1 + size));
    worst_rate = std::max({worst_rate, std::abs(b[6] - rate.x()), std::abs(b[7] - rate.y())});
  }
  WARN("contact coordinates on the incline: largest rhs difference / (1 + |rhs|) "
       << worst << ", largest |xc' - dC_x/dt| " << worst_rate);
}

TEST_CASE("rolling_disk_bowl: T + V conserved and the contact rows held along a trajectory", "[ground]") {
  const auto B = tape_model_at(source_path(kBowl));
  Scene sc;
  const Problem pb = bound_scene("tests/run/fixtures/rolling_disk_bowl_scene.yaml", B, &sc);
  Trajectory<double> tr;
  const RunStats st = integrate(pb, RunSettings::from(sc), tr);
  REQUIRE(tr.t.size() == pb.times.size());
  const auto E = energies(pb, tr);
  const int ixc = B->index_of_state("xc"), iyc = B->index_of_state("yc"), ith = B->index_of_state("theta");
  double drift = 0, reach = 0, lean = 0;
  for (std::size_t k = 0; k < tr.t.size(); ++k) {
    drift = std::max(drift, std::abs(E[k] - E[0]) / std::abs(E[0]));
    reach = std::max(reach, std::hypot(tr.row(k)[ixc], tr.row(k)[iyc]));
    lean = std::max(lean, std::abs(tr.row(k)[ith]));
  }
  // the Routh-Voss multiplier formulation (Eqs. 16-17, assembled independently from the model
  // file) at every 10th output: on the trajectory, not at random states, which for the bowl lie off
  // the contact rows and near their singular set (a pivot determinant that vanishes with them)
  const maggi::test::RouthVoss rv(source_path(kBowl));
  double worst_rv = 0;
  for (std::size_t k = 0; k < tr.t.size(); k += 10) {
    const std::vector<double> x(tr.row(k), tr.row(k) + B->n_state);
    std::vector<double> xd(x.size()), rxd, rlam, in(std::size_t(B->n_inputs), 0.0);
    B->f64.rhs(tr.t[k], x.data(), pb.p.data(), in.data(), xd.data());
    rv.evaluate(tr.t[k], x, pb.p, in, rxd, rlam);
    // test_generated's bound for every emitted model against Routh-Voss, 1e-10 (measured 5.7e-14)
    MAGGI_CHECK_VECTORS(xd, rxd, 1e-10, "bowl xdot at t = " + std::to_string(tr.t[k]));
    for (std::size_t i = 0; i < xd.size(); ++i)
      worst_rv = std::max(worst_rv, std::abs(xd[i] - rxd[i]) / (1 + maggi::test::norm_inf(rxd)));
  }
  const ResidualMaxima res = residual_maxima(pb, tr);
  INFO(st.steps << " steps, " << st.rhs_evals << " rhs; relative energy drift " << drift
                << "; largest |contact| " << reach << ", |theta| " << lean << "; residuals: position "
                << res.position << ", velocity " << res.velocity);
  WARN("rolling_disk_bowl: " << st.steps << " steps, energy drift " << drift << ", position residual "
                             << res.position << ", reach " << reach
                             << ", largest |rhs - Routh-Voss| / (1 + |rhs|) " << worst_rv);
  // it climbs the bowl's side (slope 2 k rho ~ 0.3 at the reach), where the normal is not e_z
  CHECK(reach > 0.25);
  // the scene's dopri5 at rtol 1e-12 over 3 time units, 2954 steps: measured relative drift 6.5e-13
  // and position residual 2.6e-13 (the contact rows are integrated, not projected: they drift with
  // the local error); 1e-10 leaves two orders of margin, and a wrong contact point does work O(1)
  CHECK(drift < 1e-10);
  CHECK(res.position < 1e-10);
  CHECK(res.velocity < 1e-12);  // velocity rows hold by construction (q' from the speeds)
}

TEST_CASE("the incline's rhs agrees with the Routh-Voss multiplier formulation at random states",
          "[ground]") {
  for (const char* model : {kIncline}) {
    INFO(model);
    const auto M = tape_model_at(source_path(model));
    const maggi::test::RouthVoss rv(source_path(model));
    REQUIRE(2 * rv.n() - rv.m() == M->n_state);  // x = [q, w]
    REQUIRE(rv.m() == M->n_constraints);
    std::mt19937 gen(1617);
    std::uniform_real_distribution<double> u(-1, 1), scale(0.7, 1.4);
    double worst = 0;
    for (int trial = 0; trial < 40; ++trial) {
      std::vector<double> x(std::size_t(M->n_state)), p(M->default_parameters),
          in(std::size_t(M->n_inputs), 0.0);
      for (double& v : x) v = u(gen);
      x[4] = 1.2 * u(gen);  // the lean, off lying flat
      for (double& v : p) v *= scale(gen);
      std::vector<double> xd(x.size()), rxd, rlam;
      M->f64.rhs(0.3, x.data(), p.data(), in.data(), xd.data());
      rv.evaluate(0.3, x, p, in, rxd, rlam);
      // two formulations (Maggi's equations with the rows' block solve against the saddle-point
      // system of Eqs. 16-17 by Eigen): test_generated's bound for every emitted model, 1e-10
      // (measured 3.6e-15)
      MAGGI_CHECK_VECTORS(xd, rxd, 1e-10, std::string(model) + " xdot");
      for (std::size_t i = 0; i < xd.size(); ++i)
        worst = std::max(worst, std::abs(xd[i] - rxd[i]) / (1 + maggi::test::norm_inf(rxd)));
    }
    WARN(model << ": largest |rhs - Routh-Voss| / (1 + |rhs|) over 40 states " << worst);
  }
}
