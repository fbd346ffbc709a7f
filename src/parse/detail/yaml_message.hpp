// A yaml-cpp node's location, and the text of a yaml-cpp parse error, for a diagnostic. yaml-cpp 0.7 reports nesting deeper than
// its depth guard as "bad file", which sends a user looking for a missing or unreadable file.
#pragma once
#include <optional>
#include <string>
#include <utility>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "diag/diagnostics.hpp"
#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/exceptions.h>

namespace maggi::detail {

// {message, hint}; `syntax` is the caller's message prefix and `hint` its hint for other errors.
inline std::pair<std::string, std::string> yaml_error(const YAML::ParserException& e, const std::string& syntax,
                                                      const std::string& hint) {
  if (const auto* deep = dynamic_cast<const YAML::DeepRecursion*>(&e))
    return {fmt::format("the YAML nests deeper than {} levels (yaml-cpp's limit) here", deep->depth()),
            "no model or scene needs more than a few levels of [ ] or { } or indentation: close the open brackets"};
  return {syntax + e.msg, hint};
}

// Where a node stands in `path`, 1-based; 0:0 for a node yaml-cpp made up (a missing key's).
inline SourceLoc yaml_loc(const std::string& path, const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  if (m.line < 0) return {path, 0, 0};
  return {path, m.line + 1, m.column + 1};
}

// A scene file's YAML, or nullopt with a located error: unreadable file, syntax, nesting depth.
// One loader for every reader of scene files (scene, scene request, sweep), so they say the same.
inline std::optional<YAML::Node> load_scene_yaml(const std::string& path, Diagnostics& d) {
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    d.error({path, 0, 0}, "cannot open the scene file", "check the path");
  } catch (const YAML::ParserException& e) {
    auto [msg, hint] = yaml_error(
        e, "malformed YAML: ", "a scene is a YAML mapping: key: value, nested maps indented consistently");
    d.error({path, e.mark.line + 1, e.mark.column + 1}, msg, hint);
  }
  return std::nullopt;
}

}  // namespace maggi::detail
