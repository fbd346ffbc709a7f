#include "driver/pipeline.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <sys/personality.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <sstream>

#include "derive/derive.hpp"
#include "emit/emit.hpp"
#include "optimize/optimize.hpp"
#include "parse/parse.hpp"

namespace maggi {

using namespace GiNaC;

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

long peak_rss_bytes() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_maxrss * 1024L;
}

// Plain-text form for the terminal: q' and v' instead of internal names.
std::string plain(const ex& e, const MaggiSystem& s) {
  exmap m;
  for (int i = 0; i < s.n; ++i) {
    m[s.qd[i]] = symbol(s.q[i].get_name() + "'");
    m[s.qdd[i]] = symbol(s.q[i].get_name() + "''");
  }
  for (int b = 0; b < s.k; ++b) {
    if (s.hadamard) {
      std::string q = s.speed_names[b].substr(0, s.speed_names[b].size() - 4);
      m[s.w[b]] = symbol(q + "'");
      m[s.wd[b]] = symbol(q + "''");
    } else {
      m[s.wd[b]] = symbol(s.speed_names[b] + "'");
    }
  }
  std::ostringstream os;
  os << e.subs(m);
  return os.str();
}

std::string names(const std::vector<std::string>& v) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i];
  return s;
}

// True when the singular set depends on the configuration or time (not only on parameters).
bool depends_on_configuration(const SingularSet& s, const MaggiSystem& sys) {
  if (s.expression.has(sys.t)) return true;
  for (const auto& q : sys.q)
    if (s.expression.has(q)) return true;
  return false;
}

std::string json_string(const std::string& v) {
  std::string o = "\"";
  for (char c : v) {
    if (c == '"' || c == '\\') o += '\\';
    if (c == '\n') {
      o += "\\n";
      continue;
    }
    o += c;
  }
  return o + "\"";
}

// Each singular set with its full expression (the summary and the header state the short form).
// The operations of reactions that the header spells out: its own only when it shares a split
// rhs's part functions (emit_header.cpp), else all of them (its copy of rhs's temporaries too).
int emitted_reaction_ops(const KernelSet& ks, int split_at) {
  const Kernel& r = ks.reactions;
  if (r.base_body == 0 || ks.rhs.body.size() <= static_cast<size_t>(std::max(split_at, 1))) return r.ops;
  int shared = 0;
  for (size_t i = 0; i < r.base_body; ++i) shared += count_ops(r.body[i].rhs);
  return r.ops - shared;
}

// The summary's line on how the jacobian is formed, and why.
std::string jacobian_line(const KernelSet& ks, const std::string& choice) {
  if (ks.jacobian_symbolic) return fmt::format("  jacobian: symbolic, {} operations\n", ks.jacobian.ops);
  std::vector<std::string> why;
  if (ks.jacobian.ops > 0)
    why.push_back(fmt::format("the symbolic one has {} operations, {:.1f}x rhs{}", ks.jacobian.ops,
                              double(ks.jacobian.ops) / std::max(ks.rhs.ops, 1),
                              choice == "auto" ? ", over the 4x of --jacobian auto" : ""));
  else if (choice == "auto")
    why.push_back("the model is too large for a symbolic one");
  if (choice != "auto")
    why.push_back("--jacobian " + choice);
  else if (ks.jacobian_tape)
    why.push_back(
        fmt::format("rhs has {} > {} operations: its tape is differentiated, not a second copy of its code",
                    ks.rhs.ops, kTapeJacobianMinOps));
  return fmt::format("  jacobian: forward-mode AD of rhs{} ({})\n", ks.jacobian_tape ? " on its tape" : "",
                     fmt::join(why, "; "));
}

std::string singular_json(const MaggiSystem& sys) {
  std::string s;
  for (const auto& set : sys.singular) {
    std::ostringstream simplest, full;
    simplest << set.expression;
    full << (set.full.is_zero() ? set.expression : set.full);
    s += fmt::format("{}{{\"what\": {}, \"where\": {}, \"expression\": {}, \"full_expression\": {}}}", s.empty() ? "" : ", ",
                     json_string(set.what), json_string(set.where()), json_string(simplest.str()), json_string(full.str()));
  }
  return s;
}

