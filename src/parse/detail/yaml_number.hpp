// A YAML scalar read as a decimal number the way the scene and sweep readers take one: strtod over
// the whole text (a leading or trailing space, a unit or an expression is not a decimal).
#pragma once
#include <yaml-cpp/yaml.h>

#include <cstdlib>
#include <optional>
#include <string>

namespace maggi::detail {

// nullopt: not a scalar, empty, or not all of it a decimal; else its value, which may be inf or
// NaN ("1e999", "nan"): whether those count is the caller's rule.
inline std::optional<double> yaml_decimal(const YAML::Node& n) {
  if (!n.IsScalar()) return std::nullopt;
  const std::string& s = n.Scalar();
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size()) return std::nullopt;
  return v;
}

}  // namespace maggi::detail
