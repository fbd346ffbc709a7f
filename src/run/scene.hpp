// A scene: which model to run, with which parameters, inputs, initial state, time span, outputs
// and integrator. load_scene reads and checks the YAML on its own; bind_scene checks it against
// the compiled model (names, missing values, consistency of initial velocities) -> Problem.
#pragma once
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "diag/diagnostics.hpp"
#include "parse/scene_request.hpp"
#include "run/compiled_model.hpp"
#include "run/time_function.hpp"

namespace maggi::run {

enum class Method { rk4, dopri5, rkf78, bulirsch_stoer, rosenbrock4, cvode_adams, cvode_bdf };
inline constexpr Method kAllMethods[] = {Method::rk4,         Method::dopri5,      Method::rkf78,
                                         Method::bulirsch_stoer, Method::rosenbrock4, Method::cvode_adams,
                                         Method::cvode_bdf};
inline constexpr bool is_cvode(Method m) { return m == Method::cvode_adams || m == Method::cvode_bdf; }
const char* name_of(Method m);
std::optional<Method> method_from_name(const std::string& name);
int order_of(Method m);           // order of the propagated solution; 0: variable (bulirsch_stoer, cvode_*)

struct IntegratorSpec {
  Method method = Method::dopri5;
  double rtol = 1e-8;
  double atol = 1e-11;
  double step = 0;  // > 0: fixed step (rounded down to divide the output interval); rk4 needs it
  long max_steps = 20'000'000;
  double max_step = 0;  // > 0: the longest step an error-controlled method takes (RunSettings)
};

// A scene's `outputs:`, read with its `effects:` and `fixed:` by maggi::read_scene_request (the
// generator specializes the header to them); without the key: the state only.
using Outputs = maggi::OutputSelection;

struct NamedValue {
  std::string name;
  double value = 0;
  SourceLoc at;
};

struct InputSpec {
  std::string name;
  TimeFunction f;
  SourceLoc at;
};

struct WorkPrecisionSpec {
  std::vector<Method> methods{std::begin(kAllMethods), std::end(kAllMethods)};
  std::vector<double> rtols;        // adaptive sweep; default 1e-3 .. 1e-13
  double atol_ratio = 1e-3;         // atol = atol_ratio * rtol (as the SciPy baseline)
  std::vector<int> steps_per_output;  // fixed-step sweep; empty: steps of 16 .. 1/512 output intervals
  int repeats = 5;
  IntegratorSpec reference{Method::rkf78, 1e-17, 1e-17, 0, 200'000'000};  // run in long double
};

// Drift control (issue 6): what is done about constraint residuals growing under integration.
enum class Stabilization { none, baumgarte, projection };
struct StabilizationSpec {
  Stabilization method = Stabilization::none;
  double alpha = 0;  // baumgarte: the gain (1/time); 0 = the documented rule from the step size
  SourceLoc at;
};

// The `operating_point:` section `maggi-gen linearize` reads (src/run/linearize.hpp): state values
// (guesses for what is solved), inputs, and what is solved for.
struct OperatingPointSpec {
  SourceLoc at;
  std::vector<NamedValue> coordinates, speeds, velocities, inputs;  // velocities: "q'" -> value
  std::vector<NamedValue> solve;   // coordinates the holonomic rows fix (Newton); value unused
  std::vector<NamedValue> free;    // state values the steady-motion solver completes; value unused
  std::vector<NamedValue> cyclic;  // optional: the cyclic coordinates to drop (else detected)
  bool cyclic_given = false;
  struct Condition {
    std::string text;  // an expression in states, rates q', parameters, inputs: held at 0
    SourceLoc at;
  };
  std::vector<Condition> conditions;
  double tolerance = 1e-9;  // steady: |d/dt| of the reduced states <= tolerance * scale
  SourceLoc tolerance_at;
};

// What a scene is loaded for: `simulate`/`work-precision` need a time span and every initial
// value; `linearize` needs neither (its operating_point: gives the state, missing values are 0).
enum class ScenePurpose { simulate, linearize };

struct Scene {
  std::string path;
  ScenePurpose purpose = ScenePurpose::simulate;
  std::optional<OperatingPointSpec> operating_point;
  std::string model_path;  // resolved relative to the scene file
  SourceLoc at, model_at, initial_at, velocities_at, integrator_at, analytic_at;
  SourceLoc t_end_at, output_interval_at;  // the values' places (0:0 when absent)
  std::vector<NamedValue> parameters, initial, velocities;  // velocities: "q'" -> value
  std::vector<NamedValue> own_speeds;  // (bind_scene) initial: values of model speeds this formulation lacks
  std::vector<InputSpec> inputs;
  double t_start = 0, t_end = 0, output_interval = 0;
  Outputs outputs{true, false, false, false};
  maggi::SceneRequest request;  // effects, fixed parameters, outputs: what the header is specialized to
  IntegratorSpec integrator;
  std::string analytic;  // "" or "free_sled"
  // "auto" (default): the model's formulation unless it has a singular set in the configuration,
  // then the null space; "maggi" or "null_space" force one (the header says which it is).
  std::string formulation = "auto";
  SourceLoc formulation_at;
  StabilizationSpec stabilization;
  WorkPrecisionSpec work_precision;
};

std::optional<Scene> load_scene(const std::string& path, Diagnostics& diags,
                                ScenePurpose purpose = ScenePurpose::simulate);

// A scene checked against its model: everything the integrators need, in the model's order.
struct Problem {
  std::shared_ptr<const CompiledModel> model;
  std::vector<double> p;        // n_parameters
  std::vector<double> u;        // n_inputs at t_start (constants stay)
  std::vector<std::pair<int, TimeFunction>> time_inputs;  // input index -> u(t)
  std::vector<double> x0;       // n_state
  std::vector<double> times;    // output grid t_start, t_start + dt, ..., t_end
  bool autonomous = true;       // xdot does not depend on t (then the Jacobian's df/dt = 0)

  template <class S> void update_inputs(S t, S* u_out) const {
    for (const auto& [i, f] : time_inputs) u_out[i] = f(t);
  }
  double t0() const { return times.front(); }
  double t_end() const { return times.back(); }
};

// Constant inputs and xdot unchanged when only t moves (bitwise, at x0): bind_scene's test, for
// callers that change a bound problem's p, u or x0 (sweep).
bool is_autonomous(const Problem& pb);

// The model's own speeds as linear functions of the coordinate rates (its quasi-velocity rows,
// Eq. 19), w_b = sum_i c_bi(q,t) q'_i + c_b0(q,t), so that initial: may give them in a formulation
// whose state does not hold them (the null space); the open session forms them from the model file.
struct SpeedRows {
  std::vector<std::string> names;
  // c: names.size() rows of n_coordinates + 1 values (c_b1..c_bn, c_b0), at (t, q, p in the compiled
  // model's parameter order)
  std::function<void(double t, const double* q, const double* p, double* c)> rows;
};

// `specialization`: what the header was specialized to (maggi::specialization_for); values the
// scene gives for parameters or inputs it dropped with a disabled effect are skipped with a
// warning. Outputs the compiled model has no kernel for are errors.
std::optional<Problem> bind_scene(const Scene& scene, std::shared_ptr<const CompiledModel> model,
                                  Diagnostics& diags, const maggi::Specialization* specialization = nullptr,
                                  const SpeedRows* speed_rows = nullptr);

}  // namespace maggi::run
