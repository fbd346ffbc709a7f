// Issue 6, item 2 (drift control, measured) and the pendulum scenes of item 3: the Cartesian
// pendulum (holonomic x^2 + y^2 = l^2) over 1000 periods, unstabilized, with Baumgarte terms and
// with a projection after each step, in the maggi layout (x, y, v) and the null space
// (x, y, x', y'); every integration loop (fixed, controlled, dense, CVODE) with projection; no
// allocation per step with drift control on.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "run/integrate.hpp"
#include "run/report.hpp"
#include "run/stabilization.hpp"
#include "support.hpp"
#include "support/allocation_counter.hpp"

using namespace maggi::run;
using namespace maggi::run::test;

namespace {

constexpr const char* kModel = "models/cartesian_pendulum.yaml";
// 4 sqrt(l/g) K(sin^2(1/2)) for l = 1, g = 9.81 (the scenes' comment)
constexpr double kPeriod = 2.139137600558689;

std::shared_ptr<const CompiledModel> maggi_pendulum() { return emitted_model(kModel); }
std::shared_ptr<const CompiledModel> null_space_pendulum() {
  return emitted_model(kModel, maggi::HeaderOptions{"null_space"});
}

struct Outcome {
  RunStats stats;
  ResidualMaxima residual;
  double energy_drift = 0;  // max |E - E(0)| / |E(0)|
  double return_error = 0;  // max |q(t_end) - q(0)|: after whole periods the bob is back
};

Outcome run(const Problem& pb, const RunSettings& rs) {
  Trajectory<double> tr;
  Outcome o;
  o.stats = integrate(pb, rs, tr);
  o.residual = residual_maxima(pb, tr);
  const auto E = energies(pb, tr);
  for (double e : E) o.energy_drift = std::max(o.energy_drift, std::abs(e - E.front()) / std::abs(E.front()));
  for (int i = 0; i < 2; ++i) o.return_error = std::max(o.return_error, std::abs(tr.row(tr.t.size() - 1)[i] - tr.row(0)[i]));
  return o;
}

Outcome run_scene(const std::string& scene, std::shared_ptr<const CompiledModel> model, Scene* sc_out = nullptr) {
  Scene sc;
  const Problem pb = bound_scene(scene, model, &sc);
  if (sc_out) *sc_out = sc;
  return run(pb, RunSettings::from(sc));
}

// The projected scene's problem cut to `periods` periods (for the loops other than dense dopri5).
Problem shortened(std::shared_ptr<const CompiledModel> model, int periods) {
  Problem pb = bound_scene("models/scenes/pendulum_projected.yaml", model);
  pb.times.clear();
  for (int k = 0; k <= 8 * periods; ++k) pb.times.push_back(k * kPeriod / 8);
  return pb;
}

RunSettings with(Method m, double rtol, double step, Stabilization s) {
  RunSettings rs;
  rs.method = m, rs.rtol = rtol, rs.atol = rtol * 1e-2, rs.step = step, rs.stabilization = s;
  return rs;
}

}  // namespace

TEST_CASE("pendulum scenes: 1000 periods, the drift-control key as written", "[stabilization]") {
  Scene sc;
  bound_scene("models/scenes/pendulum_projected.yaml", maggi_pendulum(), &sc);
  CHECK(sc.stabilization.method == Stabilization::projection);
  CHECK(sc.t_end == Approx(1000 * kPeriod).epsilon(1e-15));
  bound_scene("models/scenes/pendulum_free_drift.yaml", maggi_pendulum(), &sc);
  CHECK(sc.stabilization.method == Stabilization::none);
  bound_scene("models/scenes/pendulum_baumgarte.yaml", maggi_pendulum(), &sc);
  CHECK(sc.stabilization.method == Stabilization::baumgarte);
  CHECK(sc.stabilization.alpha == 0);  // the rule from the step size
}

