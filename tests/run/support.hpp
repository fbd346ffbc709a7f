// Shared helpers for the runtime tests: source paths, models compiled once through the cache
// (MAGGI_CACHE_DIR = the build tree's cache, so reruns reuse the shared objects), scenes bound.
#pragma once
#include <memory>
#include <string>

#include "driver/pipeline.hpp"
#include "run/compiled_model.hpp"
#include "run/scene.hpp"

namespace maggi::run::test {

std::string source_path(const std::string& relative);  // relative to the repository root

// models/NAME.yaml through the pipeline (emit_header_for), compiled once per process and cached.
std::shared_ptr<const CompiledModel> emitted_model(const std::string& model_relative);

// The same in the formulation `options` asks for (e.g. {"null_space"}, {"auto"}).
std::shared_ptr<const CompiledModel> emitted_model(const std::string& model_relative,
                                                   const maggi::HeaderOptions& options);

// A model file (any path) through the pipeline's memo onto the tape evaluator: no compile.
std::shared_ptr<const CompiledModel> tape_model_at(const std::string& path);

// A hand-written header of tests/run/fixtures, compiled once per process and cached.
std::shared_ptr<const CompiledModel> fixture_model(const std::string& fixture_file);

// A scene file (relative to the repository root) bound to `model`; fails the test on errors.
Problem bound_scene(const std::string& scene_relative, std::shared_ptr<const CompiledModel> model,
                    Scene* scene_out = nullptr);

// Diagnostics of loading a scene, checking its effects, fixed parameters and outputs against its
// model file, and binding it to `model` (empty when it is fine).
std::string scene_errors(const std::string& scene_relative, std::shared_ptr<const CompiledModel> model);

}  // namespace maggi::run::test
