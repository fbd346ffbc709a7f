// Issue 6, item 1: the formulation a scene runs in. The Hadamard sleigh (y' dependent) through its
// partition's singular set cos(phi) = 0, 100 times: the null space (the scene's auto default) stays
// on the closed-form circle, the Hadamard form is refused. And the null space agrees with
// Maggi's quasi-velocity form where both are regular.
#include <catch2/catch.hpp>

#include <cmath>

#include "run/integrate.hpp"
#include "run/report.hpp"
#include "support.hpp"

using namespace maggi::run;
using namespace maggi::run::test;

TEST_CASE("sled_turning: the null space stays on the circle through cos(phi) = 0, 100 times", "[formulations]") {
  auto model = emitted_model("models/sled_dependent.yaml", maggi::HeaderOptions{"auto"});
  REQUIRE(model->formulation_kind == "null_space");  // auto: the Hadamard form has a singular set
  Scene sc;
  const Problem pb = bound_scene("models/scenes/sled_turning.yaml", model, &sc);
  REQUIRE(sc.formulation == "auto");
  Trajectory<double> tr;
  const RunStats st = integrate(pb, RunSettings::from(sc.integrator), tr);
  CHECK(st.steps > 0);
  const double v = pb.x0[3], w = pb.x0[5], R = v / w;  // x' = v, phi' = w at phi = 0
  const auto E = energies(pb, tr);
  double drift = 0, off_circle = 0;
  int crossings = 0;
  for (std::size_t r = 0; r < tr.t.size(); ++r) {
    const double* x = tr.row(r);
    drift = std::max(drift, std::abs(E[r] - E[0]) / E[0]);
    off_circle = std::max(off_circle, std::abs(std::hypot(x[0], x[1] - R) - R));
    if (r > 0 && std::cos(tr.row(r - 1)[2]) * std::cos(x[2]) <= 0) ++crossings;
  }
  CHECK(crossings >= 100);
  // The bounds at tolerance 1e-12 (measured: residual 6.7e-11, drift 1.4e-10)
  CHECK(max_residual(pb, tr) < 1e-10);
  CHECK(drift < 1e-9);
  // on the circle of radius v/w about (0, v/w): the global error of rkf78 at rtol 1e-12 over
  // 50 revolutions, 1e-9 relative to R = 0.16
  CHECK(off_circle < 1e-9 * 1e2 * R);
}

TEST_CASE("sled_turning: the Hadamard form is refused at its singular set, never silently wrong", "[formulations]") {
  auto model = emitted_model("models/sled_dependent.yaml", maggi::HeaderOptions{"maggi"});
  REQUIRE(model->formulation_kind == "hadamard");
  REQUIRE(model->n_pivots == 1);
  Scene sc;
  const Problem pb = bound_scene("models/scenes/sled_turning.yaml", model, &sc);
  Trajectory<double> tr;
  try {
    integrate(pb, RunSettings::from(sc.integrator), tr);
    FAIL("the Hadamard-form run crossed cos(phi) = 0 without an error");
  } catch (const IntegrationError& e) {
    CHECK(std::string(e.what()).find("singular set") != std::string::npos);
    CHECK(std::string(e.what()).find("cos(phi)") != std::string::npos);
    CHECK(e.time() < 0.26);  // the first crossing is at t = 0.25
  }
}

TEST_CASE("null space and Maggi's quasi-velocities give the same motion where both are regular", "[formulations]") {
  auto maggi = emitted_model("models/sled.yaml");
  auto null_space = emitted_model("models/sled.yaml", maggi::HeaderOptions{"null_space"});
  REQUIRE(maggi->formulation_kind == "maggi");
  REQUIRE(null_space->formulation_kind == "null_space");
  Scene sc;
  const Problem a = bound_scene("models/scenes/sled_forced.yaml", maggi, &sc);
  const Problem b = bound_scene("models/scenes/sled_forced.yaml", null_space);
  RunSettings rs = RunSettings::from(sc.integrator);
  rs.method = Method::rkf78, rs.rtol = 1e-12, rs.atol = 1e-14;
  Trajectory<double> ta, tb;
  integrate(a, rs, ta);
  integrate(b, rs, tb);
  REQUIRE(ta.t.size() == tb.t.size());
  const auto Ea = energies(a, ta), Eb = energies(b, tb);
  for (std::size_t r = 0; r < ta.t.size(); ++r) {
    // two integrations at rtol 1e-12 of O(1) quantities over 10 time units: 1e-9 covers both errors
    for (int i = 0; i < 3; ++i) CHECK(std::abs(ta.row(r)[i] - tb.row(r)[i]) < 1e-9);
    CHECK(std::abs(Ea[r] - Eb[r]) < 1e-9);
  }
}

TEST_CASE("a mass matrix that is not positive definite is an error naming the time, the state and the quantity",
          "[formulations]") {
  for (const char* formulation : {"maggi", "null_space"}) {
    DYNAMIC_SECTION(formulation) {
      auto model = emitted_model("models/sled.yaml", maggi::HeaderOptions{formulation});
      Scene sc;
      Problem pb = bound_scene("models/scenes/sled_forced.yaml", model, &sc);  // velocities: both formulations
      pb.p[std::size_t(model->index_of_parameter("I"))] = -0.4;  // a negative moment of inertia
      Trajectory<double> tr;
      try {
        integrate(pb, RunSettings::from(sc.integrator), tr);
        FAIL("integrated with a negative inertia");
      } catch (const IntegrationError& e) {
        const std::string what = e.what();
        CHECK(e.time() == 0.0);
        CHECK(what.find("at t = 0 ") != std::string::npos);
        CHECK(what.find("not positive definite") != std::string::npos);
        CHECK(what.find("phi = 0") != std::string::npos);  // the state
        CHECK(what.find("d(") != std::string::npos);        // the quantity
      }
    }
  }
}

TEST_CASE("a scene written for the Hadamard form runs in the null space: its speeds are read as rates",
          "[formulations]") {
  // sled_dependent's speeds are x_dot, phi_dot; the null space's x_dot, y_dot, phi_dot: y' from the blade
  auto model = emitted_model("models/sled_dependent.yaml", maggi::HeaderOptions{"null_space"});
  maggi::Diagnostics diags;
  auto sc = load_scene(source_path("models/scenes/sled_turning.yaml"), diags);
  REQUIRE(sc);
  sc->velocities.clear();
  sc->initial = {{"x", 0, {}}, {"y", 0, {}}, {"phi", 0.3, {}}, {"x_dot", 2.0, {}}, {"phi_dot", 1.0, {}}};
  auto pb = bind_scene(*sc, model, diags);
  INFO(maggi::format(diags));
  REQUIRE(pb);
  CHECK(std::abs(pb->x0[3] - 2.0) < 1e-14);  // a least-squares solve: to rounding
  CHECK(std::abs(pb->x0[4] - 2.0 * std::tan(0.3)) < 1e-14);  // y' = tan(phi) x', to rounding
  CHECK(std::abs(pb->x0[5] - 1.0) < 1e-14);
}