TEST_CASE("pendulum, maggi layout: projection keeps |f| < 1e-10 over 1000 periods, free drift is larger",
          "[stabilization]") {
  const auto model = maggi_pendulum();
  REQUIRE(model->formulation_kind == "maggi");
  REQUIRE(model->n_holonomic == 1);
  const Outcome proj = run_scene("models/scenes/pendulum_projected.yaml", model);
  const Outcome free = run_scene("models/scenes/pendulum_free_drift.yaml", model);
  const Outcome baum = run_scene("models/scenes/pendulum_baumgarte.yaml", model);
  INFO("position residual: projected " << proj.residual.position << ", free " << free.residual.position
                                       << ", baumgarte " << baum.residual.position);
  INFO("energy drift: projected " << proj.energy_drift << ", free " << free.energy_drift << ", baumgarte "
                                  << baum.energy_drift);
  INFO("rhs: projected " << proj.stats.rhs_evals << ", free " << free.stats.rhs_evals << ", baumgarte "
                         << baum.stats.rhs_evals);
  // the bound
  CHECK(proj.residual.position < 1e-10);
  CHECK(proj.stats.projections > 0);
  CHECK(proj.stats.projection_iterations >= proj.stats.projections);
  // the drift is there without control, and grows: measured 2.6e-08 vs 1.6e-15
  CHECK(free.residual.position > 1e-9);
  CHECK(free.residual.position > 1e3 * proj.residual.position);
  // Baumgarte bounds it without projecting: measured 1.3e-10 with alpha = 1/(2 dt_out) = 1.87
  CHECK(baum.stats.baumgarte_alpha == Approx(0.5 / (kPeriod / 8)));
  CHECK(baum.residual.position < 1e-9);
  CHECK(free.residual.position > 100 * baum.residual.position);
  // q' = kinematics(x): velocity rows hold by construction in this layout, whatever the control
  for (const Outcome* o : {&proj, &free, &baum}) CHECK(o->residual.velocity < 1e-12);
  // energy (T + V) over 1000 periods: dopri5's own error at rtol 1e-10, not the drift control's
  CHECK(proj.energy_drift < 1e-6);
  CHECK(baum.energy_drift < 1e-6);
  // after 1000 whole periods the bob is back where it started: the phase error of rtol 1e-10
  CHECK(proj.return_error < 1e-3);
}

TEST_CASE("pendulum, null space: projection keeps both levels small, Baumgarte bounds them", "[stabilization]") {
  const auto model = null_space_pendulum();
  REQUIRE(model->formulation_kind == "null_space");
  REQUIRE(model->n_state == 4);
  const Outcome proj = run_scene("models/scenes/pendulum_projected.yaml", model);
  const Outcome free = run_scene("models/scenes/pendulum_free_drift.yaml", model);
  const Outcome baum = run_scene("models/scenes/pendulum_baumgarte.yaml", model);
  INFO("position: projected " << proj.residual.position << ", free " << free.residual.position << ", baumgarte "
                              << baum.residual.position);
  INFO("velocity: projected " << proj.residual.velocity << ", free " << free.residual.velocity << ", baumgarte "
                              << baum.residual.velocity);
  INFO("energy drift: projected " << proj.energy_drift << ", free " << free.energy_drift << ", baumgarte "
                                  << baum.energy_drift);
  CHECK(proj.residual.position < 1e-10);
  CHECK(proj.residual.velocity < 1e-10);
  // both levels drift in the null space without control
  CHECK(free.residual.position > 1e3 * proj.residual.position);
  CHECK(free.residual.velocity > 1e3 * proj.residual.velocity);
  CHECK(baum.residual.position < 1e-9);
  CHECK(baum.residual.velocity < 1e-9);
  CHECK(free.residual.position > 10 * baum.residual.position);
  CHECK(proj.energy_drift < 1e-6);
}

