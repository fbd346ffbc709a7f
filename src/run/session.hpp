// Scene file -> header text (the pipeline, or a given header) -> compiled model -> bound problem,
// shared by the simulate and work-precision commands.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "driver/pipeline.hpp"
#include "emit/tape.hpp"
#include "run/compiled_model.hpp"
#include "run/scene.hpp"

namespace maggi::run {

enum ExitCode { kOk = 0, kBadInput = 1, kUsage = 2, kCompileFailed = 3, kIntegrationFailed = 4 };

// The emitted header for a model file through maggi::emit_header_for; nullopt with the
// pipeline's diagnostics rendered into *diagnostics.
std::optional<std::string> emit_model_header(const std::string& model_path, const maggi::HeaderOptions& options,
                                             std::string* diagnostics);

// emit_model_header, memoized in CACHE_DIR/headers under a hash of (model file text, options,
// this executable's size and mtime): the emitted text need not be byte-identical from run to run
// (term order), and the compile cache is keyed by that text.
std::optional<std::string> memoized_model_header(const std::string& model_path,
                                                 const maggi::HeaderOptions& options,
                                                 const std::string& cache_dir,
                                                 std::string* diagnostics);

// The header and the tape of one derivation (maggi::emit_model_for), memoized as above in
// CACHE_DIR/headers/KEY.hpp and KEY.tape. A
// memo that is not ours (truncated, garbage: no header skeleton, a tape that does not parse) is
// regenerated and *damaged says why.
struct ModelSources {
  std::string header, tape;
};
std::optional<ModelSources> memoized_model(const std::string& model_path, const maggi::HeaderOptions& options,
                                           const std::string& cache_dir, std::string* diagnostics,
                                           std::string* damaged = nullptr);

// The scene's effects, fixed parameters and outputs checked against its model file (parse stage
// only): errors and warnings into diags; nullopt on errors.
std::optional<maggi::Specialization> scene_specialization(const Scene& scene, Diagnostics& diags);

// The `name:` of a model file (the emitted header's namespace); empty if it cannot be read.
std::string model_name(const std::string& model_path);

struct Session {
  Scene scene;
  Problem problem;
  std::optional<maggi::Specialization> specialization;  // what the header was specialized to
  BuildOptions build_options;
  BuildInfo build;
  std::string backend;         // "compiled" or "interpreted" (the tape evaluator)
  std::string backend_reason;  // why, for the summary (a background compile, a damaged entry, ...)
  // the header's formulation_choice: its formulation and why (what `auto` chose); "" if it does not say
  std::string formulation_choice;
  // What a second copy of the model is made from (sweep: one per worker thread, since an
  // evaluator serves one thread at a time): the tape (none with --header), the compiled object
  // before the evaluator completed it (nullptr for the interpreted backend), and the model's
  // speed rows when the scene's speeds come from velocities: or the model's own speeds.
  std::optional<tape::Tape> tape;
  std::shared_ptr<const CompiledModel> object;
  std::optional<SpeedRows> speed_rows;
};

struct SessionRequest {
  std::string scene_path;
  std::string header_path;  // optional: use this header instead of running the pipeline
  std::optional<double> t_end;  // optional: override the scene's end time
  // linearize: no time span needed, the operating_point: is the state, and the header also gets
  // the residual kernels (f(q,t), a q' + a_t) and the energy where the model allows them
  ScenePurpose purpose = ScenePurpose::simulate;
  // --backend: "auto" (the compiled object when the cache has it, else the tape evaluator at once
  // and the compile in a detached background process for the next run), "compiled" (compile now
  // and wait), "interpreted" (the tape evaluator, no compiler)
  std::string backend = "auto";
  // The kernel set to compile: jacobian and input_jacobian when `method` (the caller's override,
  // else the scene's integrator) needs one (rosenbrock4, cvode_*) or `jacobian`; long double only
  // for `long_double`. Kernels left out come from the tape evaluator.
  std::string method;
  bool jacobian = false;
  bool long_double = false;
  // --set NAME=VALUE: a parameter's or an initial value's override (VALUE a number or a constant
  // expression such as pi/4). Parameters are run-time values of the compiled object: no recompile.
  std::vector<std::string> settings;
  // work-precision --compare: "maggi" or "null_space" overrides the scene's formulation: ("" keeps
  // it); full_model: the header without the scene's specialization -- fixed: values become run-time
  // parameters and every output kernel (reactions, energy, residuals where the model has them) is
  // emitted; the effects stay as the scene selects them (dropping one changes the physics)
  std::string formulation;
  bool full_model = false;
};

// "auto", "compiled", "interpreted"; else nullopt.
bool valid_backend(const std::string& name);

// Prints diagnostics to stderr; on failure sets *exit_code.
std::optional<Session> open_session(const SessionRequest& req, int* exit_code);

}  // namespace maggi::run
