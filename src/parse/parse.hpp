// Stage 1: model file -> validated ModelSpec. Unknown keys, undeclared symbols, duplicate names and
// names that cannot be C++ identifiers are errors with file:line:col.
#pragma once
#include <optional>
#include <string>

#include "diag/diagnostics.hpp"
#include "parse/model_spec.hpp"
#include "parse/scene_request.hpp"

namespace maggi {

// With a scene request the model is specialized while it is read: fixed parameters become
// constants in every expression (and leave the parameter list), disabled effects are dropped,
// enabled ones are added to the always-on contributions, and parameters or inputs that only
// disabled effects used are dropped too (ModelSpec::specialization says what was done). Names
// the model does not have are errors at the scene's line; outputs that miss a disabled effect
// are warnings. Without a request: every effect enabled, every output.
// Why NAME cannot name the emitted namespace (the model's name or --namespace), as the end of a
// sentence "'NAME' ...": not an identifier, reserved to the implementation, a C++ keyword, a
// standard macro, a name of the emitted code, or a global function or type of the C library.
// Empty when it can.
std::string namespace_name_problem(const std::string& name);

std::optional<ModelSpec> parse_model(const std::string& path, Diagnostics& diags,
                                     const SceneRequest* request = nullptr);
std::optional<ModelSpec> parse_model_text(const std::string& text, const std::string& path, Diagnostics& diags,
                                          const SceneRequest* request = nullptr);

}  // namespace maggi
