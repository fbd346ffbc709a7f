// Issue 15, items 4 and 5: what `auto` chose and why, initial: in another formulation's names, no
// hint to undo a forced formulation, the rows up to a failed integration, --set without a
// recompile, constant expressions as parameter defaults and fixed: values.
#include <fmt/format.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "driver/pipeline.hpp"
#include "run/commands.hpp"
#include "run/session.hpp"
#include "support.hpp"

using namespace maggi::run::test;
namespace fs = std::filesystem;

namespace {

fs::path out_dir() {
  const fs::path d = fs::path(MAGGI_TEST_CACHE_DIR).parent_path() / "user-facing";
  fs::create_directories(d);
  return d;
}

// A scene file in out_dir() for a model of the repository (absolute path), with `body` appended.
std::string scene_file(const std::string& name, const std::string& model, const std::string& body) {
  const fs::path p = out_dir() / name;
  std::ofstream(p) << "model: " << source_path(model) << "\n" << body;
  return p.string();
}

std::vector<std::string> lines_of(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::string> v;
  for (std::string line; std::getline(in, line);) v.push_back(line);
  return v;
}

// simulate_main with std::cerr captured (the notes, warnings and hints)
int simulate(std::vector<std::string> args, std::string* err = nullptr) {
  args.insert(args.begin(), "simulate");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::ostringstream captured;
  auto* old = std::cerr.rdbuf(captured.rdbuf());
  const int rc = maggi::run::simulate_main(int(args.size()), argv.data());
  std::cerr.rdbuf(old);
  if (err) *err = captured.str();
  return rc;
}

const std::string kTurning =  // sled_dependent turning through cos(phi) = 0 at t = 0.25
    "initial: {x: 0, y: 0, phi: 0}\n"
    "velocities: {\"x'\": 1.0, \"y'\": 0.0, \"phi'\": 6.283185307179586}\n"
    "t_end: 1\noutput_interval: 0.01\n"
    "integrator: {method: rkf78, rtol: 1e-12, atol: 1e-12}\n";

}  // namespace

TEST_CASE("auto says in the CSV which formulation it chose and why; a forced one gets no hint to undo it",
          "[user_facing]") {
  const fs::path csv = out_dir() / "auto.csv";
  std::string err;
  REQUIRE(
      simulate({scene_file("auto.yaml", "models/sled_dependent.yaml", kTurning), "-o", csv.string(), "-q"},
               &err) == 0);
  const auto lines = lines_of(csv);
  REQUIRE(lines.size() > 3);
  CHECK(lines[1].rfind("# formulation null_space (auto: the model's hadamard form divides by cos(phi)", 0) ==
        0);
  CHECK(lines[1].find("zero at phi = ") != std::string::npos);

  // forced into the Hadamard form, which cannot pass cos(phi) = 0: a note, and no hint to remove the line
  const fs::path forced = out_dir() / "forced.csv";
  fs::remove(forced);
  CHECK(simulate({scene_file("forced.yaml", "models/sled_dependent.yaml", kTurning + "formulation: maggi\n"),
                  "-o", forced.string()},
                 &err) == maggi::run::kIntegrationFailed);
  INFO(err);
  CHECK(err.find("note: the hadamard formulation") != std::string::npos);
  CHECK(err.find("remove") == std::string::npos);
  CHECK(err.find("hint: formulation: null_space has none") == std::string::npos);

  // ... and the rows up to the failure are in the CSV, which says so
  const auto rows = lines_of(forced);
  REQUIRE(rows.size() > 5);
  CHECK(rows[1] == "# formulation hadamard (asked for)");
  CHECK(rows[3].rfind("# integration failed: the trajectory crossed the singular set", 0) == 0);
  CHECK(rows[4].rfind("t,x,y,phi,x_dot,phi_dot", 0) == 0);
  // phi = 2 pi t reaches pi/2 at t = 0.25; the run stops at the first output time where the monitor
  // sees the pivot's sign change, and the CSV holds the rows before that one, as the note says
  const auto fail_at = err.find("at t = ");
  REQUIRE(fail_at != std::string::npos);
  const double t_fail = std::stod(err.substr(fail_at + 7));
  CHECK(t_fail >= 0.25);
  const std::size_t kept = rows.size() - 5;
  CHECK(std::abs(std::stod(rows.back()) - (t_fail - 0.01)) < 1e-12);  // the output before the failure
  CHECK(kept == std::size_t(std::lround(t_fail / 0.01)));
  CHECK(err.find(fmt::format("wrote the {} rows up to the failure (t = 0 .. {:g})", kept, t_fail - 0.01)) !=
        std::string::npos);
}

