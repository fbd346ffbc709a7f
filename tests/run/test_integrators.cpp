#include <catch2/catch.hpp>

#include "support/allocation_counter.hpp"

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>

#include "run/detail/hermite.hpp"
#include "run/free_sled.hpp"
#include "run/integrate.hpp"
#include "run/work_precision.hpp"
#include "support.hpp"

using namespace maggi::run;
using namespace maggi::run::test;

namespace {

std::shared_ptr<const CompiledModel> sled() { return emitted_model("models/sled.yaml"); }

// The free sled with outputs every `interval` and its closed form on that grid.
struct FreeSledCase {
  Problem pb;
  Reference ref;
  Scene sc;
};
FreeSledCase free_sled_case(double interval) {
  FreeSledCase c;
  c.pb = bound_scene("models/scenes/sled_free.yaml", sled(), &c.sc);
  c.pb.times.clear();
  for (int k = 0; k * interval <= 20 + 1e-12; ++k) c.pb.times.push_back(k * interval);
  std::string why;
  c.ref = make_reference(c.sc, c.pb, &why);
  INFO(why);
  REQUIRE(!c.ref.kind.empty());
  return c;
}

double max_error(const FreeSledCase& c, const RunSettings& rs, RunStats* stats = nullptr) {
  Trajectory<double> tr;
  const RunStats st = integrate(c.pb, rs, tr);
  if (stats) *stats = st;
  return compare(c.pb, tr, c.ref).max_error;
}

RunSettings fixed(Method m, double h) {
  RunSettings rs;
  rs.method = m;
  rs.step = h;
  return rs;
}

RunSettings adaptive(Method m, double rtol, double atol) {
  RunSettings rs;
  rs.method = m;
  rs.rtol = rtol;
  rs.atol = atol;
  return rs;
}

}  // namespace

TEST_CASE("each method converges at its order on the free sled (fixed steps)", "[integrators]") {
  // Halving h divides the error (max over the grid, all states) by 2^p. The steps are in the
  // asymptotic range and well above round-off (errors 1e-6 .. 1e-11); the observed order must be
  // within 0.35 of p (measured: rk4 3.98, dopri5 5.11, rkf78 8.1, rosenbrock4 3.93; dopri5 only
  // settles to 5 below h = 0.05, where its error is already 1e-9).
  struct Case {
    Method m;
    int p;
    double interval, h;
  };
  const Case cases[] = {{Method::rk4, 4, 0.1, 0.05},
                        {Method::dopri5, 5, 0.1, 0.025},
                        {Method::rkf78, 8, 0.5, 0.5},
                        {Method::rosenbrock4, 4, 0.1, 0.05}};
  for (const auto& c : cases) {
    const FreeSledCase fs = free_sled_case(c.interval);
    const double e1 = max_error(fs, fixed(c.m, c.h)), e2 = max_error(fs, fixed(c.m, c.h / 2));
    const double order = std::log2(e1 / e2);
    INFO(name_of(c.m) << ": error " << e1 << " at h = " << c.h << ", " << e2 << " at h/2; order " << order);
    CHECK(std::abs(order - c.p) < 0.35);
  }
}

TEST_CASE("adaptive methods: the error follows the tolerance", "[integrators]") {
  // Tolerance proportionality: rtol down 100x -> error down 100x, within a factor 4 either way
  // (measured: dopri5 161, rkf78 48, rosenbrock4 82). Outputs every 1.0, so that the output
  // grid does not cap rkf78's steps (it steps onto every output time). bulirsch_stoer changes
  // its order with the tolerance: only a decrease by more than 10x is required (measured 1700).
  const FreeSledCase fs = free_sled_case(1.0);
  for (Method m : {Method::dopri5, Method::rkf78, Method::bulirsch_stoer, Method::rosenbrock4}) {
    const double e1 = max_error(fs, adaptive(m, 1e-7, 1e-10)), e2 = max_error(fs, adaptive(m, 1e-9, 1e-12));
    INFO(name_of(m) << ": error " << e1 << " at rtol 1e-7, " << e2 << " at 1e-9");
    CHECK(e1 / e2 > (m == Method::bulirsch_stoer ? 10 : 25));
    if (m != Method::bulirsch_stoer) CHECK(e1 / e2 < 400);
  }
}

