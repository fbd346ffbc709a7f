// Every malformed model in models/invalid/ must fail with one error at the expected place, a hint,
// and the model-error exit code; leftover diagnostics fail the test.
#include <catch2/catch.hpp>

#include <filesystem>
#include <sstream>

#include "driver/pipeline.hpp"

namespace {
struct Expected {
  const char* file;
  int line, col;
  const char* message;  // a substring of the message
};

const Expected kCases[] = {
    {"malformed_yaml_syntax.yaml", 4, 15, "YAML syntax error"},
    {"malformed_unknown_key.yaml", 4, 1, "unknown key 'kinetic_enrgy'"},
    {"malformed_duplicate_name.yaml", 4, 20, "duplicate name 'x'"},
    {"malformed_duplicate_key.yaml", 4, 1, "duplicate key 'coordinates'"},
    {"malformed_undeclared_symbol.yaml", 5, 18, "symbol 'mass' is used but never declared"},
    {"malformed_expression_syntax.yaml", 5, 30, "unexpected ')'"},
    {"malformed_bad_identifier.yaml", 3, 18, "'class' is a reserved word"},
    {"malformed_nonlinear_constraint.yaml", 7, 5, "not linear in the velocities"},
    {"malformed_dependent_constraints.yaml", 8, 5, "constraints are dependent"},
    {"malformed_singular_quasi_velocities.yaml", 9, 6, "leaves the matrix a singular"},
    {"malformed_quasi_velocity_count.yaml", 8, 1, "n - m = 3 - 1 = 2 are needed"},
    {"malformed_singular_pivot.yaml", 8, 1, "pivot block is singular"},
    {"malformed_effect_key.yaml", 8, 11, "unknown key 'torque' in an effect"},
    {"malformed_effect_velocity_potential.yaml", 7, 35, "velocity phi' is not allowed here"},
    // hostile input (issue 13): resource limits, non-real values, names the header cannot carry
    {"malformed_nesting_depth.yaml", 5, 86, "expression nested more than 64 levels deep"},
    {"malformed_exponent_size.yaml", 5, 61, "exponent 3000 is too large"},
    {"malformed_expansion_budget.yaml", 5, 18, "grows to about 3.77e+08 terms when expanded"},
    {"malformed_literal_range.yaml", 5, 18, "number out of range"},
    {"malformed_literal_digits.yaml", 5, 18, "more than 40 significant digits"},
    {"malformed_complex_value.yaml", 5, 51, "sqrt(-1) is not a real number"},
    {"malformed_log_negative.yaml", 5, 51, "log(-1) is not a real number"},
    {"malformed_symbolic_exponent.yaml", 5, 53, "the exponent must be a number"},
    {"malformed_zero_divisor.yaml", 5, 18, "which is identically zero"},
    {"malformed_pow_zero_zero.yaml", 5, 52, "pow(0,0) is undefined"},
    {"malformed_nan_default.yaml", 4, 17, "default value of parameter 'm' is not a constant"},
    {"malformed_macro_name.yaml", 4, 30, "parameter 'M_PI' is a reserved word"},
    {"malformed_library_model_name.yaml", 2, 7, "model name 'exit' is a function or type of the C library"},
    // frames, points, joints, wheels (issue 16 item 6): located at the key that causes the error
    {"malformed_frame_cycle.yaml", 7, 15, "frame cycle: A -> B -> A"},
    {"malformed_point_undeclared_frame.yaml", 8, 14, "unknown frame 'Q'"},
    {"malformed_unknown_frame_body.yaml", 8, 87, "unknown frame 'AA'"},
    {"malformed_wheel_vertical_axle.yaml", 13, 39, "the axle is along the ground normal in every configuration"},
    {"malformed_wheel_flat_at_reference.yaml", 16, 39, "the axle is along the ground normal at the reference"},
    {"malformed_closure_unknown_point.yaml", 10, 21, "unknown point 'Q'"},
    // wheels on a ground z = h(x, y) (issue 16, item 3)
    {"malformed_ground_axle_along_normal.yaml", 15, 39, "the axle is along the ground's normal in every configuration"},
    {"malformed_ground_curved_flat_at_reference.yaml", 19, 11, "the axle is along the ground's normal at the reference"},
    {"malformed_ground_curved_without_contact.yaml", 15, 88, "is not a plane; its contact point is implicit"},
    {"malformed_ground_contact_not_coordinate.yaml", 14, 119, "'yc' is not a coordinate"},
    {"malformed_ground_moving.yaml", 15, 88, "the ground's height depends on the coordinates or t"},
    {"malformed_yaml_depth.yaml", 5, 1218, "the YAML nests deeper than 500 levels (yaml-cpp's limit)"},
    // quaternion orientation (issue 16)
    {"malformed_quaternion_size.yaml", 6, 32, "a quaternion names four coordinates, not 3"},
    {"malformed_quaternion_not_coordinate.yaml", 7, 45, "'k' is not a coordinate"},
    {"malformed_quaternion_reused.yaml", 8, 37, "'e1' is already a component of the quaternion of body 'a'"},
    {"malformed_quaternion_norm_written.yaml", 8, 5, "whose unit-norm row is formed automatically"},
    {"malformed_quaternion_dependent.yaml", 7, 1, "a model with a quaternion body cannot use `dependent:`"},
    {"malformed_quaternion_speed_name.yaml", 8, 3, "duplicate name 'b_w1'"},
    {"malformed_quaternion_rates.yaml", 9, 6, "quasi-velocity 'v' leaves the matrix a singular"},
    {"malformed_quaternion_count.yaml", 7, 1, "(3 formed for the quaternion bodies, 1 given), but n - m = 6 - 1 = 5"},
};
}  // namespace

TEST_CASE("malformed models fail with file:line:col, a hint and exit code 1", "[parse][diagnostics]") {
  for (const auto& c : kCases) {
    std::string path = std::string(MAGGI_SOURCE_DIR) + "/models/invalid/" + c.file;
    DYNAMIC_SECTION(c.file) {
      maggi::Options opt;
      opt.model = path;
      opt.quiet = true;
      std::ostringstream out;
      maggi::Diagnostics diags;
      int code = maggi::run_pipeline(opt, out, diags);
      INFO(maggi::format(diags));
      CHECK(code == maggi::kModelError);
      REQUIRE(diags.all().size() == 1);
      const auto& d = diags.all()[0];
      CHECK(d.severity == maggi::Severity::error);
      CHECK(d.loc.file == path);
      CHECK(d.loc.line == c.line);
      CHECK(d.loc.col == c.col);
      CHECK(d.message.find(c.message) != std::string::npos);
      CHECK_FALSE(d.hint.empty());
      std::string formatted = maggi::format(d);
      CHECK(formatted.rfind(path + ":" + std::to_string(c.line) + ":" + std::to_string(c.col) + ": error: ", 0) == 0);
    }
  }
}

TEST_CASE("the invalid-model table covers every file in models/invalid", "[parse][diagnostics]") {
  namespace fs = std::filesystem;
  size_t files = 0;
  for (const auto& e : fs::directory_iterator(std::string(MAGGI_SOURCE_DIR) + "/models/invalid")) {
    if (e.path().extension() != ".yaml") continue;
    ++files;
    bool listed = false;
    for (const auto& c : kCases) listed = listed || e.path().filename() == c.file;
    INFO(e.path().string());
    CHECK(listed);
  }
  CHECK(files == std::size(kCases));
}
