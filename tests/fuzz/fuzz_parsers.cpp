// libFuzzer target for the model and scene parsers (issue 13): every input is read as a model
// file, as a scene's request (effects, fixed, outputs), as a scene input expression, and as a whole
// scene file the way `maggi-gen simulate` loads it (load_scene, then its model file parsed with the
// scene's request), short of compiling or binding it. Whatever the bytes, each must return
// (diagnostics or a result): no crash, no sanitizer report, no hang.
// Run: scripts/fuzz.sh [SECONDS] (README, "Hostile input"); crashes it finds become tests.
#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>
#include <unistd.h>

#include "driver/pipeline.hpp"
#include "parse/parse.hpp"
#include "parse/scene_request.hpp"
#include "run/scene.hpp"
#include "run/time_function.hpp"

namespace {

// A scene file names its model relative to itself (`../sled.yaml` from models/scenes/,
// `../../sled.yaml` from models/scenes/invalid/): the scene is written to DIR/a/b/scene.yaml with
// the shipped models linked into DIR/ and DIR/a/, so that the seeds' model paths resolve.
std::string scene_path() {
  namespace fs = std::filesystem;
  static const std::string path = [] {
    const fs::path dir = fs::temp_directory_path() / ("maggi-fuzz-" + std::to_string(getpid()));
    std::error_code ec;
    fs::create_directories(dir / "a" / "b", ec);
    for (const auto& e : fs::directory_iterator(fs::path(MAGGI_SOURCE_DIR) / "models", ec))
      for (const fs::path& into : {dir, dir / "a"}) fs::create_symlink(e.path(), into / e.path().filename(), ec);
    return (dir / "a" / "b" / "scene.yaml").string();
  }();
  return path;
}

void load_scene_file(const std::string& text) {
  const std::string path = scene_path();
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << text;
  }
  maggi::Diagnostics d;
  const auto scene = maggi::run::load_scene(path, d);
  if (!scene) return;
  // what the run does next, before it generates code: the model file read with the scene's request
  (void)maggi::parse_model(scene->model_path, d, &scene->request);
}

}  // namespace

// compiled_model.cpp is linked for CompiledModel's name lookups (scene.cpp's bind_scene uses them);
// its cache writes go through the driver's write_atomically. The fuzz target never builds or
// caches a model, so it links this refusal instead of the whole code generator.
bool maggi::write_atomically(const std::string& path, const std::string&, std::string& error) {
  error = "the fuzz target writes no files (" + path + ")";
  return false;
}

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
  load_scene_file(text);
  return 0;
}
