// The text of a yaml-cpp parse error for a diagnostic. yaml-cpp 0.7 reports nesting deeper than
// its depth guard as "bad file", which sends a user looking for a missing or unreadable file.
#pragma once
#include <string>
#include <utility>

#include <fmt/format.h>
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

}  // namespace maggi::detail
