#include "run/scene.hpp"

#include "run/free_sled.hpp"
#include "run/singular_monitor.hpp"

#include "parse/limits.hpp"
#include "parse/detail/yaml_message.hpp"
#include "parse/detail/yaml_number.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>

#include <Eigen/Dense>
#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

namespace maggi::run {

namespace fs = std::filesystem;

const char* name_of(Method m) {
  switch (m) {
    case Method::rk4: return "rk4";
    case Method::dopri5: return "dopri5";
    case Method::rkf78: return "rkf78";
    case Method::bulirsch_stoer: return "bulirsch_stoer";
    case Method::rosenbrock4: return "rosenbrock4";
    case Method::cvode_adams: return "cvode_adams";
    case Method::cvode_bdf: return "cvode_bdf";
  }
  return "?";
}

std::optional<Method> method_from_name(const std::string& name) {
  for (Method m : kAllMethods)
    if (name == name_of(m)) return m;
  return std::nullopt;
}

int order_of(Method m) {
  switch (m) {
    case Method::rk4: return 4;
    case Method::dopri5: return 5;
    case Method::rkf78: return 8;
    case Method::bulirsch_stoer: return 0;
    case Method::rosenbrock4: return 4;
    case Method::cvode_adams: return 0;
    case Method::cvode_bdf: return 0;
  }
  return 0;
}

namespace {

std::string join(const std::vector<std::string>& v, const char* sep = ", ") {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : sep) + x;
  return s;
}

std::string method_list() {
  std::vector<std::string> v;
  for (Method m : kAllMethods) v.emplace_back(name_of(m));
  return join(v);
}

// Reads one YAML document into a Scene, collecting every error it can find.
class SceneReader {
 public:
  SceneReader(const std::string& path, Diagnostics& diags, ScenePurpose purpose)
      : path_(path), diags_(diags), purpose_(purpose) {}

  std::optional<Scene> read() {
    const auto loaded = maggi::detail::load_scene_yaml(path_, diags_);
    if (!loaded) return std::nullopt;
    YAML::Node root = *loaded;  // non-const: a missing key reads as undefined, not a zombie
    Scene sc;
    sc.path = path_;
    sc.purpose = purpose_;
    sc.at = {path_, 1, 1};
    if (!root.IsMap()) {
      error(at(root), "a scene must be a YAML mapping (model:, parameters:, initial:, t_end:, ...)",
            "see models/scenes/sled_free.yaml");
      return std::nullopt;
    }
    const std::size_t before = diags_.all().size();
    read_scene_request(root, path_, sc.request, diags_);
    sc.outputs = sc.request.outputs;
    bool have_model = false, have_t_end = false, have_interval = false;
    for (const auto& kv : root) {
      const std::string key = kv.first.Scalar();
      const YAML::Node& v = kv.second;
      if (key == "model") {
        have_model = true;
        read_model(v, sc);
      } else if (key == "description") {
      } else if (key == "parameters") {
        read_values(v, sc.parameters, "parameters");
      } else if (key == "inputs") {
        read_inputs(v, sc.inputs);
      } else if (key == "initial") {
        sc.initial_at = at(kv.first);
        read_values(v, sc.initial, "initial");
      } else if (key == "velocities") {
        sc.velocities_at = at(kv.first);
        read_values(v, sc.velocities, "velocities");
      } else if (key == "t_start") {
        number(v, sc.t_start);
      } else if (key == "t_end") {
        sc.t_end_at = at(v);
        have_t_end = number(v, sc.t_end);
      } else if (key == "output_interval") {
        sc.output_interval_at = at(v);
        have_interval = number(v, sc.output_interval);
        if (have_interval && !(sc.output_interval > 0))
          error(at(v), "output_interval must be positive", "e.g. output_interval: 0.1");
      } else if (key == "outputs" || key == "effects" || key == "fixed") {
        // read above, by read_scene_request
      } else if (key == "integrator") {
        sc.integrator_at = at(kv.first);
        read_integrator(v, sc.integrator);
      } else if (key == "analytic") {
        sc.analytic_at = at(v);
        sc.analytic = v.Scalar();
        if (sc.analytic != "free_sled")
          error(at(v), "unknown analytic solution '" + sc.analytic + "'",
                "the one known closed form is 'free_sled' (the force-free Chaplygin sleigh)");
      } else if (key == "work_precision") {
        read_work_precision(v, sc.work_precision);
      } else if (key == "formulation") {
        sc.formulation_at = at(v);
        if (!v.IsScalar() || (v.Scalar() != "auto" && v.Scalar() != "maggi" && v.Scalar() != "null_space"))
          error(at(v), "formulation must be auto, maggi or null_space",
                "auto picks null_space where the model's own formulation has a singular set");
        else
          sc.formulation = v.Scalar();
      } else if (key == "stabilization") {
        read_stabilization(v, sc.stabilization);
      } else if (key == "operating_point") {
        read_operating_point(kv.first, v, sc);
      } else if (key == "sweep") {
        // read by maggi-gen sweep (run/sweep.hpp, read_sweep); other commands run the scene as it is
      } else {
        error(at(kv.first), "unknown key '" + key + "' in scene",
              "scene keys: model, description, effects, fixed, parameters, inputs, initial, velocities, "
              "t_start, t_end, output_interval, outputs, integrator, analytic, work_precision, formulation, "
              "stabilization, operating_point, sweep");
      }
    }
    for (const auto& f : sc.request.fixed)
      for (const auto& p : sc.parameters)
        if (p.name == f.name)
          error(p.at, fmt::format("parameter '{}' is fixed by this scene and cannot also be set", p.name),
                fmt::format("fixed: (line {}) folds it into the generated code; give it in one place", f.at.line));
    if (!have_model)
      error(sc.at, "the scene names no model", "add model: PATH (relative to the scene file)");
    if (purpose_ == ScenePurpose::linearize) {
      // no time span needed; the operating point becomes the bound state (missing values 0)
      if (!have_t_end) sc.t_end = sc.t_start + 1, have_t_end = true;
      if (!have_interval) sc.output_interval = sc.t_end - sc.t_start, have_interval = true;
      if (sc.operating_point) {
        auto& op = *sc.operating_point;
        sc.initial = op.coordinates;  // it replaces initial: (a scene may serve simulate too)
        sc.initial.insert(sc.initial.end(), op.speeds.begin(), op.speeds.end());
        sc.velocities = op.velocities;
        sc.initial_at = sc.velocities_at = op.at;
        for (const auto& in : op.inputs) {
          std::erase_if(sc.inputs, [&](const InputSpec& s) { return s.name == in.name; });
          sc.inputs.push_back({in.name, TimeFunction::constant(in.value), in.at});
        }
      } else if (sc.initial.empty() && sc.velocities.empty()) {
        error(sc.at, "the scene has no operating point",
              "add operating_point: {coordinates: {...}, speeds: {...}} (see src/run/README.md, Linearize)");
      }
    }
    if (!have_t_end) error(sc.at, "the scene has no end time", "add t_end: NUMBER");
    if (!have_interval)
      error(sc.at, "the scene has no output interval", "add output_interval: NUMBER");
    if (have_t_end && !(sc.t_end > sc.t_start))
      error(at(root["t_end"]), fmt::format("t_end ({}) must be after t_start ({})", sc.t_end, sc.t_start),
            "t_end is the time the run ends; t_start (default 0) the time it starts");
    if (sc.integrator.method == Method::rk4 && !(sc.integrator.step > 0))
      error(sc.integrator_at.line ? sc.integrator_at : sc.at,
            "rk4 is a fixed-step method and needs a step size", "add step: NUMBER under integrator:");
    if (diags_.all().size() != before) return std::nullopt;
    return sc;
  }

