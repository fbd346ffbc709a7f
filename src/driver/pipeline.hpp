// The pipeline parse -> derive -> optimize -> emit, one entry per stage; the CLI only maps
// options onto Options and the outcome onto an exit code.
#pragma once
#include <iosfwd>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "diag/diagnostics.hpp"
#include "parse/scene_request.hpp"

namespace maggi {

enum class Stage { parse, derive, optimize, emit };

struct Options {
  std::string model;             // model file
  std::string output;            // -o FILE.hpp; empty: no header written
  bool latex = false;            // --latex: equations as LaTeX on stdout
  bool latex_doc = false;        // --latex-doc: a standalone document on stdout
  std::optional<Stage> stop_after;
  std::string stats;             // --stats FILE.json
  bool quiet = false;            // no summary
  bool no_simplify = false;      // --no-simplify: derive without simplify_steps (to measure what it saves)
  bool no_norm_reduction = false;  // --no-norm-reduction: derive without reduce_unit_norm (the same)
  int split_at = 1500;           // kernels with more temporaries are emitted as part functions
  // --formulation: "" the model's (`formulation:`, default maggi), "maggi", "null_space", or "auto":
  // null_space where the model's own formulation has a singular set in the configuration, else it
  std::string formulation;
  std::string namespace_name;    // --namespace: emit into this namespace instead of the model's name
  std::string scene;             // --scene SCENE.yaml: specialize to its effects, fixed parameters, outputs
  std::string jacobian = "auto";  // --jacobian auto|symbolic|ad|tape (optimize.hpp, JacobianChoice)
};

enum ExitCode { kOk = 0, kModelError = 1, kUsageError = 2, kIoError = 3 };

int run_pipeline(const Options& opt, std::ostream& out, Diagnostics& diags);

// What a header is generated for, beyond the model file (the runtime's scenes set these).
struct HeaderOptions {
  std::string formulation;  // as Options::formulation
  // a scene's effects, fixed parameters and outputs to specialize to (see parse_model)
  std::optional<SceneRequest> scene{};
  // Everything above as text, for caches of emitted headers: extend it with every new field.
  std::string cache_key() const {
    return "formulation=" + formulation + ";" + (scene ? scene->fingerprint() : std::string("full"));
  }
};

// Model file -> header text, for the runtime (simulate) and tests; nullopt on error.
std::optional<std::string> emit_header_for(const std::string& model_path, Diagnostics& diags,
                                           const HeaderOptions& options = {});

// The header and, from the same kernels, the register tape the runtime evaluates without a compiler
// (emit/tape.hpp, in its text form tape::serialize): one derivation for both.
struct EmittedModel {
  std::string header;
  std::string tape;
};
std::optional<EmittedModel> emit_model_for(const std::string& model_path, Diagnostics& diags,
                                           const HeaderOptions& options = {});

// What a scene request does to a model (parse stage only, milliseconds): its errors and warnings
// in `diags`, nullopt on error. The runtime calls it on every run, also when the header comes
// from a cache, so a scene's diagnostics never depend on the cache.
std::optional<Specialization> specialization_for(const std::string& model_path, const SceneRequest& request,
                                                 Diagnostics& diags);

// Write `text` to `path` through a temporary in the same folder and a rename, so a failure
// leaves no file created or truncated.
bool write_atomically(const std::string& path, const std::string& text, std::string& error);
// Several files, all or none: every temporary is written before the first rename, so one that
// cannot be written (missing folder, no permission, a folder in the way) leaves every target as it was.
bool write_all_atomically(const std::vector<std::pair<std::string, std::string>>& files, std::string& error);

// GiNaC orders terms by hash values that include the addresses of type_info objects, so with
// address-space layout randomization the printed term order (and so the emitted text) changes
// from run to run. Call first in main(): re-executes the process once with randomization off so
// the same model always gives the same header (compile caches and golden files rely on it).
// Returns normally (order then varies) where the system refuses.
void ensure_reproducible_term_order(int argc, char** argv);

}  // namespace maggi
