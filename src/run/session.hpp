// Scene file -> header text (the pipeline, or a given header) -> compiled model -> bound problem,
// shared by the simulate and work-precision commands.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "driver/pipeline.hpp"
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
  // the header's formulation_choice: its formulation and why (what `auto` chose); "" if it does not say
  std::string formulation_choice;
};

struct SessionRequest {
  std::string scene_path;
  std::string header_path;  // optional: use this header instead of running the pipeline
  std::optional<double> t_end;  // optional: override the scene's end time
  // --set NAME=VALUE: a parameter's or an initial value's override (VALUE a number or a constant
  // expression such as pi/4). Parameters are run-time values of the compiled object: no recompile.
  std::vector<std::string> settings;
};

// Prints diagnostics to stderr; on failure sets *exit_code.
std::optional<Session> open_session(const SessionRequest& req, int* exit_code);

}  // namespace maggi::run