// Derive in the formulation asked for; "auto" derives the model's own and falls back to the null
// space when that one has a singular set in the configuration (issue 6: no 0/0 where users simulate).
// The result says why it is in its formulation (formulation_choice: the header, simulate's summary).
std::optional<MaggiSystem> derive_as(ModelSpec& spec, const std::string& formulation, Diagnostics& diags,
                                     const DeriveOptions& options = {}) {
  if (formulation == "maggi") spec.formulation = Formulation::maggi;
  if (formulation == "null_space") spec.formulation = Formulation::null_space;
  auto sys = derive(spec, diags, options);
  if (!sys) return sys;
  const auto kind = [](const MaggiSystem& s) {
    return std::string(s.formulation == Formulation::null_space ? "null_space" : s.hadamard ? "hadamard" : "maggi");
  };
  if (formulation != "auto") {
    sys->formulation_choice = kind(*sys) + (formulation.empty() ? " (the model's formulation)" : " (asked for)");
    return sys;
  }
  if (sys->formulation == Formulation::null_space || sys->m == 0) {
    sys->formulation_choice =
        kind(*sys) + (sys->m == 0 ? " (auto: the model has no constraints)" : " (auto: the model's own)");
    return sys;
  }
  std::vector<std::string> singular;
  for (const auto& s : sys->singular)
    if (depends_on_configuration(s, *sys)) {
      std::ostringstream e;
      e << s.expression;
      singular.push_back(fmt::format("{} ({}), zero at {}", e.str(), s.what, s.where()));
    }
  if (singular.empty()) {
    sys->formulation_choice = kind(*sys) + " (auto: the model's own; it divides by nothing that depends on q or t)";
    return sys;
  }
  const std::string own = kind(*sys);
  spec.formulation = Formulation::null_space;
  sys = derive(spec, diags, options);
  if (sys)
    sys->formulation_choice = fmt::format(
        "null_space (auto: the model's {} form divides by {}; formulation: maggi keeps that form where the "
        "motion avoids the set)",
        own, names(singular));
  return sys;
}

}  // namespace

bool write_atomically(const std::string& path, const std::string& text, std::string& error) {
  return write_all_atomically({{path, text}}, error);
}

bool write_all_atomically(const std::vector<std::pair<std::string, std::string>>& files, std::string& error) {
  namespace fs = std::filesystem;
  std::vector<fs::path> tmps;
  std::error_code ec;
  auto discard = [&] {
    for (const auto& t : tmps) fs::remove(t, ec);
  };
  // Every temporary first: a file that cannot be written leaves every target as it was.
  for (const auto& [path, text] : files) {
    fs::path target(path);
    fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
    if (!fs::is_directory(dir, ec)) {
      error = fmt::format("cannot write {}: folder {} does not exist", path, dir.string());
      discard();
      return false;
    }
    if (fs::is_directory(target, ec)) {
      error = fmt::format("cannot write {}: it is a folder", path);
      discard();
      return false;
    }
    fs::path tmp = dir / fmt::format(".{}.tmp.{}", target.filename().string(), ::getpid());
    std::ofstream out(tmp, std::ios::binary);
    if (out) tmps.push_back(tmp);
    out << text;
    out.close();
    if (!out) {
      error = fmt::format("cannot write {}: {}", path, std::strerror(errno));
      discard();
      return false;
    }
  }
  for (size_t i = 0; i < files.size(); ++i) {
    fs::rename(tmps[i], files[i].first, ec);
    if (ec) {
      error = fmt::format("cannot rename {} to {}: {}", tmps[i].string(), files[i].first, ec.message());
      for (size_t j = i; j < tmps.size(); ++j) fs::remove(tmps[j], ec);
      return false;
    }
  }
  return true;
}

