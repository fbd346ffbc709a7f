// Issue #6's hard-case scenes (models/scenes/): stiffness beyond an explicit method's stability
// limit (stiff.yaml) and conservative runs over 10^4 time units (sled_long.yaml,
// rolling_disk_long.yaml). Each asserts an explicit bound; the figures measured are in the
// scenes' comments and README.md's "Hard cases".
#include <catch2/catch.hpp>

#include <cmath>

#include "run/integrate.hpp"
#include "run/report.hpp"
#include "run/work_precision.hpp"
#include "support.hpp"

using namespace maggi::run;
using namespace maggi::run::test;

namespace {

[[maybe_unused]] RunSettings fixed(Method m, double h) {
  RunSettings rs;
  rs.method = m;
  rs.step = h;
  return rs;
}

// max_k |E_k - E_0| / |E_0| along a trajectory
double relative_drift(const std::vector<double>& E) {
  double d = 0;
  for (double e : E) d = std::max(d, std::abs(e - E.front()));
  return d / std::abs(E.front());
}

// max over the grid and the states of |x - x_ref|, from output row `from` on
double max_error_from(const Trajectory<double>& tr, const Reference& ref, std::size_t from) {
  double e = 0;
  for (std::size_t r = from; r < tr.t.size(); ++r)
    for (int i = 0; i < tr.n_state; ++i)
      e = std::max(e, double(std::abs(tr.row(r)[i] - ref.x[r * std::size_t(tr.n_state) + std::size_t(i)])));
  return e;
}

}  // namespace

TEST_CASE("sled_long: the free sleigh spirals for 10^4 time units with energy drift below 1e-8", "[hard_cases]") {
  Scene sc;
  const Problem pb = bound_scene("models/scenes/sled_long.yaml", emitted_model("models/sled.yaml"), &sc);
  REQUIRE(pb.t_end() == 1e4);
  const RunSettings rs = RunSettings::from(sc.integrator);
  REQUIRE(rs.rtol == 1e-12);
  Trajectory<double> tr;
  const RunStats st = integrate(pb, rs, tr);
  const double drift = relative_drift(energies(pb, tr));
  std::string why;
  const Reference ref = make_reference(sc, pb, &why);
  INFO(why);
  REQUIRE(ref.kind.rfind("analytic free_sled", 0) == 0);
  const double path = max_error_from(tr, ref, 0);
  const double turns = tr.row(tr.t.size() - 1)[pb.model->index_of_state("phi")] / (2 * M_PI);
  INFO(name_of(rs.method) << ": " << st.steps << " steps, " << st.rhs_evals << " rhs, relative energy drift "
                          << drift << ", max |x - closed form| " << path << ", " << turns << " turns");
  // The bound.
  CHECK(drift < 1e-8);
  // The scene is not a straight run: still turning (w(t_end) ~ 0.13) after over 1000 turns.
  CHECK(turns > 1000);
  CHECK(tr.row(tr.t.size() - 1)[pb.model->index_of_state("w")] > 0.05);
  // The path stays on the closed form's (measured 1.1-2.7e-9 with dopri5 at rtol 1e-12: the phase
  // error grows over 10^4 units); 1e-8 on a spiral of radius up to 10.
  CHECK(path < 1e-8);
  WARN("sled_long (" << name_of(rs.method) << "): " << st.steps << " steps, " << st.rhs_evals
                     << " rhs, relative energy drift " << drift << ", max |x - closed form| " << path << ", "
                     << st.wall_s * 1e3 << " ms");
}

