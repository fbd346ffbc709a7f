#include "run/session.hpp"

#include <sys/stat.h>

#include <cmath>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <regex>
#include <sstream>

#include <fmt/format.h>

#include "driver/pipeline.hpp"
#include "emit/tape.hpp"
#include "run/evaluator.hpp"
#include "parse/parse.hpp"
#include "run/time_function.hpp"

namespace maggi::run {

namespace {

std::optional<std::string> read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// First top-level `namespace NAME {` of a header (for --header without a readable model file).
std::string namespace_of(const std::string& header) {
  static const std::regex ns(R"((^|\n)namespace\s+([A-Za-z_]\w*)\s*\{)");
  std::smatch m;
  return std::regex_search(header, m, ns) ? m[2].str() : std::string();
}

// The header's `inline constexpr const char* formulation_choice = "...";`, "" if it has none.
std::string formulation_choice_of(const std::string& header) {
  static const std::regex decl(R"re(const char\* formulation_choice = "((?:[^"\\]|\\.)*)";)re");
  std::smatch m;
  if (!std::regex_search(header, m, decl)) return {};
  return std::regex_replace(m[1].str(), std::regex(R"(\\(.))"), "$1");
}

// This executable, by size and modification time: a rebuilt pipeline may emit other code.
std::string executable_identity() {
  struct stat st {};
  if (::stat("/proc/self/exe", &st) != 0) return {};
  return fmt::format("{}:{}.{}", st.st_size, st.st_mtim.tv_sec, st.st_mtim.tv_nsec);
}

struct Setting {
  std::string name;
  double value = 0;
};

// --set NAME=VALUE items; a malformed one is reported and makes it nullopt.
std::optional<std::vector<Setting>> parse_settings(const std::vector<std::string>& items) {
  std::vector<Setting> out;
  bool ok = true;
  for (const auto& item : items) {
    const auto eq = item.find('=');
    const std::string name = item.substr(0, eq), text = eq == std::string::npos ? "" : item.substr(eq + 1);
    TimeFunction::ParseError pe;
    std::optional<TimeFunction> f;
    if (eq != std::string::npos && !name.empty()) f = TimeFunction::parse(text, pe);
    if (!f || f->depends_on_time() || !std::isfinite(f->operator()(0.0))) {
      std::cerr << "--set " << item << ": error: "
                << (eq == std::string::npos || name.empty() ? "expected NAME=VALUE"
                    : !f                                    ? "bad value: " + pe.message
                                                            : "the value must be a finite constant")
                << "\n  hint: e.g. --set m=2 --set phi=pi/4 (a parameter or an initial value; numbers, pi, + - * / ^)\n";
      ok = false;
      continue;
    }
    out.push_back({name, f->operator()(0.0)});
  }
  if (!ok) return std::nullopt;
  return out;
}

// Puts --set values into the scene where it names them, else where the model has them (a parameter,
// else an initial value: bind_scene reports a name that is neither). A parameter fixed: by the scene
// is compiled into the code and cannot be set at run time.
bool apply_settings(const std::vector<Setting>& settings, Scene& sc, const CompiledModel& model) {
  bool ok = true;
  for (const auto& st : settings) {
    const SourceLoc at{"--set " + st.name, 0, 0};
    const auto set_in = [&](std::vector<NamedValue>& list) {
      for (auto& nv : list)
        if (nv.name == st.name) {
          nv.value = st.value;
          return true;
        }
      return false;
    };
    bool fixed = false;
    for (const auto& f : sc.request.fixed) fixed = fixed || f.name == st.name;
    if (fixed) {
      std::cerr << format(Diagnostic{Severity::error, at,
                                     "parameter '" + st.name + "' is folded into the generated code by the scene's fixed:",
                                     "a fixed parameter is a constant of the compiled code; --set sets the others"})
                << "\n";
      ok = false;
    } else if (!set_in(sc.parameters) && !set_in(sc.initial)) {
      (model.index_of_parameter(st.name) >= 0 ? sc.parameters : sc.initial).push_back({st.name, st.value, at});
    }
  }
  return ok;
}

// The model file's quasi-velocity rows (Eq. 19) as SpeedRows, for initial: values in the model's
// own speeds when the compiled formulation's state does not hold them; nullopt when the model has
// none (a Hadamard form's speeds are rates, which bind_scene reads as such).
std::optional<SpeedRows> speed_rows_of(const Scene& scene, const CompiledModel& model) {
  Diagnostics ignored;  // the scene was checked against the model already
  auto spec = maggi::parse_model(scene.model_path, ignored, &scene.request);
  if (!spec || spec->quasi_velocities.empty()) return std::nullopt;
  bool needed = false;
  for (const auto& w : spec->quasi_velocities) needed = needed || model.index_of_state(w.name) < 0;
  if (!needed) return std::nullopt;
  auto shared = std::make_shared<maggi::ModelSpec>(std::move(*spec));
  SpeedRows rows;
  for (const auto& w : shared->quasi_velocities) rows.names.push_back(w.name);
  rows.rows = [shared, names = model.parameter_names](double t, const double* q, const double* p, double* c) {
    const auto value = [](const GiNaC::ex& e) { return GiNaC::ex_to<GiNaC::numeric>(e.evalf()).to_double(); };
    GiNaC::exmap at{{shared->t, t}}, rest;
    for (std::size_t i = 0; i < shared->coordinates.size(); ++i) {
      at[shared->coordinates[i].q] = q[i];
      rest[shared->coordinates[i].qd] = 0;
    }
    for (const auto& par : shared->parameters)
      for (std::size_t j = 0; j < names.size(); ++j)
        if (names[j] == par.name) at[par.sym] = p[j];
    const std::size_t n = shared->coordinates.size();
    for (std::size_t b = 0; b < shared->quasi_velocities.size(); ++b) {
      const GiNaC::ex w = shared->quasi_velocities[b].expr.value.subs(at);  // linear in the q'
      for (std::size_t i = 0; i < n; ++i) c[b * (n + 1) + i] = value(w.diff(shared->coordinates[i].qd).subs(rest));
      c[b * (n + 1) + n] = value(w.subs(rest));
    }
  };
  return rows;
}

}  // namespace

namespace {

// The skeleton of templates/model.hpp.in: a memoized header without it was cut short or is not ours.
bool looks_like_our_header(const std::string& h) {
  const auto tail = h.size() > 256 ? h.size() - 256 : 0;
  return h.rfind("// ", 0) == 0 && h.find("#pragma once") != std::string::npos &&
         h.find("\nnamespace ") != std::string::npos && h.find("}  // namespace ", tail) != std::string::npos &&
         h.back() == '\n';
}

}  // namespace

std::optional<ModelSources> memoized_model(const std::string& model_path, const maggi::HeaderOptions& options,
                                           const std::string& cache_dir, std::string* diagnostics,
                                           std::string* damaged) {
  if (damaged) damaged->clear();
  const auto emit = [&]() -> std::optional<ModelSources> {
    maggi::Diagnostics diags;
    auto e = maggi::emit_model_for(model_path, diags, options);
    if (!e) {
      if (diagnostics) *diagnostics = maggi::format(diags);
      return std::nullopt;
    }
    return ModelSources{std::move(e->header), std::move(e->tape)};
  };
  const auto model_text = read_text(model_path);
  const std::string exe = executable_identity();
  if (!model_text || exe.empty()) return emit();
  // the scene's file name is in the key: the header's comments name the scene (the compiled
  // object's key, code_identity, leaves comments out, so such scenes still share one object)
  const std::uint64_t key = content_hash(*model_text + "\x1f" + options.cache_key() + "\x1f" + exe);
  const std::filesystem::path dir = std::filesystem::path(cache_dir) / "headers";
  const std::filesystem::path memo_h = dir / fmt::format("{:016x}.hpp", key);
  const std::filesystem::path memo_t = dir / fmt::format("{:016x}.tape", key);
  auto header = read_text(memo_h.string());
  auto tape_text = read_text(memo_t.string());
  if (header && tape_text) {
    std::string why;
    if (!looks_like_our_header(*header)) why = memo_h.string() + " is not a maggi-gen header (truncated or overwritten)";
    else if (!tape::parse_tape(*tape_text, &why)) why = memo_t.string() + " is " + why;
    if (why.empty()) return ModelSources{std::move(*header), std::move(*tape_text)};
    if (damaged) *damaged = why;
  }
  auto sources = emit();
  if (sources) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    std::string error;
    // a failed memo only costs time; the tape last, so a header without its tape is re-emitted
    maggi::write_atomically(memo_h.string(), sources->header, error);
    maggi::write_atomically(memo_t.string(), sources->tape, error);
  }
  return sources;
}

std::optional<std::string> memoized_model_header(const std::string& model_path,
                                                 const maggi::HeaderOptions& options,
                                                 const std::string& cache_dir,
                                                 std::string* diagnostics) {
  auto sources = memoized_model(model_path, options, cache_dir, diagnostics);
  if (!sources) return std::nullopt;
  return std::move(sources->header);
}

bool valid_backend(const std::string& name) {
  return name == "auto" || name == "compiled" || name == "interpreted";
}

std::optional<Session> open_session(const SessionRequest& req, int* exit_code) {
  Diagnostics diags;
  auto scene = load_scene(req.scene_path, diags, req.purpose);
  if (!scene) {
    std::cerr << format(diags);
    *exit_code = kBadInput;
    return std::nullopt;
  }

  if (req.t_end) scene->t_end = *req.t_end;
  if (!req.formulation.empty()) scene->formulation = req.formulation;
  if (req.full_model) {
    for (const auto& f : scene->request.fixed) {
      char* end = nullptr;
      const double v = std::strtod(f.text.c_str(), &end);
      if (end == f.text.c_str() || *end != '\0') {
        diags.error(f.at, fmt::format("fixed: {} = {} is not a plain number", f.name, f.text),
                    "give it as a decimal number to compare the full model with the specialized one");
        std::cerr << format(diags);
        *exit_code = kBadInput;
        return std::nullopt;
      }
      scene->parameters.push_back(NamedValue{f.name, v, f.at});
    }
    scene->request.fixed.clear();
    // every output kernel the model allows (a model without constraints has no residuals)
    for (const bool residuals : {true, false}) {
      Scene trial = *scene;
      trial.request.outputs.reactions = trial.request.outputs.energy = true;
      trial.request.outputs.residuals = trial.request.outputs.residuals || residuals;
      Diagnostics quiet;
      if (scene_specialization(trial, quiet)) {
        scene->request = trial.request;
        break;
      }
    }
  }
  if (!valid_backend(req.backend)) {
    std::cerr << "error: unknown backend '" << req.backend << "'\n  hint: --backend auto, compiled or interpreted\n";
    *exit_code = kUsage;
    return std::nullopt;
  }
  Session s;
  s.build_options = BuildOptions::defaults();
  // the kernel set: what the integrator and the caller use (the rest comes from the tape evaluator)
  std::optional<Method> method = req.method.empty() ? std::optional<Method>(scene->integrator.method)
                                                    : method_from_name(req.method);
  s.build_options.jacobian = req.jacobian || (method && (*method == Method::rosenbrock4 || is_cvode(*method)));
  s.build_options.long_double = req.long_double;

  const auto settings = parse_settings(req.settings);
  if (!settings) {
    *exit_code = kUsage;
    return std::nullopt;
  }
  std::optional<std::string> header;
  std::optional<tape::Tape> tp;
  std::string name;
  std::optional<maggi::Specialization> specialization;
  if (!req.header_path.empty()) {
    if (req.backend == "interpreted") {
      std::cerr << "error: --backend interpreted evaluates the model's tape, and --header gives no model\n"
                << "  hint: drop --header (the scene's model is derived), or use --backend compiled\n";
      *exit_code = kUsage;
      return std::nullopt;
    }
    if (!scene->request.all_effects || !scene->request.fixed.empty())
      diags.warning(scene->request.effects_at.line ? scene->request.effects_at : scene->request.fixed_at,
                    "the scene's effects: and fixed: shape a generated header; --header " + req.header_path +
                        " is used as it is",
                    "generate the header with maggi-gen MODEL --scene " + scene->path + " -o FILE");
    header = read_text(req.header_path);
    if (!header) {
      std::cerr << req.header_path << ": error: cannot read the header\n";
      *exit_code = kBadInput;
      return std::nullopt;
    }
    name = namespace_of(*header);
    // a given header has no tape to take missing kernels from: compile them all
    s.build_options.jacobian = s.build_options.long_double = true;
  } else {
    if (req.purpose == ScenePurpose::linearize) {
      // the analysis needs f(q,t), a q' + a_t and T: asked for where the model allows them (a
      // model without constraints has no residuals; try quietly, keep what the scene asked else)
      for (const bool residuals : {true, false}) {
        Scene trial = *scene;
        trial.request.outputs.residuals = trial.request.outputs.residuals || residuals;
        trial.request.outputs.energy = true;
        Diagnostics quiet;
        if (scene_specialization(trial, quiet)) {
          scene->request = trial.request;
          break;
        }
      }
    }
    // checked on every run (a cached header says nothing about the scene's names)
    specialization = scene_specialization(*scene, diags);
    std::cerr << format(diags);
    if (!specialization) {
      *exit_code = kBadInput;
      return std::nullopt;
    }
    diags = Diagnostics{};
    std::string diagnostics, damaged;
    maggi::HeaderOptions options;
    options.formulation = scene->formulation;
    options.scene = scene->request;
    auto sources = memoized_model(scene->model_path, options, default_cache_dir(), &diagnostics, &damaged);
    if (!damaged.empty())
      std::cerr << "warning: damaged cache entry: " << damaged << "; derived again and replaced\n";
    if (!sources) {
      std::cerr << diagnostics;
      Diagnostic d{Severity::error, scene->model_at, "the model '" + scene->model_path + "' has errors",
                   "fix the model file (see the messages above)"};
      std::cerr << format(d) << "\n";
      *exit_code = kBadInput;
      return std::nullopt;
    }
    std::string why;
    tp = tape::parse_tape(sources->tape, &why);
    if (!tp) {
      std::cerr << "error: the model's tape: " << why << "\n  hint: this is a bug in maggi-gen; please report it\n";
      *exit_code = kCompileFailed;
      return std::nullopt;
    }
    header = std::move(sources->header);
    name = model_name(scene->model_path);
    if (name.empty()) name = namespace_of(*header);
  }

  std::string error;
  std::shared_ptr<const CompiledModel> model;
  const std::string backend = req.header_path.empty() ? req.backend : "compiled";
  if (backend == "interpreted") {
    model = interpreted_model(*tp, &error);
    s.backend_reason = "--backend interpreted: the tape evaluator, no compiler";
  } else if (backend == "compiled") {
    model = build_model(*header, name, s.build_options, &s.build, &error);
    s.object = model;
    if (model && tp) model = completed_model(model, *tp, &error);
    s.backend_reason = s.build.cache_hit ? "the cached object" : fmt::format("compiled now ({:.2f} s)", s.build.seconds);
    if (!req.header_path.empty()) s.backend_reason += "; --header gives no tape, so every kernel is compiled";
    if (!s.build.rebuilt.empty())
      s.backend_reason += "; the cached object was damaged (" + s.build.rebuilt + ") and has been rebuilt";
  } else {
    std::string damaged;
    model = load_cached(*header, name, s.build_options, &s.build, &damaged);
    if (model) {
      s.object = model;
      model = completed_model(model, *tp, &error);
      s.backend_reason = "auto: the cached object";
    } else {
      model = interpreted_model(*tp, &error);
      std::string started;
      const bool background = start_background_build(*header, name, s.build_options, &started);
      s.build.directory = cache_entry(*header, name, s.build_options);
      s.backend_reason = background ? "auto: no compiled object in the cache yet; the tape evaluator runs now and " +
                                          s.build_options.compiler + " compiles " + s.build.directory +
                                          " in the background for the next run"
                                    : "auto: no compiled object in the cache, and " + started;
      if (!damaged.empty()) {
        s.backend_reason += "; the cached object was damaged (" + damaged + "), removed and rebuilt in the background";
        s.build.rebuilt = damaged;
      }
    }
  }
  if (!model) {
    std::cerr << "error: " << error << "\n";
    *exit_code = kCompileFailed;
    return std::nullopt;
  }
  s.backend = model->backend;
  if (!apply_settings(*settings, *scene, *model)) {
    *exit_code = kUsage;
    return std::nullopt;
  }
  const auto speed_rows = req.header_path.empty() ? speed_rows_of(*scene, *model) : std::nullopt;
  auto problem = bind_scene(*scene, model, diags, specialization ? &*specialization : nullptr,
                            speed_rows ? &*speed_rows : nullptr);
  std::cerr << format(diags);
  if (!problem) {
    *exit_code = kBadInput;
    return std::nullopt;
  }
  s.formulation_choice = formulation_choice_of(*header);
  s.specialization = std::move(specialization);
  s.tape = std::move(tp);
  s.speed_rows = speed_rows;
  s.scene = std::move(*scene);
  s.problem = std::move(*problem);
  *exit_code = kOk;
  return s;
}

}  // namespace maggi::run
