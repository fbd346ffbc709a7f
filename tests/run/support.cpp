#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include "support.hpp"

#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "run/evaluator.hpp"
#include "run/session.hpp"

namespace maggi::run::test {

std::string source_path(const std::string& relative) { return std::string(MAGGI_SOURCE_DIR) + "/" + relative; }

namespace {
std::string read(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
std::string namespace_from_fixture(const std::string& text) {
  const auto at = text.find("\nnamespace ");
  const auto start = at + 11;
  return text.substr(start, text.find(' ', start) - start);
}
}  // namespace

std::shared_ptr<const CompiledModel> emitted_model(const std::string& model_relative) {
  return emitted_model(model_relative, maggi::HeaderOptions{});
}

std::shared_ptr<const CompiledModel> emitted_model(const std::string& model_relative,
                                                   const maggi::HeaderOptions& options) {
  static std::map<std::string, std::shared_ptr<const CompiledModel>> memo;
  const std::string key = model_relative + "\x1f" + options.cache_key();
  if (auto it = memo.find(key); it != memo.end()) return it->second;
  const std::string path = source_path(model_relative);
  std::string diagnostics;
  auto header = memoized_model_header(path, options, default_cache_dir(), &diagnostics);
  INFO(diagnostics);
  REQUIRE(header);
  std::string error;
  auto model = build_model(*header, model_name(path), BuildOptions::defaults(), nullptr, &error);
  INFO(error);
  REQUIRE(model);
  memo[key] = model;
  return model;
}

std::shared_ptr<const CompiledModel> tape_model_at(const std::string& path) {
  std::string diagnostics;
  auto sources = memoized_model(path, maggi::HeaderOptions{}, default_cache_dir(), &diagnostics);
  INFO(path << ": " << diagnostics);
  REQUIRE(sources);
  std::string error;
  auto tp = maggi::tape::parse_tape(sources->tape, &error);
  INFO(error);
  REQUIRE(tp);
  auto m = interpreted_model(*tp, &error);
  INFO(error);
  REQUIRE(m);
  return m;
}

std::shared_ptr<const CompiledModel> fixture_model(const std::string& fixture_file) {
  static std::map<std::string, std::shared_ptr<const CompiledModel>> memo;
  if (auto it = memo.find(fixture_file); it != memo.end()) return it->second;
  const std::string text = read(source_path("tests/run/fixtures/" + fixture_file));
  REQUIRE(!text.empty());
  std::string error;
  auto model = build_model(text, namespace_from_fixture(text), BuildOptions::defaults(), nullptr, &error);
  INFO(error);
  REQUIRE(model);
  memo[fixture_file] = model;
  return model;
}

Problem bound_scene(const std::string& scene_relative, std::shared_ptr<const CompiledModel> model,
                    Scene* scene_out) {
  Diagnostics diags;
  auto scene = load_scene(source_path(scene_relative), diags);
  INFO(format(diags));
  REQUIRE(scene);
  auto pb = bind_scene(*scene, model, diags);
  INFO(format(diags));
  REQUIRE(pb);
  if (scene_out) *scene_out = *scene;
  return *pb;
}

std::string scene_errors(const std::string& scene_relative, std::shared_ptr<const CompiledModel> model) {
  Diagnostics diags;
  auto scene = load_scene(source_path(scene_relative), diags);
  if (!scene) return format(diags);
  // as a run does: the scene's effects, fixed parameters and outputs against the model file first
  auto specialization = scene_specialization(*scene, diags);
  if (specialization) bind_scene(*scene, model, diags, &*specialization);
  return format(diags);
}

}  // namespace maggi::run::test

int main(int argc, char** argv) {
  // share compiled models between test processes and runs: the build tree's cache
  setenv("MAGGI_CACHE_DIR", MAGGI_TEST_CACHE_DIR, 0);
  return Catch::Session().run(argc, argv);
}