TEST_CASE("stiff: rosenbrock4 is stable at fixed steps far beyond rk4's stability limit", "[hard_cases]") {
  // models/scenes/stiff.yaml: the heading's fast rate is c/I = 1e5 (stiffness ratio 1e6). On the
  // negative real axis RK4 is stable for h |lambda| <= 2.785, so its fixed step must stay below
  // h* = 2.785 I/c = 2.79e-5; above it the fast mode (excited by the initial state, and by rounding
  // at every step) grows by |R(h lambda)| > 1 per step and overflows to a non-finite state, an
  // IntegrationError. rosenbrock4's stability function tends to 0 as h lambda -> -inf.
  Scene sc;
  auto model = emitted_model("models/sled_spring.yaml");
  Problem pb = bound_scene("models/scenes/stiff.yaml", model, &sc);
  const auto par = [&](const char* n) { return pb.p[std::size_t(model->index_of_parameter(n))]; };
  const double h_star = 2.785 * par("I") / par("c");
  const auto max_error = [&](const Problem& problem, const RunSettings& rs, RunStats* stats = nullptr) {
    std::string why;
    const Reference ref = make_reference(sc, problem, &why);  // long-double rosenbrock4 at rtol 1e-16
    INFO(why);
    REQUIRE(!ref.kind.empty());
    Trajectory<double> tr;
    const RunStats st = integrate(problem, rs, tr);
    if (stats) *stats = st;
    return max_error_from(tr, ref, 0);
  };
  Trajectory<double> tr;

  SECTION("from the scene's state: the fast transient is not resolved, but nothing blows up") {
    // w(0) = 2 is far off the slow manifold w ~ (M - k phi)/c; the transient lasts ~1e-5 s. A
    // step that jumps over it gets the transient's effect on v (v' = s w^2 + ...) wrong by O(h)
    // in the first step, an offset x and y carry along: measured max error over the grid 1.6e-3
    // for rk4 at 0.95 h*, 1.1e-2 for rosenbrock4 at h = 1e-3 and 0.13 at 1e-2 (|x| ~ 12).
    CHECK_THROWS_AS(integrate(pb, fixed(Method::rk4, 1.05 * h_star), tr), IntegrationError);
    CHECK_THROWS_AS(integrate(pb, fixed(Method::dopri5, 1e-3), tr), IntegrationError);
    const double ros = max_error(pb, fixed(Method::rosenbrock4, 1e-3));
    INFO("rosenbrock4 at h = 1e-3 = " << 1e-3 / h_star << " h*: max error " << ros);
    CHECK(std::isfinite(ros));
    CHECK(ros < 2e-2);  // bounded and O(h): the first step's transient error, no instability
  }
  SECTION("from the slow manifold: rosenbrock4 at 360 h* matches the reference to 1e-10") {
    // w(0) on the slow manifold (M - k phi)/(c + m s v) to first order: the fast mode is only
    // excited at O(I/c) and by rounding; what is left is smooth, slow motion.
    const double phi0 = pb.x0[2], v0 = pb.x0[3];
    pb.x0[4] = (pb.u[std::size_t(model->index_of_input("M"))] - par("k") * phi0) / (par("c") + par("m") * par("s") * v0);
    CHECK_THROWS_AS(integrate(pb, fixed(Method::rk4, 1.05 * h_star), tr), IntegrationError);
    CHECK_THROWS_AS(integrate(pb, fixed(Method::dopri5, 1e-3), tr), IntegrationError);
    RunStats st;
    const double rk4 = max_error(pb, fixed(Method::rk4, 0.95 * h_star), &st);
    const long rk4_steps = st.steps;
    const double ros = max_error(pb, fixed(Method::rosenbrock4, 1e-2), &st);
    WARN("stiff from the slow manifold: h* = " << h_star << "; rk4 at 0.95 h* (" << rk4_steps
                                               << " steps): max error " << rk4 << "; rosenbrock4 at h = 1e-2 ("
                                               << st.steps << " steps): " << ros);
    // Measured: rk4 3.8e-13 in 3.8e5 steps, rosenbrock4 4e-14 in 1000 steps. 1e-10 leaves
    // room for rounding that accumulates differently on another machine, and is far below the
    // 1e-2 of an unresolved transient above.
    CHECK(rk4 < 1e-10);
    CHECK(ros < 1e-10);
    CHECK(st.steps == 1000);
  }
}