int run_pipeline(const Options& opt, std::ostream& out, Diagnostics& diags) {
  auto t0 = Clock::now();
  std::optional<SceneRequest> request;
  std::string formulation = opt.formulation;
  if (!opt.scene.empty()) {
    request = load_scene_request(opt.scene, diags);
    if (!request) return kModelError;
    // the scene's formulation (default auto), as simulate takes it, unless --formulation says otherwise
    if (opt.formulation.empty()) formulation = request->formulation.empty() ? "auto" : request->formulation;
    namespace fs = std::filesystem;
    std::error_code ec;
    if (!request->model_file.empty() && !fs::equivalent(request->model_file, opt.model, ec))
      diags.warning({opt.scene, 1, 1},
                    fmt::format("the scene is for model {}, the header is generated for {}", request->model_file,
                                opt.model),
                    "give the scene's model file, or check that the scene's effect and parameter names fit");
  }
  auto spec = parse_model(opt.model, diags, request ? &*request : nullptr);
  double t_parse = seconds_since(t0);
  if (!spec) return kModelError;
  if (!opt.namespace_name.empty()) {
    const std::string& ns = opt.namespace_name;
    if (auto why = namespace_name_problem(ns); !why.empty()) {
      diags.error({"--namespace", 0, 0}, fmt::format("namespace '{}' {}", ns, why),
                  fmt::format("choose another name for the emitted namespace, e.g. {}",
                              namespace_name_problem(ns + "_model").empty() ? ns + "_model" : "my_model"));
      return kUsageError;
    }
    spec->name = ns;
  }
  if (opt.stop_after == Stage::parse) {
    out << fmt::format("parsed {}: model '{}', {} coordinates, {} constraints, {} parameters, {} inputs\n", opt.model,
                       spec->name, spec->n(), spec->m(), spec->parameters.size(), spec->inputs.size());
    return kOk;
  }
  auto t1 = Clock::now();
  std::optional<MaggiSystem> sys;
  try {
    DeriveOptions derive_options;
    derive_options.simplify = !opt.no_simplify;
    derive_options.reduce_unit_norm = !opt.no_norm_reduction;
    sys = derive_as(*spec, formulation, diags, derive_options);
  } catch (const std::exception& e) {
    diags.error({opt.model, 1, 1}, std::string("derivation failed: ") + e.what(),
                "an expression of the model is undefined where the derivation evaluates it (a division by zero or "
                "a pole once the constraints are applied); if the model looks valid, please report it");
  }
  double t_derive = seconds_since(t1);
  if (!sys) return kModelError;
  auto summary = [&] {
    if (opt.quiet) return;
    out << fmt::format("maggi-gen {}: {} -> model '{}'\n", kVersion, opt.model, sys->name);
    std::vector<std::string> qn;
    for (const auto& c : spec->coordinates) qn.push_back(c.name);
    auto plural = [](int k, const char* word) { return fmt::format("{} {}{}", k, word, k == 1 ? "" : "s"); };
    if (sys->formulation == Formulation::null_space)
      out << fmt::format("  n = {} ({}), m = {}, null-space formulation: state (q, q'), {} of freedom\n",
                         plural(sys->n, "coordinate"), names(qn), plural(sys->m, "constraint"),
                         plural(sys->n - sys->m, "degree"));
    else
      out << fmt::format("  n = {} ({}), m = {}, {} ({})\n", plural(sys->n, "coordinate"), names(qn),
                         plural(sys->m, "constraint"), plural(sys->k, "independent speed"), names(sys->speed_names));
    out << "  solve of a: " << sys->strategy << "\n";
    out << "  formulation: " << sys->formulation_choice << "\n";
    const Specialization& sp = spec->specialization;
    if (!sp.scene_file.empty()) {
      std::vector<std::string> folded;
      for (const auto& f : sp.folded) folded.push_back(f.name + " = " + f.text);
      out << fmt::format("  scene {}: effects {}{}{}\n", sp.scene_file, sp.enabled.empty() ? "none" : names(sp.enabled),
                         sp.disabled.empty() ? "" : " (compiled out: " + names(sp.disabled) + ")",
                         folded.empty() ? "" : "; fixed " + names(folded));
    } else if (!sp.enabled.empty()) {
      out << "  effects: " << names(sp.enabled) << "\n";
    }
    if (sys->singular.empty()) out << "  singular sets: none\n";
    for (const auto& s : sys->singular)
      out << "  singular set: " << s.what << ": " << s.where() << "\n";
    if (!sys->maggi_closed.empty()) {
      out << "  kinematics (20):\n";
      for (int i = 0; i < sys->n; ++i) out << "    " << qn[i] << "' = " << plain(sys->qd_closed[i], *sys) << "\n";
      out << "  Maggi's equations (35b):\n";
      for (const auto& e : sys->maggi_closed) out << "    0 = " << plain(e, *sys) << "\n";
      if (sys->m > 0) out << "  reactions (50):\n";
      for (int j = 0; j < sys->m; ++j) out << "    " << reaction_name(*sys, j) << " = " << plain(sys->reaction_closed[j], *sys) << "\n";
    }
  };
  if (opt.stop_after == Stage::derive) {
    summary();
    out << fmt::format("  {} named intermediate quantities\n", sys->steps.size());
    return kOk;
  }
  auto t2 = Clock::now();
  const JacobianChoice jc = opt.jacobian == "symbolic" ? JacobianChoice::symbolic
                            : opt.jacobian == "ad"     ? JacobianChoice::forward_ad
                            : opt.jacobian == "tape"   ? JacobianChoice::tape_ad
                                                       : JacobianChoice::automatic;
  KernelSet ks = optimize(*sys, spec->specialization.outputs, jc);
  double t_opt = seconds_since(t2);
  if (opt.stop_after == Stage::optimize) {
    summary();
    for (const Kernel* k : {&ks.rhs, &ks.reactions, &ks.kinematics, &ks.kinetic_energy, &ks.constraint_residuals})
      if (!k->name.empty())
        out << fmt::format("  kernel {}: {} temporaries, {} outputs, {} operations\n", k->name, k->body.size(),
                         k->outputs.size(), k->ops);
    return kOk;
  }
  auto t3 = Clock::now();
  std::string header, latex;
  try {
    if (!opt.output.empty() || opt.stop_after == Stage::emit) header = emit_header(*spec, *sys, ks, opt.split_at);
    if (opt.latex || opt.latex_doc) latex = emit_latex(*spec, *sys, opt.latex_doc);
  } catch (const std::range_error& e) {
    diags.error({opt.model, 1, 1}, std::string("cannot emit the equations: ") + e.what(),
                "the model's constants combine beyond double; change the units so they stay near 1");
    return kModelError;
  } catch (const std::exception& e) {
    diags.error({opt.model, 1, 1}, std::string("emission failed: ") + e.what(),
                "this is a bug in maggi-gen if the model file is valid; please report it with the model");
    return kModelError;
  }
  double t_emit = seconds_since(t3);
  double total = seconds_since(t0);
  // The header and the stats are written together or not at all (temporaries, then renames).
  std::vector<std::pair<std::string, std::string>> files;
  if (!opt.output.empty()) files.emplace_back(opt.output, header);
  if (!opt.stats.empty()) {
    std::string json = fmt::format(
        "{{\"model\": \"{}\", \"n\": {}, \"m\": {}, \"parse_s\": {:.6f}, \"derive_s\": {:.6f}, "
        "\"optimize_s\": {:.6f}, "
        "\"emit_s\": {:.6f}, \"total_s\": {:.6f}, \"ops_after_cse\": {}, \"ops_reactions\": {}, "
        "\"ops_all_kernels\": {}, "
        "\"peak_rss_bytes\": {}, \"strategy\": \"{}\", \"scene\": \"{}\", \"jacobian_kind\": \"{}\", "
        "\"singular_sets\": [{}]}}\n",
        sys->name, sys->n, sys->m, t_parse, t_derive, t_opt, t_emit, total, ks.rhs.ops, ks.reactions.ops,
        ks.rhs.ops + emitted_reaction_ops(ks, opt.split_at) + ks.kinematics.ops + ks.kinetic_energy.ops +
            ks.constraint_residuals.ops + (ks.jacobian_symbolic ? ks.jacobian.ops : 0),
        peak_rss_bytes(), sys->strategy, opt.scene, jacobian_kind(ks), singular_json(*sys));
    files.emplace_back(opt.stats, json);
  }
  if (!files.empty()) {
    std::string err;
    if (!write_all_atomically(files, err)) {
      diags.error({opt.output.empty() ? opt.stats : opt.output, 0, 0}, err,
                  "check that the output folders exist and are writable; nothing was written");
      return kIoError;
    }
  }
  if (opt.latex || opt.latex_doc) {
    out << latex;
  } else {
    summary();
    if (!opt.quiet) {
      out << (ks.outputs.reactions ? fmt::format("  operations after CSE: rhs {}, reactions {}\n", ks.rhs.ops, ks.reactions.ops)
                                   : fmt::format("  operations after CSE: rhs {} (no reactions emitted)\n", ks.rhs.ops));
      out << jacobian_line(ks, opt.jacobian);
      out << fmt::format("  time: parse {:.3f} s, derive {:.3f} s, optimize {:.3f} s, emit {:.3f} s\n", t_parse,
                         t_derive, t_opt, t_emit);
      out << (opt.output.empty() ? std::string("  no header written (give -o FILE.hpp)\n")
                                 : fmt::format("  header written to {}\n", opt.output));
    }
  }
  return kOk;
}

