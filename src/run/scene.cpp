#include "run/scene.hpp"

#include "run/free_sled.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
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
  SceneReader(const std::string& path, Diagnostics& diags) : path_(path), diags_(diags) {}

  std::optional<Scene> read() {
    YAML::Node root;
    try {
      root = YAML::LoadFile(path_);
    } catch (const YAML::BadFile&) {
      error({path_, 0, 0}, "cannot open the scene file", "check the path");
      return std::nullopt;
    } catch (const YAML::ParserException& e) {
      error({path_, e.mark.line + 1, e.mark.column + 1}, "malformed YAML: " + e.msg,
            "a scene is a YAML mapping: key: value, nested maps indented consistently");
      return std::nullopt;
    }
    Scene sc;
    sc.path = path_;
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
        have_t_end = number(v, sc.t_end);
      } else if (key == "output_interval") {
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
      } else {
        error(at(kv.first), "unknown key '" + key + "' in scene",
              "scene keys: model, description, effects, fixed, parameters, inputs, initial, velocities, "
              "t_start, t_end, output_interval, outputs, integrator, analytic, work_precision, formulation, "
              "stabilization");
      }
    }
    for (const auto& f : sc.request.fixed)
      for (const auto& p : sc.parameters)
        if (p.name == f.name)
          error(p.at, fmt::format("parameter '{}' is fixed by this scene and cannot also be set", p.name),
                fmt::format("fixed: (line {}) folds it into the generated code; give it in one place", f.at.line));
    if (!have_model)
      error(sc.at, "the scene names no model", "add model: PATH (relative to the scene file)");
    if (!have_t_end) error(sc.at, "the scene has no end time", "add t_end: NUMBER");
    if (!have_interval)
      error(sc.at, "the scene has no output interval", "add output_interval: NUMBER");
    if (have_t_end && !(sc.t_end > sc.t_start))
      error(at(root["t_end"]), fmt::format("t_end ({}) must be after t_start ({})", sc.t_end, sc.t_start),
            "");
    if (sc.integrator.method == Method::rk4 && !(sc.integrator.step > 0))
      error(sc.integrator_at.line ? sc.integrator_at : sc.at,
            "rk4 is a fixed-step method and needs a step size", "add step: NUMBER under integrator:");
    if (diags_.all().size() != before) return std::nullopt;
    return sc;
  }

 private:
  SourceLoc at(const YAML::Node& n) const {
    const YAML::Mark m = n.Mark();
    if (m.line < 0) return {path_, 0, 0};
    return {path_, m.line + 1, m.column + 1};
  }
  void error(SourceLoc where, std::string msg, std::string hint) {
    diags_.error(std::move(where), std::move(msg), std::move(hint));
  }

  bool parse_number(const YAML::Node& n, double& out) const {
    if (!n.IsScalar()) return false;
    const std::string& s = n.Scalar();
    char* end = nullptr;
    out = std::strtod(s.c_str(), &end);
    return !s.empty() && end == s.c_str() + s.size() && std::isfinite(out);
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
    error(at(n), "expected a non-negative whole number", "");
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
    if (!fs::is_regular_file(p))
      error(at(v), "unknown model '" + v.Scalar() + "': no such file " + sc.model_path,
            "the model path is relative to the scene file's folder");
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

  void read_values(const YAML::Node& v, std::vector<NamedValue>& out, const char* section) {
    if (!map(v, section, "{x: 0, v: 0.3}")) return;
    for (const auto& kv : v) {
      NamedValue nv{kv.first.Scalar(), 0, at(kv.first)};
      if (std::any_of(out.begin(), out.end(), [&](const NamedValue& o) { return o.name == nv.name; }))
        error(nv.at, fmt::format("'{}' given twice in {}", nv.name, section), "");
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
      else
        error(at(kv.first), "unknown key '" + key + "' in integrator",
              "integrator keys: method, rtol, atol, step, max_steps");
    }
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
};

}  // namespace

