#include "run/session.hpp"

#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <regex>
#include <sstream>

#include <fmt/format.h>

#include "driver/pipeline.hpp"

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

// This executable, by size and modification time: a rebuilt pipeline may emit other code.
std::string executable_identity() {
  struct stat st {};
  if (::stat("/proc/self/exe", &st) != 0) return {};
  return fmt::format("{}:{}.{}", st.st_size, st.st_mtim.tv_sec, st.st_mtim.tv_nsec);
}

}  // namespace

std::optional<std::string> memoized_model_header(const std::string& model_path,
                                                 const maggi::HeaderOptions& options,
                                                 const std::string& cache_dir,
                                                 std::string* diagnostics) {
  const auto model_text = read_text(model_path);
  const std::string exe = executable_identity();
  if (!model_text || exe.empty()) return emit_model_header(model_path, options, diagnostics);
  const std::uint64_t key = content_hash(*model_text + "\x1f" + options.cache_key() + "\x1f" + exe);
  const std::filesystem::path memo =
      std::filesystem::path(cache_dir) / "headers" / fmt::format("{:016x}.hpp", key);
  if (auto text = read_text(memo.string())) return text;
  auto header = emit_model_header(model_path, options, diagnostics);
  if (header) {
    std::error_code ec;
    std::filesystem::create_directories(memo.parent_path(), ec);
    std::string error;
    maggi::write_atomically(memo.string(), *header, error);  // a failed memo only costs time
  }
  return header;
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
  std::optional<std::string> header;
  std::string name;
  std::optional<maggi::Specialization> specialization;
  if (!req.header_path.empty()) {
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
    std::string diagnostics;
    maggi::HeaderOptions options;
    options.formulation = scene->formulation;
    options.scene = scene->request;
    header = memoized_model_header(scene->model_path, options, default_cache_dir(), &diagnostics);
    if (!header) {
      std::cerr << diagnostics;
      Diagnostic d{Severity::error, scene->model_at, "the model '" + scene->model_path + "' has errors",
                   "fix the model file (see the messages above)"};
      std::cerr << format(d) << "\n";
      *exit_code = kBadInput;
      return std::nullopt;
    }
    name = model_name(scene->model_path);
    if (name.empty()) name = namespace_of(*header);
  }

  Session s;
  s.build_options = BuildOptions::defaults();
  std::string error;
  auto model = build_model(*header, name, s.build_options, &s.build, &error);
  if (!model) {
    std::cerr << "error: " << error << "\n";
    *exit_code = kCompileFailed;
    return std::nullopt;
  }
  auto problem = bind_scene(*scene, model, diags, specialization ? &*specialization : nullptr);
  std::cerr << format(diags);
  if (!problem) {
    *exit_code = kBadInput;
    return std::nullopt;
  }
  s.specialization = std::move(specialization);
  s.scene = std::move(*scene);
  s.problem = std::move(*problem);
  *exit_code = kOk;
  return s;
}

}  // namespace maggi::run
