#include <catch2/catch.hpp>

#include <filesystem>
#include <set>

#include "support.hpp"

using namespace maggi::run;
using namespace maggi::run::test;

namespace {
std::shared_ptr<const CompiledModel> sled() { return emitted_model("models/sled.yaml"); }
}  // namespace

TEST_CASE("each bad-scene class is a clear error at its place", "[scene]") {
  // {file in models/scenes/invalid, expected "line:col: error: message start"}
  const std::pair<const char*, const char*> cases[] = {
      {"malformed_yaml.yaml", ":4:8: error: malformed YAML: "},
      {"unknown_model.yaml", ":2:8: error: unknown model '../../no_such_model.yaml': no such file"},
      {"unknown_parameter.yaml", ":3:22: error: unknown parameter 'J' for model sled"},
      {"missing_initial_value.yaml", ":3:1: error: missing initial value for w"},
      {"inconsistent_velocities.yaml",
       ":4:1: error: inconsistent initial velocities: they violate the constraints of model sled: "
       "x' = 0.3 (the constraints allow 0.3), y' = 0.2 (the constraints allow 0)"},
      {"unknown_key.yaml", ":4:1: error: unknown key 't_final' in scene"},
      {"unknown_input.yaml", ":3:16: error: unknown input 'F' for model sled"},
      {"bad_input_expression.yaml", ":3:18: error: bad input expression for 'M': unknown name 'sinn'"},
      {"unknown_method.yaml", ":6:22: error: unknown integrator method 'euler'"},
      {"not_a_number.yaml", ":4:8: error: expected a number, got 'twenty'"},
      {"unknown_effect.yaml", ":3:17: error: unknown effect 'spring' for model sled"},
      {"unknown_fixed_parameter.yaml", ":3:9: error: unknown parameter 'J' for model sled"},
      {"fixed_input.yaml", ":3:15: error: 'X' is not a parameter of model sled: only parameters can be fixed"},
      {"unknown_output.yaml", ":3:18: error: unknown output 'forces'"},
      {"fixed_and_set.yaml", ":4:22: error: parameter 's' is fixed by this scene and cannot also be set"},
      {"analytic_with_forces.yaml", ":7:11: error: analytic: free_sled needs the force-free sled: the model's w' = -0.125 differs"},
      // hostile input (issue 13)
      {"duplicate_key.yaml", ":5:1: error: duplicate key 't_end'"},
      {"output_rows.yaml", ":5:18: error: output_interval 1e-09 over t = 0 .. 20 gives 2e+10 output rows; the limit is 10000000"},
      {"output_interval_rounding.yaml", ":6:18: error: output_interval 1e-09 is below the rounding of t near 1e+09"},
      {"input_not_finite.yaml", ":3:16: error: input 'M' is -inf at t = 0"},
      {"deep_input_expression.yaml", ":3:85: error: bad input expression for 'M': expression nested more than 64 levels deep"},
      {"model_is_folder.yaml", ":2:8: error: model '../..' is a folder, not a model file"},
      {"model_not_regular.yaml", ":2:8: error: model '/dev/null' is not a regular file"},
      {"t_end_before_start.yaml", ":5:8: error: t_end (1) must be after t_start (5)"},
      {"negative_step.yaml", ":6:13: error: step must be 0 (adaptive) or positive"},
      {"yaml_depth.yaml", ":4:1209: error: the YAML nests deeper than 500 levels (yaml-cpp's limit) here"},
  };
  std::set<std::string> covered;
  for (const auto& [file, expected] : cases) {
    const std::string rel = std::string("models/scenes/invalid/") + file;
    const std::string errors = scene_errors(rel, sled());
    INFO(errors);
    CHECK(errors.find(source_path(rel) + expected) == 0);
    CHECK(errors.find("\n  hint: ") != std::string::npos);  // every error says what to do
    covered.insert(file);
  }
  // scenes whose equations are not defined at the start, bound to their own model
  struct OwnModel {
    const char* file;
    const char* model;
    const char* formulation;
    const char* expected;
  };
  const OwnModel own[] = {
      {"singular_mass_matrix.yaml", "models/double_pendulum.yaml", "maggi",
       ":6:1: error: the equations are not defined at the initial state: at t = 0 the right-hand side is not "
       "finite: d(w1)/dt = nan at the state [th1 = 0.4, th2 = 0.4, w1 = 0, w2 = 0]; the reduced mass matrix is "
       "singular"},
      {"singular_start.yaml", "models/sled_dependent.yaml", "maggi",
       ":7:1: error: the initial state is on the singular set of the model's hadamard formulation: cos(phi) (pivot "
       "of the dependent velocities y') = 6.12e-17 vanishes within the rounding of the state"},
  };
  for (const auto& c : own) {
    const std::string rel = std::string("models/scenes/invalid/") + c.file;
    const std::string errors = scene_errors(rel, emitted_model(c.model, maggi::HeaderOptions{c.formulation}));
    INFO(errors);
    CHECK(errors.find(source_path(rel) + c.expected) == 0);
    CHECK(errors.find("\n  hint: ") != std::string::npos);
    covered.insert(c.file);
  }
  // every file in models/scenes/invalid is a case here (its name says it must fail)
  for (const auto& e : std::filesystem::directory_iterator(source_path("models/scenes/invalid")))
    CHECK(covered.count(e.path().filename().string()) == 1);
}

TEST_CASE("every shipped scene loads and binds to its model", "[scene]") {
  Scene sc;
  const Problem free = bound_scene("models/scenes/sled_free.yaml", sled(), &sc);
  CHECK(free.x0 == std::vector<double>{0, 0, 0, 0.3, 2.0});
  CHECK(free.times.size() == 201);
  CHECK(free.times.back() == 20.0);
  CHECK(free.autonomous);
  CHECK(sc.analytic == "free_sled");

  const Problem forced = bound_scene("models/scenes/sled_forced.yaml", sled(), &sc);
  // speeds from the coordinate rates x' = 0.3, y' = 0, phi' = 0.5 at phi = 0: v = 0.3, w = 0.5
  CHECK(forced.x0[3] == Approx(0.3).margin(1e-15));
  CHECK(forced.x0[4] == Approx(0.5).margin(1e-15));
  CHECK_FALSE(forced.autonomous);
  REQUIRE(forced.time_inputs.size() == 2);  // X and M depend on t

  const Problem stiff = bound_scene("models/scenes/stiff.yaml", emitted_model("models/sled_spring.yaml"), &sc);
  CHECK(stiff.p == std::vector<double>{1.0, 0.4, 0.25, 4000.0, 40000.0});
  CHECK(stiff.u == std::vector<double>{0.2, 0, 40});
  CHECK(stiff.autonomous);
}
