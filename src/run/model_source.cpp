// The only place the runtime calls into the pipeline (src/driver).
#include <yaml-cpp/yaml.h>

#include "driver/pipeline.hpp"
#include "run/session.hpp"

namespace maggi::run {

std::optional<std::string> emit_model_header(const std::string& model_path, const maggi::HeaderOptions& options,
                                             std::string* diagnostics) {
  maggi::Diagnostics diags;
  auto header = maggi::emit_header_for(model_path, diags, options);
  if (!header && diagnostics) *diagnostics = maggi::format(diags);
  return header;
}

std::string model_name(const std::string& model_path) {
  try {
    const YAML::Node root = YAML::LoadFile(model_path);
    if (root.IsMap() && root["name"] && root["name"].IsScalar()) return root["name"].Scalar();
  } catch (const YAML::Exception&) {
  }
  return {};
}

}  // namespace maggi::run
