// Headers specialized to a scene (effects:, fixed:, outputs:) against the full model with the
// disabled effects' coefficients set to zero and the fixed parameters set to their values: the
// same right-hand side at random states and the same trajectory, for every shipped scene; and
// what the specialization leaves out is absent from the emitted text.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <sstream>

#include "driver/pipeline.hpp"
#include "run/integrate.hpp"
#include "run/session.hpp"
#include "support.hpp"

using namespace maggi::run;
using namespace maggi::run::test;
namespace fs = std::filesystem;
using maggi::Diagnostics;
using maggi::format;

namespace {

// What sets each effect to zero in the full model: its coefficients (parameters or inputs).
// Every effect a shipped scene disables must be here, or the test fails (a new scene needs it).
const std::map<std::pair<std::string, std::string>, std::map<std::string, double>> kZeroed = {
    {{"diff_drive", "drive"}, {{"tau_R", 0}, {"tau_L", 0}}},
    {{"diff_drive", "rolling_resistance"}, {{"Crr", 0}}},
    {{"diff_drive", "drag"}, {{"CdA", 0}}},
    {{"diff_drive", "slope"}, {{"alpha", 0}}},
    {{"sled", "push"}, {{"X", 0}, {"Y", 0}, {"M", 0}}},
    {{"sled_spring", "push"}, {{"X", 0}, {"Y", 0}, {"M", 0}}},
    {{"sled_spring", "spring"}, {{"k", 0}, {"c", 0}}},
};

std::vector<std::string> shipped_scenes() {
  std::vector<std::string> v;
  for (const auto& e : fs::directory_iterator(source_path("models/scenes")))
    if (e.path().extension() == ".yaml") v.push_back("models/scenes/" + e.path().filename().string());
  std::sort(v.begin(), v.end());
  return v;
}

std::string read(const std::string& p) {
  std::ifstream in(p);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The identifiers of C++ text outside comments and string literals.
std::set<std::string> code_identifiers(const std::string& text) {
  std::set<std::string> out;
  for (std::size_t i = 0; i < text.size();) {
    const char c = text[i];
    if (c == '/' && i + 1 < text.size() && text[i + 1] == '/') {
      i = text.find('\n', i);
      if (i == std::string::npos) break;
    } else if (c == '/' && i + 1 < text.size() && text[i + 1] == '*') {
      i = text.find("*/", i);
      if (i == std::string::npos) break;
      i += 2;
    } else if (c == '"') {
      for (++i; i < text.size() && text[i] != '"'; ++i)
        if (text[i] == '\\') ++i;
      ++i;
    } else if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
      std::size_t j = i;
      while (j < text.size() && (std::isalnum(static_cast<unsigned char>(text[j])) || text[j] == '_')) ++j;
      out.insert(text.substr(i, j - i));
      i = j;
    } else if (std::isdigit(static_cast<unsigned char>(c))) {  // 1e-3, 0.5L: not identifiers
      while (i < text.size() && (std::isalnum(static_cast<unsigned char>(text[i])) || text[i] == '.')) ++i;
    } else {
      ++i;
    }
  }
  return out;
}

// The identifiers of the model-specific part of an emitted header: from its declarations on (the
// numeric helpers before them are the same text for every model, with locals such as d and M).
std::set<std::string> model_identifiers(const std::string& header) {
  const auto at = header.find("// Parameters with the model's defaults");
  REQUIRE(at != std::string::npos);
  return code_identifiers(header.substr(at));
}

// One shipped scene: its specialized model and the full one, and how to map values between them.
struct Pair {
  Scene scene;
  maggi::Specialization sp;
  std::string model_rel, header_spec, header_full;
  std::shared_ptr<const CompiledModel> spec, full;