TEST_CASE("projection in every integration loop: fixed, controlled, dense, CVODE BDF", "[stabilization]") {
  const auto model = maggi_pendulum();
  const Problem pb = shortened(model, 50);
  const auto ns = null_space_pendulum();
  const Problem pb_ns = shortened(ns, 50);
  struct Case {
    const char* what;
    RunSettings rs;
  };
  const Case cases[] = {
      {"rk4 fixed", with(Method::rk4, 0, kPeriod / 80, Stabilization::projection)},
      {"rkf78 controlled", with(Method::rkf78, 1e-9, 0, Stabilization::projection)},
      {"dopri5 controlled (FSAL restart)", [] {
         RunSettings rs = with(Method::dopri5, 1e-9, 0, Stabilization::projection);
         rs.dense = false;
         return rs;
       }()},
      {"bulirsch_stoer dense", with(Method::bulirsch_stoer, 1e-9, 0, Stabilization::projection)},
      {"rosenbrock4 dense", with(Method::rosenbrock4, 1e-8, 0, Stabilization::projection)},
      {"cvode_bdf (CVodeSetProjFn)", with(Method::cvode_bdf, 1e-8, 0, Stabilization::projection)},
  };
  for (const auto& c : cases) {
    for (const Problem* p : {&pb, &pb_ns}) {
      RunSettings none = c.rs;
      none.stabilization = Stabilization::none;
      const Outcome a = run(*p, c.rs), b = run(*p, none);
      INFO(c.what << " (" << p->model->formulation_kind << "): position " << a.residual.position << " vs "
                  << b.residual.position << " unprojected, velocity " << a.residual.velocity << " vs "
                  << b.residual.velocity);
      CHECK(a.stats.projections > 0);
      CHECK(a.residual.position < 1e-12);
      CHECK(a.residual.velocity < 1e-12);
      CHECK(b.residual.position > 10 * a.residual.position);
      // the projected motion is the same pendulum: back at the start after 50 periods
      CHECK(a.return_error < 1e-2);
    }
  }
}

TEST_CASE("Baumgarte with a fixed step: alpha from the output interval, not 1/(2h)", "[stabilization]") {
  const auto model = null_space_pendulum();
  const Problem pb = shortened(model, 50);
  const double h = kPeriod / 400;
  RunSettings rs = with(Method::rk4, 0, h, Stabilization::baumgarte);
  const Outcome b = run(pb, rs);
  rs.stabilization = Stabilization::none;
  const Outcome f = run(pb, rs);
  rs.stabilization = Stabilization::baumgarte, rs.baumgarte_alpha = 0.5 / h;
  const Outcome stiff = run(pb, rs);
  CHECK(b.stats.baumgarte_alpha == Approx(0.5 / (kPeriod / 8)));
  CHECK(stiff.stats.baumgarte_alpha == Approx(0.5 / h));
  INFO("rk4 h = T/400, null space: position " << b.residual.position << " vs " << f.residual.position
                                              << " free, " << stiff.residual.position << " at alpha = 1/(2h); velocity "
                                              << b.residual.velocity << " vs " << f.residual.velocity << " free, "
                                              << stiff.residual.velocity << " at alpha = 1/(2h)");
  // measured: position 7.0e-9 vs 1.7e-4, velocity 9.8e-9 vs 3.2e-6
  CHECK(b.residual.position < f.residual.position / 1000);
  CHECK(b.residual.velocity < f.residual.velocity / 10);
  // why the rule is not 1/(2h): stable, but the correction's truncation error grows with alpha
  // (measured: velocity residual 3.6e-4, 100x the free run's)
  CHECK(stiff.residual.velocity > 100 * b.residual.velocity);
}

