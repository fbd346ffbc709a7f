#include "parse/scene_request.hpp"

#include "parse/detail/expr_parser.hpp"
#include "parse/detail/yaml_message.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>

namespace maggi {

namespace {

SourceLoc at(const std::string& path, const YAML::Node& n) { return detail::yaml_loc(path, n); }

// yaml-cpp keeps both entries of a repeated key (lookups see the first): the second is an error,
// in every mapping of the scene, as in model files.
void check_duplicate_keys(const YAML::Node& n, const std::string& path, Diagnostics& d, int depth = 0) {
  if (depth > 64) return;  // yaml-cpp bounds the nesting it parses; this only bounds our walk
  if (n.IsMap()) {
    std::vector<std::string> seen;
    for (const auto& kv : n) {
      if (kv.first.IsScalar()) {
        const std::string& k = kv.first.Scalar();
        if (std::find(seen.begin(), seen.end(), k) != seen.end())
          d.error(at(path, kv.first), fmt::format("duplicate key '{}'", k), "give each key once");
        seen.push_back(k);
      }
      check_duplicate_keys(kv.second, path, d, depth + 1);
    }
  } else if (n.IsSequence()) {
    for (const auto& item : n) check_duplicate_keys(item, path, d, depth + 1);
  }
}

}  // namespace

std::string SceneRequest::fingerprint() const {
  std::string s = "scene=" + scene_file + ";formulation=" + formulation + ";effects=";
  if (all_effects) s += "*";
  for (const auto& e : effects) s += e.name + ",";
  s += ";fixed=";
  for (const auto& f : fixed) s += f.name + "=" + f.text + ",";
  s += fmt::format(";outputs={}{}{}{}", int(outputs.state), int(outputs.reactions), int(outputs.energy),
                   int(outputs.residuals));
  if (velocities_given) s += ";velocities";
  return s;
}

bool read_scene_request(const YAML::Node& root, const std::string& path, SceneRequest& out, Diagnostics& d) {
  const std::size_t before = d.all().size();
  out.scene_file = path;
  check_duplicate_keys(root, path, d);
  for (const auto& kv : root) {
    const std::string key = kv.first.Scalar();
    const YAML::Node& v = kv.second;
    if (key == "model" && v.IsScalar()) {
      out.model_file = (std::filesystem::path(path).parent_path() / v.Scalar()).lexically_normal().string();
    } else if (key == "velocities") {
      out.velocities_given = true;
    } else if (key == "formulation" && v.IsScalar()) {
      out.formulation = v.Scalar();
    } else if (key == "effects") {
      out.effects_at = at(path, kv.first);
      out.all_effects = false;
      if (!v.IsSequence() && !v.IsNull()) {
        d.error(at(path, v), "effects must be a list of the model's effect names",
                "e.g. effects: [drive, drag]; effects: [] disables them all; leave the key out to enable all");
        continue;
      }
      for (const auto& item : v) {
        SceneRequest::Name n{item.IsScalar() ? item.Scalar() : std::string(), at(path, item)};
        bool twice = false;
        for (const auto& e : out.effects) twice = twice || e.name == n.name;
        if (!item.IsScalar() || n.name.empty())
          d.error(n.at, "an effect is named by a single word", "e.g. effects: [drive, drag]");
        else if (twice)
          d.error(n.at, fmt::format("effect '{}' listed twice", n.name), "name each effect once");
        else
          out.effects.push_back(n);
      }
    } else if (key == "fixed") {
      out.fixed_at = at(path, kv.first);
      if (!v.IsMap()) {
        if (!v.IsNull())
          d.error(at(path, v), "fixed must be a mapping of parameter: number",
                  "e.g. fixed: {alpha: 0}: the parameter is folded into the generated code as that constant");
        continue;
      }
      for (const auto& f : v) {
        SceneRequest::Fixed fx{f.first.Scalar(), f.second.IsScalar() ? f.second.Scalar() : std::string(),
                               at(path, f.first)};
        bool twice = false;
        for (const auto& e : out.fixed) twice = twice || e.name == fx.name;
        if (twice)
          d.error(fx.at, fmt::format("'{}' given twice in fixed", fx.name), "");
        else if (!std::holds_alternative<GiNaC::ex>(detail::parse_constant(fx.text)))
          d.error(at(path, f.second), fmt::format("the fixed value of '{}' must be a constant", fx.name),
                  "a number or a constant expression such as 0.25, pi/10 or 9.81*2 (it is folded exactly)");
        else
          out.fixed.push_back(fx);
      }
    } else if (key == "outputs") {
      out.outputs_at = at(path, kv.first);
      if (!v.IsSequence()) {
        d.error(at(path, v), "outputs must be a list", "e.g. outputs: [state, reactions, energy, residuals]");
        continue;
      }
      out.outputs = OutputSelection{false, false, false, false};
      for (const auto& item : v) {
        const std::string s = item.IsScalar() ? item.Scalar() : std::string();
        if (s == "state") out.outputs.state = true;
        else if (s == "reactions") out.outputs.reactions = true;
        else if (s == "energy") out.outputs.energy = true;
        else if (s == "residuals") out.outputs.residuals = true;
        else
          d.error(at(path, item), "unknown output '" + s + "'", "outputs are: state, reactions, energy, residuals");
      }
    }
  }
  return d.all().size() == before;
}

std::optional<SceneRequest> load_scene_request(const std::string& path, Diagnostics& d) {
  const auto loaded = detail::load_scene_yaml(path, d);
  if (!loaded) return std::nullopt;
  YAML::Node root = *loaded;  // non-const: a missing key reads as undefined, not a zombie
  if (!root.IsMap()) {
    d.error({path, 1, 1}, "a scene must be a YAML mapping (model:, effects:, outputs:, ...)",
            "see models/scenes/diff_drive_flat.yaml");
    return std::nullopt;
  }
  SceneRequest r;
  if (!read_scene_request(root, path, r, d)) return std::nullopt;
  return r;
}

}  // namespace maggi