  // The full model's parameters and inputs for the specialized ones: same names, same values;
  // fixed ones at their scene value, the disabled effects' coefficients at zero, the rest (used
  // only by disabled effects, multiplied by a zero coefficient) at the model's defaults.
  void to_full(const std::vector<double>& ps, const std::vector<double>& us, std::vector<double>& pf,
               std::vector<double>& uf) const {
    pf = full->default_parameters;
    uf = full->default_inputs;
    for (std::size_t i = 0; i < ps.size(); ++i) pf[std::size_t(full->index_of_parameter(spec->parameter_names[i]))] = ps[i];
    for (std::size_t i = 0; i < us.size(); ++i) uf[std::size_t(full->index_of_input(spec->input_names[i]))] = us[i];
    for (const auto& f : sp.folded) pf[std::size_t(full->index_of_parameter(f.name))] = std::stod(f.text);
    for (const auto& e : sp.disabled) {
      const auto it = kZeroed.find({full->name, e});
      INFO("scene " << scene.path << " disables " << e << " of " << full->name
                    << ": add its coefficients to kZeroed");
      REQUIRE(it != kZeroed.end());
      for (const auto& [name, value] : it->second) {
        if (const int i = full->index_of_parameter(name); i >= 0) pf[std::size_t(i)] = value;
        else uf[std::size_t(full->index_of_input(name))] = value;
      }
    }
  }
};

Pair load_pair(const std::string& scene_rel) {
  Pair pr;
  Diagnostics diags;
  auto sc = load_scene(source_path(scene_rel), diags);
  INFO(format(diags));
  REQUIRE(sc);
  auto sp = scene_specialization(*sc, diags);
  REQUIRE(sp);
  pr.scene = *sc;
  pr.sp = *sp;
  pr.model_rel = fs::path(sc->model_path).lexically_relative(MAGGI_SOURCE_DIR).string();
  maggi::HeaderOptions full_options, spec_options;
  full_options.formulation = spec_options.formulation = sc->formulation;
  spec_options.scene = sc->request;
  std::string error;
  pr.header_spec = *memoized_model_header(sc->model_path, spec_options, default_cache_dir(), &error);
  pr.header_full = *memoized_model_header(sc->model_path, full_options, default_cache_dir(), &error);
  pr.spec = emitted_model(pr.model_rel, spec_options);
  pr.full = emitted_model(pr.model_rel, full_options);
  return pr;
}

}  // namespace

TEST_CASE("every shipped scene's specialized rhs equals the full model's with the disabled effects zeroed",
          "[specialization]") {
  for (const auto& rel : shipped_scenes()) {
    DYNAMIC_SECTION(rel) {
      const Pair pr = load_pair(rel);
      const CompiledModel& S = *pr.spec;
      const CompiledModel& F = *pr.full;
      REQUIRE(S.state_names == F.state_names);
      const Problem pb = bound_scene(rel, pr.spec);  // the scene's own values, the base of the draws
      std::mt19937 rng(7);
      std::uniform_real_distribution<double> U(-1, 1), scale(0.8, 1.25);
      double worst = 0;
      for (int trial = 0; trial < 200; ++trial) {
        std::vector<double> x(std::size_t(S.n_state)), ps = pb.p, us(std::size_t(S.n_inputs)), pf, uf;
        // around the scene's own initial state: the region it runs in, away from the singular
        // sets of its formulation (where 1/cos(theta) and the like would amplify the rounding)
        for (std::size_t i = 0; i < x.size(); ++i) x[i] = pb.x0[i] + 0.5 * U(rng);
        for (auto& p : ps) p *= scale(rng);  // positive values stay positive (masses, lengths)
        for (auto& u : us) u = U(rng);
        pr.to_full(ps, us, pf, uf);
        std::vector<double> a(x.size()), b(x.size());
        S.f64.rhs(0.7, x.data(), ps.data(), us.data(), a.data());
        F.f64.rhs(0.7, x.data(), pf.data(), uf.data(), b.data());
        double norm = 0, diff = 0;
        for (std::size_t i = 0; i < x.size(); ++i) norm = std::max(norm, std::abs(b[i])), diff = std::max(diff, std::abs(a[i] - b[i]));
        worst = std::max(worst, diff / norm);
        // The disabled terms are exact zeros in the full code (0 * finite = 0, v + 0 = v), so
        // only the common-subexpression grouping of the remaining ~30-200 operations differs:
        // each rounding is 1.1e-16 of an intermediate no larger than a few times the vector's
        // norm, and the two sides differ by a few such roundings (observed <= 9e-16; up to 5e-15
        // when the draws go far out, where the stiff scene's k phi and c w are 1e4 times the
        // result). 1e-13 relative to the vector's norm leaves a margin of 20 and still catches
        // any missing or extra term (they are O(1e-3) of the norm and larger here).
        INFO("trial " << trial);
        CHECK(diff <= 1e-13 * norm);
      }
      INFO("largest relative difference " << worst);
      CHECK(worst < 1e-13);
    }
  }
}