 private:
  SourceLoc at(const YAML::Node& n) const { return detail::yaml_loc(path_, n); }
  void error(SourceLoc where, std::string msg, std::string hint) {
    diags_.error(std::move(where), std::move(msg), std::move(hint));
  }

  bool parse_number(const YAML::Node& n, double& out) const {
    const auto d = detail::yaml_decimal(n);
    if (d) out = *d;
    return d && std::isfinite(*d);
  }
  bool number(const YAML::Node& n, double& out) {
    if (parse_number(n, out)) return true;
    error(at(n), "expected a number, got '" + (n.IsScalar() ? n.Scalar() : std::string("a collection")) + "'",
          "write a decimal number such as 0.25 or 1e-8");
    return false;
  }
  bool integer(const YAML::Node& n, long& out) {
    double d = 0;
    if (parse_number(n, d) && d == std::floor(d) && d >= 0 && d < 1e15) {
      out = long(d);
      return true;
    }
    error(at(n), "expected a non-negative whole number", "e.g. max_steps: 1000000");
    return false;
  }
  bool map(const YAML::Node& n, const char* what, const char* example) {
    if (n.IsMap()) return true;
    if (n.IsNull()) return false;  // empty section: nothing given
    error(at(n), std::string(what) + " must be a mapping", std::string("e.g. ") + example);
    return false;
  }

  void read_model(const YAML::Node& v, Scene& sc) {
    sc.model_at = at(v);
    if (!v.IsScalar() || v.Scalar().empty()) {
      error(at(v), "model must be a path to a model file", "e.g. model: ../sled.yaml");
      return;
    }
    const fs::path p = fs::path(path_).parent_path() / v.Scalar();
    sc.model_path = p.lexically_normal().string();
    std::error_code ec;
    const auto st = fs::status(p, ec);
    if (!fs::exists(st))
      error(at(v), "unknown model '" + v.Scalar() + "': no such file " + sc.model_path,
            "the model path is relative to the scene file's folder");
    else if (fs::is_directory(st))
      error(at(v), "model '" + v.Scalar() + "' is a folder, not a model file: " + sc.model_path,
            "name the model's YAML file, e.g. model: ../sled.yaml");
    else if (!fs::is_regular_file(st))
      error(at(v), "model '" + v.Scalar() + "' is not a regular file: " + sc.model_path,
            "name the model's YAML file, e.g. model: ../sled.yaml");
  }

