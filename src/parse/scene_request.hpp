// What a scene file asks of its model's generated code: the effects it enables, the outputs it
// needs and the parameters it fixes. Read here (not in src/run) because the generator
// specializes to it: `maggi-gen MODEL --scene SCENE` and `simulate` both go through this reader.
#pragma once
#include <yaml-cpp/yaml.h>

#include <optional>
#include <string>
#include <vector>

#include "diag/diagnostics.hpp"
#include "parse/model_spec.hpp"

namespace maggi {

struct SceneRequest {
  struct Name {
    std::string name;
    SourceLoc at;
  };
  struct Fixed {
    std::string name, text;  // text: the number as written (decimals fold as exact rationals)
    SourceLoc at;
  };
  std::string scene_file;
  std::string model_file;  // `model:` resolved against the scene's folder; empty when absent
  bool all_effects = true;  // no `effects:` key
  std::vector<Name> effects;  // enabled, when !all_effects
  SourceLoc effects_at;
  std::vector<Fixed> fixed;
  SourceLoc fixed_at;
  OutputSelection outputs{true, false, false, false};  // a scene without `outputs:` wants the state
  std::string formulation;  // the scene's `formulation:` as written (checked by src/run), "" if none
  SourceLoc outputs_at;
  // `velocities:` given: the initial speeds are solved from coordinate rates, which needs the
  // constraint residuals in the header whatever outputs: says
  bool velocities_given = false;

  // Everything above that changes the emitted text, as one string (for cache keys).
  std::string fingerprint() const;
};

// Reads `effects`, `fixed`, `outputs` (and `model`, for the path) of a scene mapping; the other
// keys are the caller's. Errors go to `d` with file:line:col and a hint; returns false on any.
bool read_scene_request(const YAML::Node& root, const std::string& scene_path, SceneRequest& out,
                        Diagnostics& d);

// The same from a scene file (for `maggi-gen MODEL --scene SCENE`).
std::optional<SceneRequest> load_scene_request(const std::string& scene_path, Diagnostics& d);

}  // namespace maggi