TEST_CASE("Baumgarte in the implicit methods: the correction's Jacobian keeps rosenbrock4's steps", "[stabilization]") {
  const Problem pb = shortened(null_space_pendulum(), 50);
  const Outcome b = run(pb, with(Method::rosenbrock4, 1e-8, 0, Stabilization::baumgarte));
  const Outcome f = run(pb, with(Method::rosenbrock4, 1e-8, 0, Stabilization::none));
  INFO("rosenbrock4: position " << b.residual.position << " vs " << f.residual.position << " free, steps "
                                << b.stats.steps << " vs " << f.stats.steps);
  CHECK(b.residual.position < f.residual.position / 100);
  // measured 23 000 vs 21 415; without the correction's Jacobian 80 509
  CHECK(b.stats.steps < 2 * f.stats.steps);
  for (Method m : {Method::cvode_adams, Method::cvode_bdf}) {
    const Outcome cb = run(pb, with(m, 1e-8, 0, Stabilization::baumgarte));
    const Outcome cf = run(pb, with(m, 1e-8, 0, Stabilization::none));
    INFO(name_of(m) << ": position " << cb.residual.position << " vs " << cf.residual.position << " free");
    CHECK(cb.residual.position < cf.residual.position / 100);
  }
}

TEST_CASE("cvode_adams cannot project (SUNDIALS: BDF only): a clear error", "[stabilization]") {
  const Problem pb = shortened(maggi_pendulum(), 1);
  Trajectory<double> tr;
  try {
    integrate(pb, with(Method::cvode_adams, 1e-8, 0, Stabilization::projection), tr);
    FAIL("cvode_adams with projection ran");
  } catch (const IntegrationError& e) {
    CHECK(std::string(e.what()).find("BDF only") != std::string::npos);
  }
}

TEST_CASE("drift control allocates nothing per step", "[stabilization]") {
  const auto model = null_space_pendulum();
  const Problem pb = shortened(model, 10);
  for (Stabilization s : {Stabilization::baumgarte, Stabilization::projection}) {
    for (Method m : {Method::rk4, Method::dopri5, Method::rkf78}) {
      const bool fixed = m == Method::rk4;
      const RunSettings coarse = with(m, fixed ? 0 : 1e-5, fixed ? kPeriod / 16 : 0, s);
      const RunSettings fine = with(m, fixed ? 0 : 1e-11, fixed ? kPeriod / 256 : 0, s);
      const auto allocations = [&](const RunSettings& rs, long* steps) {
        Trajectory<double> tr;
        const long before = maggi::test::allocation_count();
        *steps = integrate(pb, rs, tr).steps;
        return maggi::test::allocation_count() - before;
      };
      long s1 = 0, s2 = 0;
      const long a1 = allocations(coarse, &s1), a2 = allocations(fine, &s2);
      INFO(name_of(m) << (s == Stabilization::baumgarte ? " baumgarte: " : " projection: ") << a1
                      << " allocations in " << s1 << " steps, " << a2 << " in " << s2);
      CHECK(s2 > s1);
      CHECK(a2 == a1);
    }
  }
}

TEST_CASE("sled_turning (null space, velocity rows only): projection keeps them at rounding level", "[stabilization]") {
  auto model = emitted_model("models/sled_dependent.yaml", maggi::HeaderOptions{"auto"});
  REQUIRE(model->formulation_kind == "null_space");
  REQUIRE(model->n_holonomic == 0);
  Scene sc;
  const Problem pb = bound_scene("models/scenes/sled_turning.yaml", model, &sc);
  RunSettings rs = RunSettings::from(sc);
  const Outcome free = run(pb, rs);
  rs.stabilization = Stabilization::projection;
  const Outcome proj = run(pb, rs);
  INFO("velocity residual " << proj.residual.velocity << " vs " << free.residual.velocity << " free; energy drift "
                            << proj.energy_drift << " vs " << free.energy_drift);
  // measured 1.1e-16 vs 6.7e-11, energy drift 9.4e-14 vs 1.3e-10 relative
  CHECK(proj.residual.velocity < 1e-14);
  CHECK(free.residual.velocity > 1e3 * proj.residual.velocity);
  CHECK(proj.energy_drift < 1e-12);
  CHECK(proj.stats.projection_iterations == 0);  // no holonomic rows: no Gauss-Newton
  CHECK(proj.stats.rhs_evals == free.stats.rhs_evals);  // the projection evaluates no rhs
}