TEST_CASE(
    "initial: takes the model's own speeds in the null space and the null space's names in Maggi's form",
    "[user_facing]") {
  int code = -1;
  // sled's quasi-velocities v = cos(phi) x' + sin(phi) y', w = phi' in the null space (state x, y, phi, q')
  maggi::run::SessionRequest req;
  req.scene_path = scene_file("own_speeds.yaml", "models/sled.yaml",
                              "formulation: null_space\ninitial: {x: 0, y: 0, phi: 0.3, v: 0.5, w: 2}\n"
                              "outputs: [state, residuals]\nt_end: 1\noutput_interval: 0.5\n");
  auto s = maggi::run::open_session(req, &code);
  REQUIRE(s);
  REQUIRE(s->problem.model->formulation_kind == "null_space");
  const auto& x0 = s->problem.x0;
  // a least-squares solve of a 3 x 3 system with condition number 1: to rounding (1e-14)
  CHECK(std::abs(x0[3] - 0.5 * std::cos(0.3)) < 1e-14);
  CHECK(std::abs(x0[4] - 0.5 * std::sin(0.3)) < 1e-14);
  CHECK(std::abs(x0[5] - 2.0) < 1e-14);

  // the null space's names x_dot, y_dot, phi_dot in Maggi's quasi-velocity form: v and w from them
  req.scene_path =
      scene_file("rates.yaml", "models/sled.yaml",
                 "formulation: maggi\ninitial: {x: 0, y: 0, phi: 0.3, x_dot: 0.6, y_dot: 0.18557, "
                 "phi_dot: 2}\noutputs: [state, residuals]\nt_end: 1\noutput_interval: 0.5\n");
  // y_dot off tan(0.3) x_dot by 3e-5: the blade's constraint is violated far outside the 1e-9 check
  s = maggi::run::open_session(req, &code);
  CHECK_FALSE(s);
  CHECK(code == maggi::run::kBadInput);
  req.scene_path = scene_file("rates.yaml", "models/sled.yaml",
                              "formulation: maggi\ninitial: {x: 0, y: 0, phi: 0.3, x_dot: 0.6, y_dot: "
                              "0.18560174976577395, phi_dot: 2}\noutputs: [state, residuals]\nt_end: 1\noutput_interval: 0.5\n");
  s = maggi::run::open_session(req, &code);
  REQUIRE(s);
  CHECK(s->problem.model->formulation_kind == "maggi");
  CHECK(std::abs(s->problem.x0[3] - 0.6 / std::cos(0.3)) <
        1e-12);  // v = x'/cos(phi), y' = tan(phi) x' to rounding
  CHECK(std::abs(s->problem.x0[4] - 2.0) < 1e-14);
  // too few rates to determine the speeds (phi' missing): an error, not a guess
  req.scene_path = scene_file("rates_short.yaml", "models/sled.yaml",
                              "formulation: maggi\ninitial: {x: 0, y: 0, phi: 0.3, x_dot: 0.6}\n"
                              "t_end: 1\noutput_interval: 0.5\n");
  CHECK_FALSE(maggi::run::open_session(req, &code));
}

TEST_CASE("simulate --set overrides parameters and initial values and reuses the compiled object",
          "[user_facing]") {
  int code = -1;
  maggi::run::SessionRequest req;
  req.scene_path = source_path("models/scenes/sled_free.yaml");
  // compiled, waited for: with auto the first session could still be on the tape evaluator while
  // the background compile runs, and whether the second found the object would depend on timing
  req.backend = "compiled";
  auto first = maggi::run::open_session(req, &code);
  REQUIRE(first);
  req.settings = {"I=0.5", "v=pi/10", "w=2*0.75"};
  auto s = maggi::run::open_session(req, &code);
  REQUIRE(s);
  CHECK(s->build.cache_hit);  // the same shared object: no recompile
  CHECK(s->build.directory == first->build.directory);
  const auto& m = *s->problem.model;
  CHECK(s->problem.p[std::size_t(m.index_of_parameter("I"))] == 0.5);
  CHECK(s->problem.x0[3] == M_PI / 10);
  CHECK(s->problem.x0[4] == 1.5);
  CHECK(s->problem.p[std::size_t(m.index_of_parameter("m"))] == 1.0);  // the others as the scene says

  // the CSV's first row and comment follow the settings
  const fs::path csv = out_dir() / "set.csv";
  REQUIRE(simulate({req.scene_path, "--set", "I=0.5", "--set", "v=pi/10", "-o", csv.string(), "-q", "--t-end",
                    "0.2"}) == 0);
  const auto lines = lines_of(csv);
  CHECK(std::find(lines.begin(), lines.end(), "# --set I=0.5") != lines.end());
  // an unknown name, a malformed item, a time-dependent value: errors
  CHECK(simulate({req.scene_path, "--set", "nope=1", "-q"}) == maggi::run::kBadInput);
  CHECK(simulate({req.scene_path, "--set", "I", "-q"}) == maggi::run::kUsage);
  CHECK(simulate({req.scene_path, "--set", "I=2*t", "-q"}) == maggi::run::kUsage);
  CHECK(simulate({req.scene_path, "--version"}) == 0);
}

