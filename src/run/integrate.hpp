// Integrate a bound Problem with one of the Boost.Odeint methods, in double or long double,
// sampling the state on the problem's output grid. The trajectory is sized once; stepping
// allocates nothing beyond the steppers' own one-time resize.
#pragma once
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "run/scene.hpp"

namespace maggi::run {

struct RunSettings {
  Method method = Method::dopri5;
  double rtol = 1e-8, atol = 1e-11;
  double step = 0;             // > 0: fixed steps of at most this size (any method)
  long max_steps = 20'000'000;
  // > 0: no error-controlled step (dopri5, rkf78, bulirsch_stoer, rosenbrock4 through Odeint's
  // max_dt; cvode_* through CVodeSetMaxStep) is longer. 0 (the default): no limit, except rkf78's
  // free steps, limited to the largest output spacing (max_step_for): Fehlberg's error estimate
  // 41/840 (k1 + k11 - k12 - k13) h vanishes on quadratures, so on a motion that nearly is one it
  // accepts steps of hundreds of time units (sled_long: 17 steps over 10^4 at rtol 1e-3) whose
  // error it cannot see; stepping onto each output time (simulate) had the same bound.
  double max_step = 0;
  bool dense = true;           // dopri5/rosenbrock4: dense output (else step onto each output time)
  // the steps do not see the output grid: rkf78 steps freely, fixed steps of rs.step divide
  // t_end - t0 (not each output interval), and the outputs come from Hermite interpolation of the
  // method's order through the accepted steps (detail/hermite.hpp); dense-output methods use
  // theirs (as with dense). rosenbrock4 at fixed steps keeps the steps cut at the outputs.
  bool free_steps = false;
  std::function<void(double t)> progress;  // called at each output time; may be empty
  // drift control (src/run/stabilization.hpp): Baumgarte terms in the rhs, or a projection onto
  // the constraint manifold after each accepted step; alpha > 0 overrides the gain rule
  Stabilization stabilization = Stabilization::none;
  double baumgarte_alpha = 0;

  static RunSettings from(const IntegratorSpec& s) {
    RunSettings r;
    r.method = s.method, r.rtol = s.rtol, r.atol = s.atol, r.step = s.step, r.max_steps = s.max_steps;
    r.max_step = s.max_step;
    return r;
  }
  // the scene's integrator and stabilization
  static RunSettings from(const Scene& sc) {
    RunSettings r = from(sc.integrator);
    r.stabilization = sc.stabilization.method, r.baumgarte_alpha = sc.stabilization.alpha;
    return r;
  }
};

// The longest step of an error-controlled run on the output grid `times` (0: no limit): rs.max_step,
// else for rkf78's free steps the largest output spacing (see RunSettings::max_step).
double max_step_for(const RunSettings& rs, const std::vector<double>& times);

// How a run steps, for the CSV header and the summary ("dopri5, rtol 1e-08, atol 1e-11 (dense output)").
std::string describe(const RunSettings& rs);

struct RunStats {
  long steps = 0;           // accepted steps
  long rejected = -1;       // rejected steps (-1: not visible, e.g. inside dense output)
  long rhs_evals = 0;
  long jacobian_evals = 0;
  double wall_s = 0;
  double baumgarte_alpha = 0;     // the gain used (baumgarte runs)
  long projections = 0;           // accepted steps (and dense outputs) whose state a projection moved
  long projection_iterations = 0; // Gauss-Newton iterations on f among them
};

// States on the output grid: row k holds x(t[k]) (n_state values).
template <class S> struct Trajectory {
  int n_state = 0;
  std::vector<S> t;
  std::vector<S> x;  // (t.size() x n_state), row-major
  const S* row(std::size_t k) const { return x.data() + k * std::size_t(n_state); }
  S* row(std::size_t k) { return x.data() + k * std::size_t(n_state); }
};

class IntegrationError : public std::runtime_error {
 public:
  IntegrationError(const std::string& what, double t) : std::runtime_error(what), t_(t) {}
  double time() const { return t_; }

 private:
  double t_;
};

// Throws IntegrationError (step limit, step-size underflow, non-finite state).
template <class S>
RunStats integrate(const Problem& problem, const RunSettings& settings, Trajectory<S>& out);

extern template RunStats integrate<double>(const Problem&, const RunSettings&, Trajectory<double>&);
extern template RunStats integrate<long double>(const Problem&, const RunSettings&,
                                                Trajectory<long double>&);

}  // namespace maggi::run