  // stabilization: none | baumgarte | projection, or {method: baumgarte, alpha: 50}
  void read_stabilization(const YAML::Node& v, StabilizationSpec& st) {
    st.at = at(v);
    const char* hint = "stabilization: none, baumgarte, projection, or {method: baumgarte, alpha: 50}";
    const auto method = [&](const YAML::Node& n) {
      if (!n.IsScalar()) return error(at(n), "stabilization method must be none, baumgarte or projection", hint);
      const std::string& m = n.Scalar();
      if (m == "none") st.method = Stabilization::none;
      else if (m == "baumgarte") st.method = Stabilization::baumgarte;
      else if (m == "projection") st.method = Stabilization::projection;
      else error(at(n), "unknown stabilization '" + m + "'", hint);
    };
    if (!v.IsMap()) return method(v);
    for (const auto& kv : v) {
      const std::string k = kv.first.Scalar();
      if (k == "method") method(kv.second);
      else if (k == "alpha") {
        if (number(kv.second, st.alpha) && !(st.alpha > 0))
          error(at(kv.second), "alpha must be positive (1/time)", "omit it for the rule from the step size");
      } else {
        error(at(kv.first), "unknown key '" + k + "' in stabilization", hint);
      }
    }
    if (st.alpha > 0 && st.method != Stabilization::baumgarte)
      error(st.at, "alpha is the Baumgarte gain: it needs method: baumgarte", hint);
  }

  void read_names(const YAML::Node& v, std::vector<NamedValue>& out, const char* section) {
    if (!v.IsSequence()) {
      error(at(v), std::string(section) + " must be a list of names", "e.g. [theta, spin_rate]");
      return;
    }
    for (const auto& n : v) {
      if (!n.IsScalar()) error(at(n), std::string(section) + ": expected a name", "");
      else out.push_back({n.Scalar(), 0, at(n)});
    }
  }

  // operating_point: {coordinates: {..}, speeds: {..}, velocities: {"q'": ..}, inputs: {..},
  //                   solve: [..], free: [..], cyclic: [..], conditions: [".."], tolerance: 1e-9}
  void read_operating_point(const YAML::Node& key, const YAML::Node& v, Scene& sc) {
    OperatingPointSpec op;
    op.at = at(key);
    if (!map(v, "operating_point", "{coordinates: {theta: 0}, speeds: {spin_rate: 10}}")) {
      sc.operating_point = op;
      return;
    }
    for (const auto& kv : v) {
      const std::string k = kv.first.Scalar();
      const YAML::Node& n = kv.second;
      if (k == "coordinates") read_values(n, op.coordinates, "coordinates");
      else if (k == "speeds") read_values(n, op.speeds, "speeds");
      else if (k == "velocities") read_values(n, op.velocities, "velocities");
      else if (k == "inputs") read_values(n, op.inputs, "inputs");
      else if (k == "solve") read_names(n, op.solve, "solve");
      else if (k == "free") read_names(n, op.free, "free");
      else if (k == "cyclic") op.cyclic_given = true, read_names(n, op.cyclic, "cyclic");
      else if (k == "tolerance") {
        op.tolerance_at = at(n);
        if (number(n, op.tolerance) && !(op.tolerance > 0))
          error(at(n), "tolerance must be positive", "e.g. tolerance: 1e-9");
      } else if (k == "conditions") {
        if (!n.IsSequence()) {
          error(at(n), "conditions must be a list of expressions (each held at zero)",
                "e.g. conditions: [\"x'^2 + y'^2 - (2*psi')^2\"]");
          continue;
        }
        for (const auto& c : n) {
          SourceLoc loc = at(c);
          if (c.Tag() == "!") loc.col += 1;  // quoted: the text starts after the quote
          if (!c.IsScalar()) error(at(c), "a condition is an expression", "");
          else op.conditions.push_back({c.Scalar(), loc});
        }
      } else {
        error(at(kv.first), "unknown key '" + k + "' in operating_point",
              "operating_point keys: coordinates, speeds, velocities, inputs, solve, free, cyclic, conditions, "
              "tolerance");
      }
    }
    sc.operating_point = std::move(op);
  }

  void read_values(const YAML::Node& v, std::vector<NamedValue>& out, const char* section) {
    if (!map(v, section, "{x: 0, v: 0.3}")) return;
    for (const auto& kv : v) {
      NamedValue nv{kv.first.Scalar(), 0, at(kv.first)};
      if (std::any_of(out.begin(), out.end(), [&](const NamedValue& o) { return o.name == nv.name; }))
        error(nv.at, fmt::format("'{}' given twice in {}", nv.name, section), "give each value once");
      else if (number(kv.second, nv.value))
        out.push_back(nv);
    }
  }

  void read_inputs(const YAML::Node& v, std::vector<InputSpec>& out) {
    if (!map(v, "inputs", "{X: 0, M: \"0.1*sin(t)\"}")) return;
    for (const auto& kv : v) {
      const YAML::Node& e = kv.second;
      InputSpec in{kv.first.Scalar(), TimeFunction::constant(0), at(kv.first)};
      if (!e.IsScalar()) {
        error(at(e), "an input is a number or an expression in t", "e.g. M: \"0.1*sin(2*t)\"");
        continue;
      }
      TimeFunction::ParseError pe;
      auto f = TimeFunction::parse(e.Scalar(), pe);
      if (!f) {
        SourceLoc loc = at(e);
        loc.col += pe.offset + (e.Tag() == "!" ? 1 : 0);  // "!" = quoted scalar: skip the quote
        error(loc, "bad input expression for '" + in.name + "': " + pe.message,
              "inputs are numbers or expressions in t, e.g. \"0.5*cos(t) + step(t - 2)\"");
        continue;
      }
      in.f = std::move(*f);
      out.push_back(std::move(in));
    }
  }