TEST_CASE("every shipped scene's specialized trajectory equals the full model's", "[specialization]") {
  for (const auto& rel : shipped_scenes()) {
    DYNAMIC_SECTION(rel) {
      const Pair pr = load_pair(rel);
      Scene sc;
      const Problem ps = bound_scene(rel, pr.spec, &sc);
      Problem pf = ps;
      pf.model = pr.full;
      std::vector<double> u0 = ps.u;
      pr.to_full(ps.p, ps.u, pf.p, pf.u);
      // inputs that depend on t: the same functions, at the full model's input indices
      pf.time_inputs.clear();
      for (const auto& [i, f] : ps.time_inputs)
        pf.time_inputs.emplace_back(pr.full->index_of_input(pr.spec->input_names[std::size_t(i)]), f);
      const RunSettings rs = RunSettings::from(sc.integrator);
      Trajectory<double> ts, tf;
      integrate(ps, rs, ts);
      integrate(pf, rs, tf);
      REQUIRE(ts.t.size() == tf.t.size());
      double worst = 0;
      for (std::size_t k = 0; k < ts.t.size(); ++k)
        for (int i = 0; i < ts.n_state; ++i) {
          const double a = ts.row(k)[i], b = tf.row(k)[i];
          worst = std::max(worst, std::abs(a - b) / (1 + std::abs(b)));
        }
      // The right-hand sides agree to rounding (above), so both runs follow the same solution;
      // they differ by no more than the global errors they are allowed: about rtol per unit of
      // time each (a step-size choice flipped by a rounding difference changes the local errors,
      // not the solution), and ten times that bounds the two with room for error growth.
      // Observed: 0 .. 8e-14 on the 10-50 s scenes, 2.4e-9 and 3.0e-9 over the 10^4 s of
      // sled_long and rolling_disk_long (rtol 1e-12: bound 1e-7). A real difference in the
      // dynamics is 1e-3 and more.
      const double bound = 10 * sc.integrator.rtol * std::max(1.0, sc.t_end - sc.t_start);
      INFO("largest difference relative to 1 + |x|: " << worst << ", bound " << bound);
      CHECK(worst <= bound);
    }
  }
}

TEST_CASE("a specialized header has no symbol of a disabled effect or a folded parameter", "[specialization]") {
  for (const auto& rel : shipped_scenes()) {
    DYNAMIC_SECTION(rel) {
      const Pair pr = load_pair(rel);
      std::vector<std::string> absent;
      for (const auto& f : pr.sp.folded) absent.push_back(f.name);
      absent.insert(absent.end(), pr.sp.dropped_parameters.begin(), pr.sp.dropped_parameters.end());
      absent.insert(absent.end(), pr.sp.dropped_inputs.begin(), pr.sp.dropped_inputs.end());
      const auto spec_ids = model_identifiers(pr.header_spec), full_ids = model_identifiers(pr.header_full);
      for (const auto& name : absent) {
        INFO(name);
        CHECK(full_ids.count(name) == 1);  // the full model has it: the check below means something
        CHECK(spec_ids.count(name) == 0);
      }
      // the header says what it was specialized for, in its top comment
      CHECK(pr.header_spec.find("// Specialized for scene " + pr.scene.path) != std::string::npos);
      for (const auto& e : pr.sp.disabled) CHECK(pr.header_spec.find(e) < pr.header_spec.find("#pragma once"));
    }
  }
  // the flat scene leaves out the symbols of rolling resistance, drag and slope, and d (fixed to 0)
  const Pair flat = load_pair("models/scenes/diff_drive_flat.yaml");
  CHECK(flat.sp.disabled == std::vector<std::string>{"rolling_resistance", "drag", "slope"});
  CHECK(flat.sp.dropped_parameters == std::vector<std::string>{"g", "alpha", "Crr", "we", "rho", "CdA", "ve"});
  REQUIRE(flat.sp.folded.size() == 1);
  CHECK(flat.sp.folded[0].name == "d");
  CHECK(flat.spec->parameter_names == std::vector<std::string>{"mc", "Ic", "mw", "Ja", "Jd", "r", "b"});
}