TEST_CASE("closed form matched to 1e-10 at tight tolerance", "[integrators]") {
  const FreeSledCase fs = free_sled_case(0.1);
  // rtol 1e-12: every method's max error over the 201 outputs (all five states) is below 1e-10
  for (Method m : {Method::dopri5, Method::rkf78, Method::bulirsch_stoer, Method::rosenbrock4}) {
    const double e = max_error(fs, adaptive(m, 1e-12, 1e-15));
    INFO(name_of(m) << ": max error " << e);
    CHECK(e < 1e-10);
  }
  // CVODE's multistep error test lets more global error through per unit of rtol (measured at
  // rtol 1e-12: cvode_adams 2.1e-10, cvode_bdf 2.5e-10), so one decade tighter for them
  // (measured at 1e-13: 8.5e-12 and 4.9e-11)
  for (Method m : {Method::cvode_adams, Method::cvode_bdf}) {
    const double e = max_error(fs, adaptive(m, 1e-13, 1e-16));
    INFO(name_of(m) << ": max error " << e);
    CHECK(e < 1e-10);
  }
  CHECK(max_error(fs, fixed(Method::rk4, 0.1 / 64)) < 1e-10);

  // The long-double reference run (used for scenes without a closed form) matches the closed
  // form to 1e-13 (observed ~1e-15: long double rounding at |x| ~ 20).
  Scene sc = fs.sc;
  sc.analytic.clear();
  std::string why;
  const Reference run = make_reference(sc, fs.pb, &why);
  REQUIRE(run.x.size() == fs.ref.x.size());
  double worst = 0;
  for (std::size_t i = 0; i < run.x.size(); ++i) worst = std::max(worst, double(std::abs(run.x[i] - fs.ref.x[i])));
  INFO("long double rkf78 reference vs closed form: " << worst);
  CHECK(worst < 1e-13);
}

// The emitted header's symbolic jacobian of the stiff sled; should the pipeline fall back to
// difference quotients for this model, the hand-written header of the same model stands in.
static auto stiff_model_with_analytic_jacobian() {
  auto model = emitted_model("models/sled_spring.yaml");
  if (!model->analytic_jacobian) {
    WARN("the emitted sled_spring jacobian is " << model->jacobian_kind
                                                  << ": using tests/run/fixtures/sled_spring_hand.hpp");
    model = fixture_model("sled_spring_hand.hpp");
  }
  return model;
}

TEST_CASE("rosenbrock4 with the analytic Jacobian takes far fewer steps on the stiff scene",
          "[integrators]") {
  auto model = stiff_model_with_analytic_jacobian();
  REQUIRE(model->analytic_jacobian);
  Problem pb = bound_scene("models/scenes/stiff.yaml", model);
  Trajectory<double> ros, dop;
  const RunStats r = integrate(pb, adaptive(Method::rosenbrock4, 1e-6, 1e-9), ros);
  const RunStats d = integrate(pb, adaptive(Method::dopri5, 1e-6, 1e-9), dop);
  INFO("rosenbrock4: " << r.steps << " steps, dopri5: " << d.steps << " steps");
  // stability bounds dopri5's step by ~3.3/1e5 over t = 0..10 (~3e5 steps); rosenbrock4 needs
  // ~1e2: a ratio above 100 is the least we accept (measured ~3000)
  CHECK(d.steps > 100 * r.steps);
  // and both solve the same problem: final states agree to 1e-4
  for (int i = 0; i < 5; ++i) CHECK(std::abs(ros.row(ros.t.size() - 1)[i] - dop.row(dop.t.size() - 1)[i]) < 1e-4);
}

TEST_CASE("cvode_bdf with the analytic Jacobian takes far fewer steps on the stiff scene",
          "[integrators]") {
  auto model = stiff_model_with_analytic_jacobian();
  REQUIRE(model->analytic_jacobian);
  Problem pb = bound_scene("models/scenes/stiff.yaml", model);
  Trajectory<double> bdf, dop;
  const RunStats b = integrate(pb, adaptive(Method::cvode_bdf, 1e-6, 1e-9), bdf);
  const RunStats d = integrate(pb, adaptive(Method::dopri5, 1e-6, 1e-9), dop);
  INFO("cvode_bdf: " << b.steps << " steps, " << b.rhs_evals << " rhs, " << b.jacobian_evals
                     << " jacobians; dopri5: " << d.steps << " steps");
  CHECK(b.jacobian_evals > 0);  // the Newton iteration used the emitted jacobian
  // dopri5 is held to ~3e5 steps by stability; BDF's step follows the slow dynamics
  CHECK(d.steps > 100 * b.steps);
  for (int i = 0; i < 5; ++i) CHECK(std::abs(bdf.row(bdf.t.size() - 1)[i] - dop.row(dop.t.size() - 1)[i]) < 1e-4);
}