  void method(const YAML::Node& n, Method& out) {
    if (auto m = method_from_name(n.Scalar())) out = *m;
    else error(at(n), "unknown integrator method '" + n.Scalar() + "'", "methods: " + method_list());
  }

  void read_integrator(const YAML::Node& v, IntegratorSpec& spec) {
    if (!map(v, "integrator", "{method: dopri5, rtol: 1e-8, atol: 1e-11}")) return;
    for (const auto& kv : v) {
      const std::string key = kv.first.Scalar();
      if (key == "method") method(kv.second, spec.method);
      else if (key == "rtol") number(kv.second, spec.rtol);
      else if (key == "atol") number(kv.second, spec.atol);
      else if (key == "step") number(kv.second, spec.step);
      else if (key == "max_steps") integer(kv.second, spec.max_steps);
      else if (key == "max_step") {
        if (number(kv.second, spec.max_step) && !(spec.max_step > 0))
          error(at(kv.second), "max_step must be positive",
                "the longest step an error-controlled method may take, e.g. max_step: 0.1 (omit it for the "
                "default)");
      } else
        error(at(kv.first), "unknown key '" + key + "' in integrator",
              "integrator keys: method, rtol, atol, step, max_steps, max_step");
    }
    if (!(spec.step >= 0))
      error(at(v), "step must be 0 (adaptive) or positive", "e.g. step: 0.01");
    if (!(spec.rtol > 0) || !(spec.atol > 0))
      error(at(v), "rtol and atol must be positive", "e.g. rtol: 1e-8, atol: 1e-11");
  }

  void read_work_precision(const YAML::Node& v, WorkPrecisionSpec& wp) {
    if (!map(v, "work_precision", "{methods: [dopri5, rkf78], repeats: 5}")) return;
    for (const auto& kv : v) {
      const std::string key = kv.first.Scalar();
      const YAML::Node& n = kv.second;
      if (key == "methods" && n.IsSequence()) {
        wp.methods.clear();
        for (const auto& m : n) {
          Method mm{};
          const std::size_t before = diags_.all().size();
          method(m, mm);
          if (diags_.all().size() == before) wp.methods.push_back(mm);
        }
      } else if (key == "rtol" && n.IsSequence()) {
        wp.rtols.clear();
        for (const auto& x : n) {
          double d = 0;
          if (number(x, d)) wp.rtols.push_back(d);
        }
      } else if (key == "steps_per_output" && n.IsSequence()) {
        wp.steps_per_output.clear();
        for (const auto& x : n) {
          long k = 0;
          if (integer(x, k) && k > 0) wp.steps_per_output.push_back(int(k));
        }
      } else if (key == "atol_ratio") {
        number(n, wp.atol_ratio);
      } else if (key == "repeats") {
        long r = 0;
        if (integer(n, r)) wp.repeats = int(std::max(1L, r));
      } else if (key == "reference") {
        read_integrator(n, wp.reference);
      } else {
        error(at(kv.first), "unknown or malformed key '" + key + "' in work_precision",
              "work_precision keys: methods [list], rtol [list], atol_ratio, steps_per_output [list], "
              "repeats, reference {method, rtol, atol}");
      }
    }
  }

  std::string path_;
  Diagnostics& diags_;
  ScenePurpose purpose_;
};

}  // namespace

std::optional<Scene> load_scene(const std::string& path, Diagnostics& diags, ScenePurpose purpose) {
  auto sc = SceneReader(path, diags, purpose).read();
  if (!sc) return sc;
  auto& wp = sc->work_precision;
  if (wp.rtols.empty())
    for (int e = 3; e <= 13; ++e) wp.rtols.push_back(std::pow(10.0, -e));
  return sc;
}