TEST_CASE("--set cannot change a parameter the scene folds into the code", "[user_facing]") {
  std::string err;
  CHECK(simulate({source_path("models/scenes/diff_drive_flat.yaml"), "--set", "d=0.1", "-q"}, &err) ==
        maggi::run::kUsage);
  CHECK(err.find("folded into the generated code") != std::string::npos);
}

TEST_CASE("parameter defaults and fixed: values may be constant expressions, exact in long double",
          "[user_facing]") {
  // the sled with constant expressions as defaults
  const fs::path model = out_dir() / "sled_expr.yaml";
  const auto sled_with = [&](const std::string& parameters) {
    std::ofstream(model)
        << "name: sled_expr\ncoordinates: [x, y, phi]\nparameters: " << parameters << "\n"
        << "kinetic_energy: \"m/2*(x'^2 + y'^2) + I/2*phi'^2 + m*s*phi'*(y'*cos(phi) - x'*sin(phi))\"\n"
        << "constraints: [\"-sin(phi)*x' + cos(phi)*y'\"]\n"
        << "quasi_velocities: {v: \"cos(phi)*x' + sin(phi)*y'\", w: \"phi'\"}\n";
  };
  sled_with("{m: 9.81*2, I: pi/10, s: \"sqrt(2)/2\", c: 1}");
  maggi::Diagnostics diags;
  auto header = maggi::emit_header_for(model.string(), diags);
  INFO(maggi::format(diags));
  REQUIRE(header);
  const auto literal = [&](const std::string& name) {
    const std::string key = "Scalar " + name + " = static_cast<Scalar>(";
    const auto at = header->find(key);
    REQUIRE(at != std::string::npos);
    const auto start = at + key.size();
    return header->substr(start, header->find(')', start) - start);
  };
  CHECK(literal("m") == "19.62L");
  // The literals must be the correctly rounded long double values: compare with long double
  // literals of 36 digits (more than long double's 21 needed for a correct rounding).
  CHECK(std::strtold(literal("I").c_str(), nullptr) == 0.314159265358979323846264338327950288L);
  CHECK(std::strtold(literal("s").c_str(), nullptr) == 0.707106781186547524400844362104849039L);
  CHECK(literal("c") == "1.0L");

  // a scene folding I = pi/10 exactly (the symbolic pi in the code, not a rounded number)
  const fs::path scene = out_dir() / "sled_expr_scene.yaml";
  std::ofstream(scene) << "model: sled_expr.yaml\nfixed: {I: pi/10, c: 9.81*0}\n";
  auto request = maggi::load_scene_request(scene.string(), diags);
  REQUIRE(request);
  maggi::HeaderOptions options;
  options.scene = *request;
  auto folded = maggi::emit_header_for(model.string(), diags, options);
  INFO(maggi::format(diags));
  REQUIRE(folded);
  CHECK(folded->find("//   folded parameters: I = pi/10, c = 9.81*0") != std::string::npos);
  CHECK(folded->find("3.141592653589793238462643383279502884L") != std::string::npos);

  // not a constant: errors at the value, as before
  sled_with("{m: 2*x, I: 0.4, s: 0.25}");
  maggi::Diagnostics bad;
  CHECK_FALSE(maggi::emit_header_for(model.string(), bad));
  CHECK(maggi::format(bad).find("the default value of parameter 'm' is not a constant") != std::string::npos);
  std::ofstream(scene) << "model: sled_expr.yaml\nfixed: {I: x/2}\n";
  maggi::Diagnostics bad_scene;
  CHECK_FALSE(maggi::load_scene_request(scene.string(), bad_scene));
  CHECK(maggi::format(bad_scene).find("the fixed value of 'I' must be a constant") != std::string::npos);
}