std::optional<Scene> load_scene(const std::string& path, Diagnostics& diags) {
  auto sc = SceneReader(path, diags).read();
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
                            std::vector<double>& x0, Diagnostics& diags) {
  const int nq = m.n_coordinates, ns = m.n_speeds;
  std::vector<int> rows;
  std::vector<double> target;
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
    rows.push_back(k);
    target.push_back(nv.value);
  }
  const double t0 = pb.t0();
  std::vector<double> x = x0, qd(static_cast<std::size_t>(nq));
  const auto& k = m.f64;
  for (int j = 0; j < ns; ++j) x[std::size_t(nq + j)] = 0;
  k.kinematics(t0, x.data(), pb.p.data(), pb.u.data(), qd.data());
  const std::vector<double> qd0 = qd;
  // The given rates, and the constraints a q' + a_t = 0 as further rows: with speeds that satisfy
  // the constraints by construction (Maggi's quasi-velocities) these rows vanish; with the q'
  // themselves as speeds (null space) they complete rates not given and reject inconsistent ones.
  const int nc = m.n_constraints;
  std::vector<double> res0(static_cast<std::size_t>(nc)), res(static_cast<std::size_t>(nc));
  k.constraint_residuals(t0, x.data(), pb.p.data(), pb.u.data(), res0.data());
  const Eigen::Index nr = Eigen::Index(rows.size()) + nc;
  Eigen::MatrixXd K(nr, ns);
  Eigen::VectorXd b(nr);
  for (int j = 0; j < ns; ++j) {
    for (int i = 0; i < ns; ++i) x[std::size_t(nq + i)] = i == j ? 1 : 0;
    k.kinematics(t0, x.data(), pb.p.data(), pb.u.data(), qd.data());
    k.constraint_residuals(t0, x.data(), pb.p.data(), pb.u.data(), res.data());
    for (std::size_t r = 0; r < rows.size(); ++r)
      K(Eigen::Index(r), j) = qd[std::size_t(rows[r])] - qd0[std::size_t(rows[r])];
    for (int c = 0; c < nc; ++c) K(Eigen::Index(rows.size()) + c, j) = res[std::size_t(c)] - res0[std::size_t(c)];
  }
  for (std::size_t r = 0; r < rows.size(); ++r)
    b(Eigen::Index(r)) = target[r] - qd0[std::size_t(rows[r])];
  for (int c = 0; c < nc; ++c) b(Eigen::Index(rows.size()) + c) = -res0[std::size_t(c)];
  const auto qr = K.colPivHouseholderQr();
  if (qr.rank() < ns) {
    std::vector<std::string> speeds(m.state_names.begin() + nq, m.state_names.end());
    diags.error(sc.velocities_at, "the given velocities do not determine the speeds " + join(speeds),
                      "give more coordinate rates, or the speeds themselves under initial:");
    return false;
  }
  const Eigen::VectorXd s = qr.solve(b);
  const Eigen::VectorXd misfit = K * s - b;
  const double scale = 1 + b.lpNorm<Eigen::Infinity>();
  if (misfit.lpNorm<Eigen::Infinity>() > 1e-9 * scale) {
    std::string detail;
    for (std::size_t r = 0; r < rows.size(); ++r)
      detail += fmt::format("{}{}' = {:.6g} (the constraints allow {:.6g})", r ? ", " : "",
                            m.state_names[std::size_t(rows[r])], target[r],
                            target[r] + misfit(Eigen::Index(r)));
    for (int c = 0; c < nc; ++c)
      if (std::abs(misfit(Eigen::Index(rows.size()) + c)) > 1e-9 * scale)
        detail += fmt::format(", constraint {} off by {:.3g}", c + 1, misfit(Eigen::Index(rows.size()) + c));
    std::vector<std::string> speeds(m.state_names.begin() + nq, m.state_names.end());
    diags.error(sc.velocities_at,
                      "inconsistent initial velocities: they violate the constraints of model " +
                          m.name + ": " + detail,
                      "give velocities that satisfy the constraints, or the independent speeds (" +
                          join(speeds) + ") under initial:");
    return false;
  }
  for (int j = 0; j < ns; ++j) x0[std::size_t(nq + j)] = s(j);
  return true;
}

// The null space's speeds are the q' themselves. A scene written for a Hadamard form gives its
// independent ones (x_dot, phi_dot) under initial:; read those as coordinate rates and let the
// constraints give the others, as for velocities: (the same scene then runs in either formulation).
const Scene& with_rates_completed(const Scene& sc, const CompiledModel& m, Scene& storage) {
  if (m.formulation_kind != "null_space" || !sc.velocities.empty()) return sc;
  int given = 0;
  for (const auto& nv : sc.initial) given += m.index_of_state(nv.name) >= m.n_coordinates;
  if (given == 0 || given == m.n_speeds) return sc;
  storage = sc;
  storage.initial.clear();
  storage.velocities_at = sc.initial_at;
  for (const auto& nv : sc.initial) {
    const int i = m.index_of_state(nv.name);
    if (i >= m.n_coordinates)
      storage.velocities.push_back({m.state_names[std::size_t(i - m.n_coordinates)] + "'", nv.value, nv.at});
    else
      storage.initial.push_back(nv);
  }
  return storage;
}

}  // namespace

std::optional<Problem> bind_scene(const Scene& scene, std::shared_ptr<const CompiledModel> model,
                                  Diagnostics& diags, const maggi::Specialization* sp) {
  const std::size_t before = diags.all().size();
  const CompiledModel& m = *model;
  Scene storage;
  const Scene& sc = with_rates_completed(scene, m, storage);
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

  // time grid t_start + k dt (no accumulated round-off), ending exactly at t_end
  const double span = sc.t_end - sc.t_start;
  const long n = std::max(1L, long(std::ceil(span / sc.output_interval - 1e-9)));
  for (long k = 0; k < n; ++k) pb.times.push_back(sc.t_start + double(k) * sc.output_interval);
  pb.times.push_back(sc.t_end);
  pb.update_inputs(pb.t0(), pb.u.data());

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
  const bool have_velocities = !sc.velocities.empty();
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
  if (!missing.empty()) {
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
  if (have_velocities && !speeds_from_velocities(sc, m, pb, pb.x0, diags)) return std::nullopt;

  // autonomy: constant inputs and xdot unchanged when only t moves (bitwise)
  pb.autonomous = pb.time_inputs.empty();
  if (pb.autonomous) {
    std::vector<double> a(std::size_t(m.n_state)), b(a.size());
    m.f64.rhs(pb.t0(), pb.x0.data(), pb.p.data(), pb.u.data(), a.data());
    for (double dt : {0.37, 1.91, -2.3}) {
      m.f64.rhs(pb.t0() + dt, pb.x0.data(), pb.p.data(), pb.u.data(), b.data());
      if (a != b) pb.autonomous = false;
    }
  }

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