void ensure_reproducible_term_order(int argc, char** argv) {
  (void)argc;
  int current = personality(0xffffffff);
  if (current == -1 || (current & ADDR_NO_RANDOMIZE)) return;
  if (std::getenv("MAGGI_NO_REEXEC")) return;
  if (personality(static_cast<unsigned long>(current | ADDR_NO_RANDOMIZE)) == -1) return;
  setenv("MAGGI_NO_REEXEC", "1", 1);  // never loop, whatever the kernel does with the flag
  execv("/proc/self/exe", argv);
  // exec failed: carry on with the order as it comes
}

std::optional<Specialization> specialization_for(const std::string& model_path, const SceneRequest& request,
                                                 Diagnostics& diags) {
  auto spec = parse_model(model_path, diags, &request);
  if (!spec) return std::nullopt;
  return spec->specialization;
}

std::optional<std::string> emit_header_for(const std::string& model_path, Diagnostics& diags,
                                           const HeaderOptions& options) {
  auto spec = parse_model(model_path, diags, options.scene ? &*options.scene : nullptr);
  if (!spec) return std::nullopt;
  std::optional<MaggiSystem> sys;
  try {
    sys = derive_as(*spec, options.formulation, diags);
    if (!sys) return std::nullopt;
    return emit_header(*spec, *sys, optimize(*sys, spec->specialization.outputs));
  } catch (const std::exception& e) {
    diags.error({model_path, 0, 0}, std::string("derivation failed: ") + e.what());
    return std::nullopt;
  }
}

std::optional<EmittedModel> emit_model_for(const std::string& model_path, Diagnostics& diags,
                                           const HeaderOptions& options) {
  auto spec = parse_model(model_path, diags, options.scene ? &*options.scene : nullptr);
  if (!spec) return std::nullopt;
  try {
    auto sys = derive_as(*spec, options.formulation, diags);
    if (!sys) return std::nullopt;
    const KernelSet ks = optimize(*sys, spec->specialization.outputs);
    return EmittedModel{emit_header(*spec, *sys, ks), tape::serialize(emit_tape(*spec, *sys, ks))};
  } catch (const std::exception& e) {
    diags.error({model_path, 0, 0}, std::string("derivation failed: ") + e.what(),
                "this is a bug in maggi-gen if the model file is valid; please report it with the model");
    return std::nullopt;
  }
}

}  // namespace maggi
