// Stage 1: model file -> validated ModelSpec. Unknown keys, undeclared symbols, duplicate names and
// names that cannot be C++ identifiers are errors with file:line:col.
#pragma once
#include <optional>
#include <string>

#include "diag/diagnostics.hpp"
#include "parse/model_spec.hpp"

namespace maggi {

std::optional<ModelSpec> parse_model(const std::string& path, Diagnostics& diags);
std::optional<ModelSpec> parse_model_text(const std::string& text, const std::string& path, Diagnostics& diags);

}  // namespace maggi