TEST_CASE("cvode methods report what they cannot do", "[integrators]") {
  const FreeSledCase fs = free_sled_case(0.1);
  Trajectory<long double> ld;
  CHECK_THROWS_WITH(integrate(fs.pb, adaptive(Method::cvode_adams, 1e-8, 1e-11), ld), Catch::Contains("double only"));
  Trajectory<double> tr;
  CHECK_THROWS_WITH(integrate(fs.pb, fixed(Method::cvode_bdf, 0.01), tr), Catch::Contains("no fixed-step mode"));
  RunSettings capped = adaptive(Method::cvode_adams, 1e-12, 1e-15);
  capped.max_steps = 50;
  CHECK_THROWS_WITH(integrate(fs.pb, capped, tr), Catch::Contains("step limit (50) reached"));
}

TEST_CASE("explicit steps beyond the stability limit are reported, not returned", "[integrators]") {
  Problem pb = bound_scene("models/scenes/stiff.yaml", emitted_model("models/sled_spring.yaml"));
  Trajectory<double> tr;
  CHECK_THROWS_AS(integrate(pb, fixed(Method::rk4, 1e-3), tr), IntegrationError);
  RunSettings capped = adaptive(Method::dopri5, 1e-6, 1e-9);
  capped.max_steps = 1000;
  CHECK_THROWS_WITH(integrate(pb, capped, tr), Catch::Contains("step limit (1000) reached"));
}


// Heap allocations are counted by tests/support/allocation_counter.cpp (no allocation per step).

TEST_CASE("integration allocates nothing per step", "[integrators]") {
  // Setup (workspace, steppers' one-time resize, the trajectory) allocates a fixed amount; the
  // count must not change when the same grid takes 10-100x more steps. One known exception lives
  // inside Odeint/uBLAS, not in our loop: rosenbrock4's `m_jac += identity / (gamma dt)` makes one
  // uBLAS temporary per step attempt (bounded here by 2 per extra step). bulirsch_stoer is left
  // out: Odeint's extrapolation allocates as it changes order (2-3 per step measured).
  const FreeSledCase fs = free_sled_case(0.1);
  const auto allocations = [&](const RunSettings& rs, long* steps) {
    Trajectory<double> tr;
    const long before = maggi::test::allocation_count();
    *steps = integrate(fs.pb, rs, tr).steps;
    return maggi::test::allocation_count() - before;
  };
  const std::pair<RunSettings, RunSettings> pairs[] = {
      {fixed(Method::rk4, 0.1), fixed(Method::rk4, 0.001)},
      {adaptive(Method::dopri5, 1e-4, 1e-7), adaptive(Method::dopri5, 1e-11, 1e-14)},
      {adaptive(Method::rkf78, 1e-4, 1e-7), adaptive(Method::rkf78, 1e-13, 1e-16)},
      {adaptive(Method::rosenbrock4, 1e-4, 1e-7), adaptive(Method::rosenbrock4, 1e-11, 1e-14)}};
  for (const auto& [coarse, fine] : pairs) {
    long s1 = 0, s2 = 0;
    const long a1 = allocations(coarse, &s1), a2 = allocations(fine, &s2);
    INFO(name_of(coarse.method) << ": " << a1 << " allocations in " << s1 << " steps, " << a2 << " in " << s2);
    CHECK(s2 > s1);
    if (coarse.method == Method::rosenbrock4)
      CHECK(a2 - a1 <= 2 * (s2 - s1));
    else
      CHECK(a2 == a1);
  }
}

TEST_CASE("Hermite output: the interpolation error follows Hermite's remainder", "[integrators]") {
  // x = (sin t, e^(t/2)) on equal steps h from t = 1: at the middle of the window's central
  // interval the error is at most interpolation_bound(m, h) * max |x^(2m)| (max |x^(2m)| <=
  // e^(t/2) <= e on [1, 2]; the factor 1.01 is rounding), and halving h divides it by 2^(2m) (order within 0.3).
  using maggi::run::detail::HermiteWindow;
  for (int m : {2, 3, 4}) {
    double err[2] = {0, 0};
    for (int level = 0; level < 2; ++level) {
      const double h = 0.2 / (1 << level);
      HermiteWindow<double> win(m, 2);
      for (int j = 0; j < m; ++j) {
        const double t = 1 + j * h, x[2] = {std::sin(t), std::exp(t / 2)}, f[2] = {std::cos(t), std::exp(t / 2) / 2};
        win.add(t, x, f);
      }
      const double t = 1 + ((m - 1) / 2 + 0.5) * h;
      double y[2];
      win.evaluate(t, y);
      err[level] = std::max(std::abs(y[0] - std::sin(t)), std::abs(y[1] - std::exp(t / 2)));
      CHECK(err[level] <= 1.01 * maggi::run::detail::interpolation_bound(m, h) * std::exp(1.0));
    }
    INFO("m = " << m << ": " << err[0] << " -> " << err[1]);
    CHECK(std::abs(std::log2(err[0] / err[1]) - 2 * m) < 0.3);
  }
}

