// libFuzzer target for the model and scene parsers (issue 13): every input is read as a model
// file, as a scene's request (effects, fixed, outputs), and as a scene input expression. Whatever
// the bytes, each must return (diagnostics or a result): no crash, no sanitizer report, no hang.
// Run: scripts/fuzz.sh [SECONDS] (README, "Hostile input"); crashes it finds become tests.
#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <cstdint>
#include <string>

#include "parse/parse.hpp"
#include "parse/scene_request.hpp"
#include "run/time_function.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  {
    maggi::Diagnostics d;
    (void)maggi::parse_model_text(text, "fuzz.yaml", d);
  }
  try {
    const YAML::Node root = YAML::Load(text);
    if (root.IsMap()) {
      maggi::Diagnostics d;
      maggi::SceneRequest r;
      (void)maggi::read_scene_request(root, "fuzz.yaml", r, d);
    }
  } catch (const YAML::Exception&) {
    // a malformed document: the readers report it as a located error before they get here
  }
  maggi::run::TimeFunction::ParseError e;
  if (auto f = maggi::run::TimeFunction::parse(text, e)) (void)(*f)(0.5);
  return 0;
}
