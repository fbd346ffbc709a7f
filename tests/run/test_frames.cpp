// Models written with frames, points, joints and wheels (README "Frames, points, joints, wheels")
// against the same systems written by hand in expanded scalars: the same state, and rhs agreeing at
// random states, parameters and inputs; and the energy T + V conserved by the vehicle and the disk
// with no inputs (issue 16, items 1-5). Both sides run on the tape evaluator (no compile).
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "run/evaluator.hpp"
#include "run/session.hpp"
#include "support.hpp"

using namespace maggi::run;
using namespace maggi::run::test;

namespace {

struct Pair {
  const char* hand;
  const char* frames;
};

}  // namespace

TEST_CASE("models written with frames give the hand-written models' rhs", "[frames]") {
  const Pair pairs[] = {{"models/vehicle.yaml", "models/vehicle_frames.yaml"},
                        {"models/rolling_disk.yaml", "models/rolling_disk_frames.yaml"},
                        {"models/fourbar_cartesian.yaml", "models/fourbar_frames.yaml"},
                        {"models/double_pendulum.yaml", "models/double_pendulum_joints.yaml"}};
  std::mt19937 gen(1616);
  std::uniform_real_distribution<double> u(-1, 1), scale(0.5, 1.5);
  for (const Pair& p : pairs) {
    INFO(p.hand << " vs " << p.frames);
    auto A = tape_model_at(source_path(p.hand)), B = tape_model_at(source_path(p.frames));
    REQUIRE(A->state_names == B->state_names);
    REQUIRE(A->parameter_names == B->parameter_names);
    REQUIRE(A->input_names == B->input_names);
    REQUIRE(A->n_constraints == B->n_constraints);
    double worst_of_all = 0;
    for (int trial = 0; trial < 200; ++trial) {
      std::vector<double> x(A->n_state), par(A->default_parameters), in(A->n_inputs);
      for (double& v : x) v = 1.5 * u(gen);
      for (double& v : par) v *= scale(gen);
      for (double& v : in) v = 3 * u(gen);
      std::vector<double> xa(A->n_state), xb(A->n_state);
      A->f64.rhs(0.1, x.data(), par.data(), in.data(), xa.data());
      B->f64.rhs(0.1, x.data(), par.data(), in.data(), xb.data());
      double size = 0;
      for (double v : xa) size = std::max(size, std::abs(v));
      // The same equations through differently ordered arithmetic (products of rotations kept as
      // products, rows along other directions). The random states also come near singular sets
      // (the disk's tilt near horizontal, the four-bar near a folded pose), where the solve
      // amplifies roundings by the matrix's condition: the largest difference measured over the
      // 200 states was 2.2e-13 x (1 + |rhs|) (printed below), so 1e-11 leaves a factor 45, and
      // still separates any modelling difference (a wrong term is O(1) relative).
      double worst = 0;
      for (int i = 0; i < A->n_state; ++i) {
        const double diff = std::abs(xa[i] - xb[i]);
        worst = std::max(worst, diff / (1 + size));
        INFO("trial " << trial << " " << A->state_names[i] << ": " << xa[i] << " vs " << xb[i] << ", |diff| "
                      << diff);
        CHECK(diff <= 1e-11 * (1 + size));
      }
      worst_of_all = std::max(worst_of_all, worst);
    }
    WARN(p.frames << ": largest |difference| / (1 + |rhs|) over 200 states " << worst_of_all);
  }
}

TEST_CASE("the vehicle and the disk written with frames conserve T + V without inputs", "[frames]") {
  for (const char* model : {"models/vehicle_frames.yaml", "models/rolling_disk_frames.yaml"}) {
    INFO(model);
    auto M = tape_model_at(source_path(model));
    REQUIRE(M->f64.kinetic_energy);
    REQUIRE(M->f64.potential_energy);
    std::mt19937 gen(16);
    std::uniform_real_distribution<double> u(-1, 1);
    const std::vector<double>& par = M->default_parameters;
    std::vector<double> in(M->n_inputs, 0.0);
    auto energy = [&](const std::vector<double>& x) {
      return M->f64.kinetic_energy(0, x.data(), par.data(), in.data()) +
             M->f64.potential_energy(0, x.data(), par.data(), in.data());
    };
    for (int trial = 0; trial < 50; ++trial) {
      std::vector<double> x(M->n_state);
      for (double& v : x) v = 1.2 * u(gen);
      // on the holonomic row z - r = 0 of the vehicle (its speeds keep the velocity rows)
      if (M->n_holonomic > 0) x[2] = par[14];  // r
      std::vector<double> f(M->n_state);
      M->f64.rhs(0, x.data(), par.data(), in.data(), f.data());
      // dE/dt = grad E . f by a central difference of step h: truncation O(h^2) ~ 1e-10 and
      // rounding 1e-16 E / h ~ 1e-11 E; a missing or wrong term of T, V or the rows gives O(1)
      const double h = 1e-5;
      std::vector<double> xp(x), xm(x);
      for (int i = 0; i < M->n_state; ++i) {
        xp[i] += h * f[i];
        xm[i] -= h * f[i];
      }
      const double E = energy(x), dE = (energy(xp) - energy(xm)) / (2 * h);
      INFO("trial " << trial << ": E " << E << ", dE/dt " << dE);
      CHECK(std::abs(dE) <= 1e-7 * (1 + std::abs(E)));
    }
  }
}