TEST_CASE("free steps: cost and error do not depend on the output interval", "[integrators]") {
  // With free_steps the step sequence never sees the output grid, and the state at a time t is
  // the Hermite interpolant of one window of steps whatever else is on the grid: for outputs
  // every 2.0 and every 0.05 the same steps and rhs evaluations (exactly), and at the times both
  // grids hold the same states to 1e-14 (the grids' times differ by rounding, k * 0.05 vs j * 2,
  // times |x'| < 10). Stepping onto each output (free_steps off) makes rkf78's cost grow with the
  // grid and its states differ at the level of its error (> 1e-12 here). rkf78's free steps are
  // limited to the output spacing unless the scene sets max_step: (RunSettings::max_step:
  // Fehlberg's estimate is blind on near-quadratures), so here it has an explicit limit of t_end.
  const FreeSledCase coarse_grid = free_sled_case(2.0), fine_grid = free_sled_case(0.05);
  const int n = coarse_grid.pb.model->n_state;
  const auto difference = [&](const RunSettings& rs, RunStats& coarse, RunStats& fine) {
    Trajectory<double> a, b;
    coarse = integrate(coarse_grid.pb, rs, a);
    fine = integrate(fine_grid.pb, rs, b);
    double d = 0;
    for (std::size_t k = 0; k < a.t.size(); ++k)
      for (int i = 0; i < n; ++i) d = std::max(d, std::abs(a.row(k)[i] - b.row(40 * k)[i]));
    return d;
  };
  for (RunSettings rs : {adaptive(Method::rkf78, 1e-10, 1e-13), fixed(Method::rk4, 0.03), fixed(Method::dopri5, 0.03)}) {
    rs.free_steps = true;
    if (rs.method == Method::rkf78) rs.max_step = 20;
    RunStats coarse, fine;
    const double d = difference(rs, coarse, fine);
    INFO(name_of(rs.method) << ": rhs " << coarse.rhs_evals << " vs " << fine.rhs_evals << ", states differ by " << d);
    CHECK(coarse.rhs_evals == fine.rhs_evals);
    CHECK(coarse.steps == fine.steps);
    CHECK(d <= 1e-14);
  }
  RunStats coarse, fine;
  const double d = difference(adaptive(Method::rkf78, 1e-10, 1e-13), coarse, fine);
  INFO("stepping onto the outputs: rhs " << coarse.rhs_evals << " vs " << fine.rhs_evals << ", states differ by " << d);
  CHECK(fine.rhs_evals > 5 * coarse.rhs_evals);
  CHECK(d > 1e-12);
  // the default limit (the output spacing) makes rkf78's free steps see the grid: every 0.05 needs
  // at least 400 steps over t = 0 .. 20, every 2.0 does not
  RunSettings limited = adaptive(Method::rkf78, 1e-10, 1e-13);
  limited.free_steps = true;
  difference(limited, coarse, fine);
  CHECK(fine.steps >= 400);
  CHECK(coarse.steps < 400);
}

TEST_CASE("work-precision: the reaction error follows the tolerance", "[integrators]") {
  // max |lambda - lambda_ref| over the grid (the emitted reactions at the run's states against
  // the same kernel in long double on the closed form): dopri5 100x tighter gives a reaction error
  // at least 25x smaller (as the state error above), and at rtol 1e-8 it is below 1e-6 (measured:
  // 2.8e-7 at 1e-6, 2.0e-9 at 1e-8, 139x)
  const FreeSledCase fs = free_sled_case(0.1);
  REQUIRE(!fs.ref.reactions.empty());
  Trajectory<double> a, b;
  integrate(fs.pb, adaptive(Method::dopri5, 1e-6, 1e-9), a);
  integrate(fs.pb, adaptive(Method::dopri5, 1e-8, 1e-11), b);
  const double ea = compare(fs.pb, a, fs.ref).reaction_error, eb = compare(fs.pb, b, fs.ref).reaction_error;
  INFO("reaction error " << ea << " at rtol 1e-6, " << eb << " at 1e-8");
  CHECK(ea / eb > 25);
  CHECK(eb < 1e-6);
}