TEST_CASE("rolling_disk_long: the disk wobbles nearly upright for 10^4 time units, T + V drifts below 1e-8",
          "[hard_cases]") {
  Scene sc;
  auto model = emitted_model("models/rolling_disk.yaml");
  const Problem pb = bound_scene("models/scenes/rolling_disk_long.yaml", model, &sc);
  REQUIRE(pb.t_end() == 1e4);
  const RunSettings rs = RunSettings::from(sc.integrator);
  REQUIRE(rs.rtol == 1e-12);
  Trajectory<double> tr;
  const RunStats st = integrate(pb, rs, tr);
  // E = T + V: T from the header's kernel, V = m g r cos(theta) (the centre's height r cos(theta),
  // models/rolling_disk.yaml) from the state, independently of the header's potential_energy.
  const auto par = [&](const char* n) { return pb.p[std::size_t(model->index_of_parameter(n))]; };
  const int theta = model->index_of_state("theta"), psi = model->index_of_state("psi");
  std::vector<double> E(tr.t.size());
  double lean_min = 1, lean_max = -1;
  for (std::size_t r = 0; r < E.size(); ++r) {
    const double th = tr.row(r)[theta];
    E[r] = model->f64.kinetic_energy(tr.t[r], tr.row(r), pb.p.data(), pb.u.data()) +
           par("m") * par("g") * par("r") * std::cos(th);
    lean_min = std::min(lean_min, th), lean_max = std::max(lean_max, th);
  }
  const double drift = relative_drift(E);
  // the runtime's energy (CSV column `energy`, the header's T + potential_energy) is the same E
  const std::vector<double> reported = energies(pb, tr);
  double mismatch = 0;
  for (std::size_t r = 0; r < E.size(); ++r) mismatch = std::max(mismatch, std::abs(reported[r] - E[r]));
  CHECK(mismatch < 1e-12 * std::abs(E.front()));  // two evaluations of ~20 terms of size ~5
  const double turns = std::abs(tr.row(tr.t.size() - 1)[psi]) / (2 * M_PI);
  WARN("rolling_disk_long (" << name_of(rs.method) << "): " << st.steps << " steps, " << st.rhs_evals
                             << " rhs, relative drift of T + V " << drift << ", lean in [" << lean_min << ", "
                             << lean_max << "], " << turns << " turns of the heading, " << st.wall_s * 1e3 << " ms");
  CHECK(drift < 1e-8);  // the bound (measured 4.7e-13)
  // The regime is the one the scene describes: a regular wobble of +-0.0075 rad about the steady
  // lean 0.05 (nutation), no fall and no growth (measured [0.0425, 0.0575]), while the heading
  // precesses (measured ~209 turns).
  CHECK(lean_min > 0.04);
  CHECK(lean_max < 0.06);
  CHECK(turns > 100);
}

TEST_CASE("sled_long: rkf78's free steps stop at the output spacing and meet 100 x the tolerance",
          "[hard_cases]") {
  // Fehlberg's error estimate 41/840 (k1 + k11 - k12 - k13) h vanishes on quadratures, and the
  // heading and position of this motion nearly are (v, w almost constant): with unlimited free
  // steps rkf78 took steps of hundreds of time units and missed the closed form by 2e2 .. 6e3 at
  // every tolerance (work-precision, before RunSettings::max_step). With the default limit (the
  // output spacing, 1 here) the limit, not the tolerance, sets the step: work-precision's rows
  // (atol = 1e-3 rtol) have 9.7e-6 at every rtol from 1e-3 to 1e-10 (src/run/README.md), and here
  // (rtol = atol = tol) 2.7e-6 at 1e-5 and 2.6e-5 at 1e-6 (measured). So the bound, 100 x the
  // tolerance, is checked at 1e-5 and 1e-6; at 1e-8 it does not hold: the limit, not the blind
  // estimate, sets the error.
  Scene sc;
  const Problem pb = bound_scene("models/scenes/sled_long.yaml", emitted_model("models/sled.yaml"), &sc);
  std::string why;
  const Reference ref = make_reference(sc, pb, &why);
  INFO(why);
  REQUIRE(ref.kind.rfind("analytic free_sled", 0) == 0);
  for (const double tol : {1e-5, 1e-6}) {
    RunSettings rs;
    rs.method = Method::rkf78;
    rs.rtol = rs.atol = tol;
    rs.free_steps = true;  // as work-precision runs every method
    REQUIRE(max_step_for(rs, pb.times) == 1.0);
    Trajectory<double> tr;
    const RunStats st = integrate(pb, rs, tr);
    const double err = max_error_from(tr, ref, 0);
    INFO("rkf78 free steps, tol " << tol << ": " << st.steps << " steps, max |x - closed form| " << err);
    CHECK(st.steps >= 10000);  // no step longer than 1 over 10^4 units
    CHECK(err < 100 * tol);
    WARN("sled_long rkf78 free steps, tol " << tol << ": " << st.steps << " steps, " << st.rhs_evals
                                            << " rhs, max |x - closed form| " << err);
  }
  // the scene key overrides the default (a shorter limit: more steps)
  RunSettings rs;
  rs.method = Method::rkf78;
  rs.rtol = rs.atol = 1e-8;
  rs.free_steps = true;
  rs.max_step = 0.5;
  Trajectory<double> tr;
  CHECK(integrate(pb, rs, tr).steps >= 20000);
}