namespace {

std::string state_list(const CompiledModel& m) { return join(m.state_names); }

// Independent speeds from given coordinate rates: kinematics is affine in the speeds,
// qdot = K0 + K s (n x (n-m)); least squares on the given rows, then check the misfit.
bool speeds_from_velocities(const Scene& sc, const CompiledModel& m, const Problem& pb,
                            std::vector<double>& x0, Diagnostics& diags, const SpeedRows* speed_rows) {
  const int nq = m.n_coordinates, ns = m.n_speeds;
  const double t0 = pb.t0();
  // Every given value is a linear function of the rates, c . q' + c0 = target: a rate q_k' (c = e_k),
  // or one of the model's own speeds that this formulation does not have (its row of Eq. 19).
  std::vector<Eigen::VectorXd> coeff;
  std::vector<double> offset, target;
  std::vector<std::string> label;
  for (const auto& nv : sc.velocities) {
    int k = -1;
    if (nv.name.size() > 1 && nv.name.back() == '\'') k = m.index_of_state(nv.name.substr(0, nv.name.size() - 1));
    if (k < 0 || k >= nq) {
      std::vector<std::string> rates;
      for (int i = 0; i < nq; ++i) rates.push_back(m.state_names[std::size_t(i)] + "'");
      diags.error(nv.at, "'" + nv.name + "' is not a coordinate rate of model " + m.name,
                        "velocities are given as " + join(rates));
      return false;
    }
    coeff.push_back(Eigen::VectorXd::Unit(nq, k));
    offset.push_back(0);
    target.push_back(nv.value);
    label.push_back(nv.name);
  }
  if (!sc.own_speeds.empty()) {
    const std::size_t nb = speed_rows->names.size();
    std::vector<double> c(nb * std::size_t(nq + 1));
    speed_rows->rows(t0, x0.data(), pb.p.data(), c.data());
    for (const auto& nv : sc.own_speeds) {
      const auto b = std::size_t(std::find(speed_rows->names.begin(), speed_rows->names.end(), nv.name) -
                                 speed_rows->names.begin());
      coeff.push_back(Eigen::Map<const Eigen::VectorXd>(c.data() + b * std::size_t(nq + 1), nq));
      offset.push_back(c[b * std::size_t(nq + 1) + std::size_t(nq)]);
      target.push_back(nv.value);
      label.push_back(nv.name);
    }
  }
  const Eigen::Index ng = Eigen::Index(coeff.size());
  std::vector<double> x = x0, qd(static_cast<std::size_t>(nq));
  const auto& k = m.f64;
  // A header generated without them (hand-written, or --header for another scene) cannot say.
  if (!k.kinematics || (m.n_constraints > 0 && !k.constraint_residuals)) {
    diags.error(sc.velocities_at,
                "velocities: needs the model's kinematics and constraint_residuals functions, which this header lacks",
                "rates and the model's own speeds are solved through the constraint rows: add residuals to the scene's "
                "outputs: (outputs: [state, residuals]), or give the speeds of the state under initial:");
    return false;
  }
  for (int j = 0; j < ns; ++j) x[std::size_t(nq + j)] = 0;
  k.kinematics(t0, x.data(), pb.p.data(), pb.u.data(), qd.data());
  const Eigen::VectorXd qd0 = Eigen::Map<const Eigen::VectorXd>(qd.data(), nq);
  // The given values, and the constraints a q' + a_t = 0 as further rows: with speeds that satisfy
  // the constraints by construction (Maggi's quasi-velocities) these rows vanish; with the q'
  // themselves as speeds (null space) they complete rates not given and reject inconsistent ones.
  const int nc = k.constraint_residuals ? m.n_constraints : 0;
  std::vector<double> res0(static_cast<std::size_t>(nc)), res(static_cast<std::size_t>(nc));
  if (nc > 0) k.constraint_residuals(t0, x.data(), pb.p.data(), pb.u.data(), res0.data());
  const Eigen::Index nr = ng + nc;
  Eigen::MatrixXd K(nr, ns);
  Eigen::VectorXd b(nr);
  for (int j = 0; j < ns; ++j) {
    for (int i = 0; i < ns; ++i) x[std::size_t(nq + i)] = i == j ? 1 : 0;
    k.kinematics(t0, x.data(), pb.p.data(), pb.u.data(), qd.data());
    if (nc > 0) k.constraint_residuals(t0, x.data(), pb.p.data(), pb.u.data(), res.data());
    const Eigen::VectorXd dq = Eigen::Map<const Eigen::VectorXd>(qd.data(), nq) - qd0;
    for (Eigen::Index r = 0; r < ng; ++r) K(r, j) = coeff[std::size_t(r)].dot(dq);
    for (int c = 0; c < nc; ++c) K(ng + c, j) = res[std::size_t(c)] - res0[std::size_t(c)];
  }
  for (Eigen::Index r = 0; r < ng; ++r)
    b(r) = target[std::size_t(r)] - coeff[std::size_t(r)].dot(qd0) - offset[std::size_t(r)];
  for (int c = 0; c < nc; ++c) b(ng + c) = -res0[std::size_t(c)];
  const SourceLoc where = sc.velocities_at.line ? sc.velocities_at : sc.initial_at;
  const auto qr = K.colPivHouseholderQr();
  if (qr.rank() < ns) {
    std::vector<std::string> speeds(m.state_names.begin() + nq, m.state_names.end());
    diags.error(where, "the given velocities (" + join(label) + ") do not determine the speeds " + join(speeds),
                nc == 0 && m.n_constraints > 0
                    ? "the constraints would complete them, but the header has no constraint_residuals: add "
                      "residuals to outputs:, or give the speeds themselves under initial:"
                    : "give more coordinate rates, or the speeds themselves under initial:");
    return false;
  }
  const Eigen::VectorXd s = qr.solve(b);
  const Eigen::VectorXd misfit = K * s - b;
  const double scale = 1 + b.lpNorm<Eigen::Infinity>();
  if (misfit.lpNorm<Eigen::Infinity>() > 1e-9 * scale) {
    std::string detail;
    for (Eigen::Index r = 0; r < ng; ++r)
      detail += fmt::format("{}{} = {:.6g} (the constraints allow {:.6g})", r ? ", " : "", label[std::size_t(r)],
                            target[std::size_t(r)], target[std::size_t(r)] + misfit(r));
    for (int c = 0; c < nc; ++c)
      if (std::abs(misfit(ng + c)) > 1e-9 * scale)
        detail += fmt::format(", constraint {} off by {:.3g}", c + 1, misfit(ng + c));
    std::vector<std::string> speeds(m.state_names.begin() + nq, m.state_names.end());
    diags.error(where,
                      "inconsistent initial velocities: they violate the constraints of model " +
                          m.name + ": " + detail,
                      "give velocities that satisfy the constraints, or the independent speeds (" +
                          join(speeds) + ") under initial:");
    return false;
  }
  for (int j = 0; j < ns; ++j) x0[std::size_t(nq + j)] = s(j);
  return true;
}

// initial: in the names of another formulation of the same model, so one scene runs in either:
// - the null space's speeds are the q' themselves: a scene written for a Hadamard form gives its
//   independent ones (x_dot, phi_dot); read those as coordinate rates and let the constraints give
//   the others, as for velocities:;
// - in Maggi's form, rates named q_dot (the null space's speeds) are read as velocities q';
// - the model's own speeds (its quasi-velocities v, w, which another formulation does not have)
//   are linear in the rates (Eq. 19) and are solved for with the constraints (speed_rows).
const Scene& with_rates_completed(const Scene& sc, const CompiledModel& m, const SpeedRows* speed_rows,
                                  Scene& storage) {
  const int nq = m.n_coordinates;
  const auto rate_of = [&](const std::string& name) {  // "x_dot" -> "x" when x is a coordinate
    if (name.size() <= 4 || name.compare(name.size() - 4, 4, "_dot") != 0) return -1;
    const int i = m.index_of_state(name.substr(0, name.size() - 4));
    return i < nq ? i : -1;
  };
  const auto own_speed = [&](const std::string& name) {
    return speed_rows && std::find(speed_rows->names.begin(), speed_rows->names.end(), name) != speed_rows->names.end();
  };
  int given = 0, foreign = 0;
  for (const auto& nv : sc.initial) {
    const int i = m.index_of_state(nv.name);
    given += i >= nq;
    foreign += i < 0 && (rate_of(nv.name) >= 0 || own_speed(nv.name));
  }
  const bool partial_null_space = m.formulation_kind == "null_space" && given > 0 && given < m.n_speeds;
  if (!sc.velocities.empty() || (foreign == 0 && !partial_null_space)) return sc;
  storage = sc;
  storage.initial.clear();
  storage.velocities_at = sc.initial_at;
  for (const auto& nv : sc.initial) {
    const int i = m.index_of_state(nv.name);
    if (i >= nq)
      storage.velocities.push_back({m.state_names[std::size_t(i - nq)] + "'", nv.value, nv.at});
    else if (i < 0 && rate_of(nv.name) >= 0)
      storage.velocities.push_back({m.state_names[std::size_t(rate_of(nv.name))] + "'", nv.value, nv.at});
    else if (i < 0 && own_speed(nv.name))
      storage.own_speeds.push_back(nv);
    else
      storage.initial.push_back(nv);
  }
  return storage;
}

// The equations must be defined at the initial state, said here at the scene's initial: rather than
// as a failed first step (a right-hand side of 4e14 from a pivot that rounded to 6e-17 made CVODE
// take 2e7 steps of 1e-10 before it gave up):
// - the formulation's pivots must not vanish within the rounding of the state: a pivot that changes
//   sign when one coordinate moves by 8 eps max(1, |q|) is zero as far as the state can tell
//   (cos(phi) at phi = fl(pi/2) is 6.1e-17), and the equations divide by it;
// - the right-hand side must be finite (the emitted LDL^T poisons it with NaN when the reduced mass
//   matrix is singular to working precision; a parameter such as a zero mass does that).
bool equations_defined_at_start(const Scene& sc, const CompiledModel& m, const Problem& pb, Diagnostics& diags) {
  // linearize checks its operating point itself (the Jacobian there, "not finite at the operating point")
  if (sc.purpose == ScenePurpose::linearize) return true;
  const SourceLoc where = sc.initial_at.line ? sc.initial_at : sc.at;
  const double t0 = pb.t0();
  if (m.n_pivots > 0 && m.f64.pivots) {
    const auto np = std::size_t(m.n_pivots);
    std::vector<double> at0(np), moved(np), x(pb.x0);
    m.f64.pivots(t0, x.data(), pb.p.data(), pb.u.data(), at0.data());
    std::vector<bool> vanishes(np, false);
    for (std::size_t i = 0; i < np; ++i) vanishes[i] = !(at0[i] != 0);
    for (int c = 0; c < m.n_coordinates; ++c)
      for (double side : {-1.0, 1.0}) {
        const double q = pb.x0[std::size_t(c)];
        x[std::size_t(c)] = q + side * 8 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(q));
        m.f64.pivots(t0, x.data(), pb.p.data(), pb.u.data(), moved.data());
        x[std::size_t(c)] = q;
        for (std::size_t i = 0; i < np; ++i) vanishes[i] = vanishes[i] || (moved[i] > 0) != (at0[i] > 0);
      }
    for (std::size_t i = 0; i < np; ++i) {
      if (!vanishes[i]) continue;
      diags.error(where,
                  fmt::format("the initial state is on the singular set of the model's {} formulation: {} = {:.3g} "
                              "vanishes within the rounding of the state, and the equations divide by it",
                              m.formulation_kind, m.pivot_names[i], at0[i]),
                  "start away from that set, or simulate with formulation: null_space (or auto, the default), "
                  "which has no singular set");
      return false;
    }
  }
  std::vector<double> xdot(std::size_t(m.n_state));
  m.f64.rhs(t0, pb.x0.data(), pb.p.data(), pb.u.data(), xdot.data());
  const std::string why = nonfinite_rhs_message(pb, t0, pb.x0.data(), xdot.data());
  if (why.empty()) return true;
  diags.error(where, "the equations are not defined at the initial state: " + why,
              "check the parameters (masses and inertias positive, no two bodies that move as one) and the "
              "initial state");
  return false;
}

}  // namespace