TEST_CASE("outputs: a scene without reactions, energy or residuals gets no such functions", "[specialization]") {
  const Pair flat = load_pair("models/scenes/diff_drive_flat.yaml");
  const Pair full = load_pair("models/scenes/diff_drive_full.yaml");
  const auto flat_ids = code_identifiers(flat.header_spec), full_ids = code_identifiers(full.header_spec);
  for (const char* fn : {"reactions", "kinetic_energy", "potential_energy", "constraint_residuals", "position_residuals"}) {
    INFO(fn);
    CHECK(flat_ids.count(fn) == 0);
    CHECK(full_ids.count(fn) == 1);
  }
  // the shim finds them absent: no entry points, and a scene asking for them is refused
  CHECK(flat.spec->f64.reactions == nullptr);
  CHECK(flat.spec->f80.reactions == nullptr);
  CHECK(flat.spec->f64.kinetic_energy == nullptr);
  CHECK(flat.spec->f64.constraint_residuals == nullptr);
  CHECK(full.spec->f64.reactions != nullptr);
  CHECK(full.spec->f64.kinetic_energy != nullptr);
  Diagnostics diags;
  auto sc = load_scene(source_path("models/scenes/diff_drive_full.yaml"), diags);
  REQUIRE(sc);
  CHECK_FALSE(bind_scene(*sc, flat.spec, diags));
  const std::string errors = format(diags);
  INFO(errors);
  CHECK(errors.find("diff_drive_full.yaml:14:1: error: the scene asks for reactions but the model's header has no "
                    "reactions function") != std::string::npos);
  CHECK(errors.find("asks for energy") != std::string::npos);
  CHECK(errors.find("asks for residuals") != std::string::npos);
}

TEST_CASE("a scene's outputs that need a disabled effect, and values for dropped names, are warnings",
          "[specialization]") {
  const std::string rel = "tests/run/fixtures/energy_without_slope.yaml";
  Diagnostics diags;
  auto sc = load_scene(source_path(rel), diags);
  REQUIRE(sc);
  auto sp = scene_specialization(*sc, diags);
  REQUIRE(sp);
  maggi::HeaderOptions options;
  options.scene = sc->request;
  auto model = emitted_model("models/diff_drive.yaml", options);
  CHECK(bind_scene(*sc, model, diags, &*sp));
  const std::string text = format(diags);
  INFO(text);
  CHECK_FALSE(diags.has_errors());
  CHECK(text.find(source_path(rel) + ":4:1: warning: the scene asks for energy but disables 'slope': its potential "
                                     "energy is left out") != std::string::npos);
  CHECK(text.find(source_path(rel) + ":6:14: warning: parameter 'alpha' is used only by effects this scene "
                                     "disables") != std::string::npos);
}

TEST_CASE("maggi-gen MODEL --scene SCENE -o FILE writes the specialized header", "[specialization]") {
  const fs::path out = fs::path(MAGGI_TEST_CACHE_DIR).parent_path() / "flat.hpp";
  fs::remove(out);
  maggi::Options opt;
  opt.model = source_path("models/diff_drive.yaml");
  opt.scene = source_path("models/scenes/diff_drive_flat.yaml");
  opt.output = out.string();
  opt.quiet = true;
  std::ostringstream summary;
  maggi::Diagnostics diags;
  REQUIRE(maggi::run_pipeline(opt, summary, diags) == maggi::kOk);
  INFO(format(diags));
  CHECK(diags.empty());
  const std::string text = read(out.string());
  CHECK(text.find("//   effects enabled: drive\n//   effects disabled (compiled out): rolling_resistance, drag, slope\n"
                  "//   outputs: state (not emitted: reactions, energy, residuals)\n//   folded parameters: d = 0\n") !=
        std::string::npos);
  CHECK(code_identifiers(text).count("reactions") == 0);
  // a scene for another model is said
  opt.scene = source_path("models/scenes/sled_free.yaml");
  maggi::Diagnostics other;
  maggi::run_pipeline(opt, summary, other);
  CHECK(format(other).find("warning: the scene is for model") != std::string::npos);
}
