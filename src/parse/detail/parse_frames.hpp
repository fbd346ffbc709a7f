// Reading the keys `frames:`, `points:`, `joints:`, `wheels:` and `closures:` of a model file
// (README "Frames, points, joints, wheels"). Only YAML is read here: names are checked for form and
// uniqueness within their kind; what they refer to is checked and resolved by src/kinematics.
#pragma once
#include <yaml-cpp/yaml.h>

#include <functional>
#include <string>

#include "diag/diagnostics.hpp"
#include "parse/model_spec.hpp"

namespace maggi::detail {

// What the readers need from the model parser (src/parse/parse_model.cpp): locations, and
// configuration-level expressions and vectors read with the model's symbols (which also records
// the parameters they use).
struct YamlReader {
  Diagnostics& d;
  std::function<SourceLoc(const YAML::Node&)> loc;
  std::function<ExprField(const YAML::Node&, const char* what)> expression;  // in q and t
  std::function<VectorField(const YAML::Node&, const char* what)> vector;    // [a, b, c] or [a, b]
  std::function<bool(const std::string&, const SourceLoc&, const std::string&)> check_identifier;
  std::function<bool(const std::string&, const SourceLoc&, const std::string&)> declare;  // a row name
  // a ground's height h(x, y): x and y name the two symbols given (shadowing model names x, y)
  std::function<ExprField(const YAML::Node&, const GiNaC::symbol&, const GiNaC::symbol&)> height;
};

void read_frames(const YAML::Node& map, const YamlReader& r, ModelSpec& s);
void read_points(const YAML::Node& map, const YamlReader& r, ModelSpec& s);
void read_joints(const YAML::Node& map, const YamlReader& r, ModelSpec& s);
void read_wheels(const YAML::Node& map, const YamlReader& r, ModelSpec& s);
void read_closures(const YAML::Node& map, const YamlReader& r, ModelSpec& s);

// `x`, `y` or `z` -> 0, 1, 2; -1 otherwise.
int axis_index(const std::string& name);

}  // namespace maggi::detail