bool is_autonomous(const Problem& pb) {
  if (!pb.time_inputs.empty()) return false;
  const CompiledModel& m = *pb.model;
  std::vector<double> a(std::size_t(m.n_state)), b(a.size());
  m.f64.rhs(pb.t0(), pb.x0.data(), pb.p.data(), pb.u.data(), a.data());
  for (double dt : {0.37, 1.91, -2.3}) {
    m.f64.rhs(pb.t0() + dt, pb.x0.data(), pb.p.data(), pb.u.data(), b.data());
    if (a != b) return false;
  }
  return true;
}

std::optional<Problem> bind_scene(const Scene& scene, std::shared_ptr<const CompiledModel> model,
                                  Diagnostics& diags, const maggi::Specialization* sp, const SpeedRows* speed_rows) {
  const std::size_t before = diags.all().size();
  const CompiledModel& m = *model;
  Scene storage;
  const Scene& sc = with_rates_completed(scene, m, speed_rows, storage);
  Problem pb;
  pb.model = model;
  pb.p = m.default_parameters;
  pb.u = m.default_inputs;

  // a value for a name the specialization dropped with a disabled effect: said, then skipped
  const auto dropped = [&](const std::string& name, const SourceLoc& at, const char* what) {
    if (!sp) return false;
    const auto& list = std::string(what) == "parameter" ? sp->dropped_parameters : sp->dropped_inputs;
    if (std::find(list.begin(), list.end(), name) == list.end()) return false;
    diags.warning(at, fmt::format("{} '{}' is used only by effects this scene disables ({}): its value is ignored",
                                  what, name, join(sp->disabled)),
                  "enable the effect under effects:, or drop the value");
    return true;
  };
  for (const auto& nv : sc.parameters) {
    const int i = m.index_of_parameter(nv.name);
    if (i < 0 && dropped(nv.name, nv.at, "parameter")) continue;
    if (i < 0)
      diags.error(nv.at, "unknown parameter '" + nv.name + "' for model " + m.name,
                        m.parameter_names.empty() ? "the model has no parameters"
                                                  : "the model's parameters are " + join(m.parameter_names));
    else
      pb.p[std::size_t(i)] = nv.value;
  }
  for (const auto& in : sc.inputs) {
    const int i = m.index_of_input(in.name);
    if (i < 0 && dropped(in.name, in.at, "input")) continue;
    if (i < 0) {
      diags.error(in.at, "unknown input '" + in.name + "' for model " + m.name,
                        m.input_names.empty() ? "the model has no inputs"
                                              : "the model's inputs are " + join(m.input_names));
    } else if (in.f.depends_on_time()) {
      pb.time_inputs.emplace_back(i, in.f);
    } else {
      pb.u[std::size_t(i)] = in.f(0.0);
    }
  }

  // time grid t_start + k dt (no accumulated round-off), ending exactly at t_end; checked here, where
  // a --t-end override has been applied too
  const double span = sc.t_end - sc.t_start;
  const double rows = std::ceil(span / sc.output_interval - 1e-9) + 1;
  const SourceLoc interval_at = sc.output_interval_at.line ? sc.output_interval_at : sc.at;
  if (!(std::isfinite(sc.t_start) && std::isfinite(sc.t_end) && span > 0)) {
    diags.error(sc.t_end_at.line ? sc.t_end_at : sc.at,
                fmt::format("t_end ({}) must be finite and after t_start ({})", sc.t_end, sc.t_start),
                "t_end is the time the run ends; t_start (default 0) the time it starts");
    return std::nullopt;
  }
  if (!(rows <= double(maggi::limits::kMaxOutputRows))) {
    diags.error(interval_at,
                fmt::format("output_interval {:g} over t = {:g} .. {:g} gives {:.3g} output rows; the limit is {}",
                            sc.output_interval, sc.t_start, sc.t_end, rows, maggi::limits::kMaxOutputRows),
                "choose a larger output_interval (rows = (t_end - t_start) / output_interval)");
    return std::nullopt;
  }
  // consecutive output times must differ in double: below the rounding of t they would coincide
  if (!(sc.t_start + sc.output_interval > sc.t_start) || !(sc.t_end - sc.output_interval < sc.t_end)) {
    diags.error(interval_at,
                fmt::format("output_interval {:g} is below the rounding of t near {:g}", sc.output_interval,
                            std::max(std::abs(sc.t_start), std::abs(sc.t_end))),
                "choose a larger output_interval, or shift the times towards 0");
    return std::nullopt;
  }
  const long n = std::max(1L, long(rows) - 1);
  for (long k = 0; k < n; ++k) pb.times.push_back(sc.t_start + double(k) * sc.output_interval);
  pb.times.push_back(sc.t_end);
  pb.update_inputs(pb.t0(), pb.u.data());
  // inputs are finite over the run (checked at the output times): a NaN input would otherwise
  // surface later as a singular mass matrix or a failed step
  for (const auto& in : sc.inputs) {
    if (m.index_of_input(in.name) < 0) continue;
    for (double t : in.f.depends_on_time() ? pb.times : std::vector<double>{pb.t0()}) {
      const double v = in.f(t);
      if (std::isfinite(v)) continue;
      diags.error(in.at, fmt::format("input '{}' is {} at t = {:g}", in.name, v, t),
                  "an input must be finite over the whole run: check divisions, log and sqrt arguments");
      break;
    }
  }

  // initial state: every coordinate; speeds from initial: or from velocities:
  pb.x0.assign(std::size_t(m.n_state), 0.0);
  std::vector<bool> given(std::size_t(m.n_state), false);
  for (const auto& nv : sc.initial) {
    const int i = m.index_of_state(nv.name);
    if (i < 0) {
      const bool is_rate = !nv.name.empty() && nv.name.back() == '\'';
      diags.error(nv.at, "'" + nv.name + "' is not a state of model " + m.name,
                        is_rate ? "coordinate rates go under velocities:; the states are " + state_list(m)
                                : "the states are " + state_list(m));
      continue;
    }
    pb.x0[std::size_t(i)] = nv.value;
    given[std::size_t(i)] = true;
  }
  const bool have_velocities = !sc.velocities.empty() || !sc.own_speeds.empty();
  std::vector<std::string> missing;
  for (int i = 0; i < m.n_state; ++i) {
    const bool speed = i >= m.n_coordinates;
    if (speed && have_velocities) {
      if (given[std::size_t(i)]) {
        diags.error(sc.velocities_at,
                          "speed '" + m.state_names[std::size_t(i)] + "' given both under initial: and through velocities:",
                          "give the speeds either way, not both");
      }
      continue;
    }
    if (!given[std::size_t(i)]) missing.push_back(m.state_names[std::size_t(i)]);
  }
  if (!missing.empty() && sc.purpose != ScenePurpose::linearize) {  // an operating point's missing values are 0
    const SourceLoc where = sc.initial_at.line ? sc.initial_at : sc.at;
    diags.error(where, "missing initial value for " + join(missing),
                      "initial: must give every state of model " + m.name + ": " + state_list(m) +
                          " (the speeds may come from velocities: instead)");
  }
  // an output the header has no code for (it was specialized without it, or is hand-written so)
  const auto needs = [&](bool wanted, bool have, const char* output, const char* kernel) {
    if (!wanted || have) return;
    diags.error(sc.request.outputs_at.line ? sc.request.outputs_at : sc.at,
                fmt::format("the scene asks for {} but the model's header has no {} function", output, kernel),
                "the header was generated without it: list the output under outputs: when generating "
                "(maggi-gen MODEL --scene SCENE), or drop it here");
  };
  needs(sc.outputs.reactions, m.f64.reactions != nullptr, "reactions", "reactions");
  needs(sc.outputs.energy, m.f64.kinetic_energy != nullptr, "energy", "kinetic_energy");
  needs(sc.outputs.residuals, m.f64.constraint_residuals != nullptr, "residuals", "constraint_residuals");
  const auto errors_since = [&] {
    return std::any_of(diags.all().begin() + std::ptrdiff_t(before), diags.all().end(),
                       [](const Diagnostic& d) { return d.severity == Severity::error; });
  };
  if (errors_since()) return std::nullopt;
  if (have_velocities && !speeds_from_velocities(sc, m, pb, pb.x0, diags, speed_rows)) return std::nullopt;
  if (!equations_defined_at_start(sc, m, pb, diags)) return std::nullopt;

  // autonomy: constant inputs and xdot unchanged when only t moves (bitwise)
  pb.autonomous = is_autonomous(pb);

  if (sc.analytic == "free_sled") {
    std::string why = "the inputs depend on t";
    if (!pb.time_inputs.empty() || !free_sled_from(pb, &why)) {
      diags.error(sc.analytic_at, "analytic: free_sled needs the force-free sled: " + why,
                  "the closed form holds for the sled model (states x, y, phi, v, w; parameters m, I, "
                  "s) with all inputs zero; drop analytic: to compare against a long-double reference run");
      return std::nullopt;
    }
  }
  return pb;
}

}  // namespace maggi::run
