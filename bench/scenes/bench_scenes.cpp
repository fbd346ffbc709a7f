// Scene specialization benchmark (a benchmark, not a test): for each shipped scene, the
// operations after CSE of the header specialized to the scene and of the full model (from each
// header's own count line), and the rhs time per call of both, measured side by side in this one
// run (interleaved batches through the same C-ABI entry points, median over batches), printed as
// ratios full / specialized. The full model runs with the fixed parameters at their values and the
// disabled effects' inputs at zero, their parameters at the defaults (which zero the shipped
// models' effects), i.e. the same motion (tests/run/test_specialization checks that).
//   bench/scenes/run.sh [--batches N] [--min-batch SECONDS]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <regex>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "driver/pipeline.hpp"
#include "run/compiled_model.hpp"
#include "run/scene.hpp"
#include "run/session.hpp"

using namespace maggi::run;
namespace fs = std::filesystem;

namespace {

struct Ops {
  long rhs = 0, all = 0;
};

// "// Operations after common-subexpression elimination: rhs 120, reactions (not emitted), ..."
Ops ops_of(const std::string& header) {
  Ops o;
  const auto at = header.find("// Operations after common-subexpression elimination:");
  const std::string line = header.substr(at, header.find('\n', at) - at);
  static const std::regex item(R"(([a-z_]+) (\d+))");
  for (auto it = std::sregex_iterator(line.begin(), line.end(), item); it != std::sregex_iterator(); ++it) {
    const long v = std::stol((*it)[2]);
    if ((*it)[1] == "rhs") o.rhs = v;
    o.all += v;
  }
  return o;
}

// Seconds per call over `iters` calls; each call feeds back into the state so none is hoisted.
double per_call(const Kernels<double>& k, std::vector<double> x, const std::vector<double>& p,
                const std::vector<double>& u, long iters) {
  std::vector<double> xd(x.size());
  const auto t0 = std::chrono::steady_clock::now();
  std::size_t j = 0;
  for (long i = 0; i < iters; ++i) {
    k.rhs(0.5, x.data(), p.data(), u.data(), xd.data());
    x[j] += 1e-12 * xd[j];
    if (++j == x.size()) j = 0;
  }
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / double(iters);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  maggi::ensure_reproducible_term_order(argc, argv);  // the same headers (and counts) as maggi-gen emits
  int batches = 15;
  double min_batch = 0.05;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::string(argv[i]) == "--batches") batches = std::atoi(argv[i + 1]);
    if (std::string(argv[i]) == "--min-batch") min_batch = std::atof(argv[i + 1]);
  }
  std::vector<std::string> scenes;
  for (const auto& e : fs::directory_iterator(std::string(MAGGI_SOURCE_DIR) + "/models/scenes"))
    if (e.path().extension() == ".yaml") scenes.push_back(e.path().string());
  std::sort(scenes.begin(), scenes.end());

  fmt::print("{:<22} {:>9} {:>9} {:>6}   {:>9} {:>9} {:>6}   {:>9} {:>9} {:>6}\n", "scene", "rhs ops", "", "",
             "all ops", "", "", "rhs ns", "", "");
  fmt::print("{:<22} {:>9} {:>9} {:>6}   {:>9} {:>9} {:>6}   {:>9} {:>9} {:>6}\n", "", "full", "scene", "ratio",
             "full", "scene", "ratio", "full", "scene", "ratio");
  for (const auto& path : scenes) {
    maggi::Diagnostics diags;
    auto sc = load_scene(path, diags);
    auto sp = sc ? scene_specialization(*sc, diags) : std::nullopt;
    if (!sp) {
      fmt::print(stderr, "{}", maggi::format(diags));
      return 1;
    }
    maggi::HeaderOptions full_options, spec_options;
    full_options.formulation = spec_options.formulation = sc->formulation;
    spec_options.scene = sc->request;
    std::string error;
    const auto h_full = memoized_model_header(sc->model_path, full_options, default_cache_dir(), &error);
    const auto h_spec = memoized_model_header(sc->model_path, spec_options, default_cache_dir(), &error);
    if (!h_full || !h_spec) {
      fmt::print(stderr, "{}", error);
      return 1;
    }
    const std::string name = model_name(sc->model_path);
    auto full = build_model(*h_full, name, BuildOptions::defaults(), nullptr, &error);
    auto spec = build_model(*h_spec, name, BuildOptions::defaults(), nullptr, &error);
    if (!full || !spec) {
      fmt::print(stderr, "{}\n", error);
      return 1;
    }
    auto pb = bind_scene(*sc, spec, diags, &*sp);
    if (!pb) {
      fmt::print(stderr, "{}", maggi::format(diags));
      return 1;
    }
    // the full model's values: same names; fixed ones at their value; the disabled effects' inputs
    // at zero and their parameters at the model's defaults (the shipped models' effect
    // coefficients default to zero, so the full model computes the same motion)
    std::vector<double> pf = full->default_parameters, uf(std::size_t(full->n_inputs), 0.0);
    for (std::size_t i = 0; i < pb->p.size(); ++i) pf[std::size_t(full->index_of_parameter(spec->parameter_names[i]))] = pb->p[i];
    for (std::size_t i = 0; i < pb->u.size(); ++i) uf[std::size_t(full->index_of_input(spec->input_names[i]))] = pb->u[i];
    for (const auto& f : sp->folded) pf[std::size_t(full->index_of_parameter(f.name))] = std::stod(f.text);
    // calibrate the batch length on the full model, then alternate the two
    long iters = 1000;
    while (per_call(full->f64, pb->x0, pf, uf, iters) * double(iters) < min_batch) iters *= 2;
    std::vector<double> tf, ts;
    for (int b = 0; b < batches; ++b) {
      tf.push_back(per_call(full->f64, pb->x0, pf, uf, iters));
      ts.push_back(per_call(spec->f64, pb->x0, pb->p, pb->u, iters));
    }
    const Ops of = ops_of(*h_full), os = ops_of(*h_spec);
    const double mf = median(tf) * 1e9, ms = median(ts) * 1e9;
    fmt::print("{:<22} {:>9} {:>9} {:>6.2f}   {:>9} {:>9} {:>6.2f}   {:>9.1f} {:>9.1f} {:>6.2f}\n",
               fs::path(path).filename().string(), of.rhs, os.rhs, double(of.rhs) / double(os.rhs), of.all, os.all,
               double(of.all) / double(os.all), mf, ms, mf / ms);
  }
  fmt::print("\nratio = full / scene (above 1: the specialized code is smaller / faster). rhs ns: median over {} "
             "interleaved batches\nof >= {} s each, through the C-ABI shim (which copies p and u into the structs "
             "on every call, for both).\n",
             batches, min_batch);
  return 0;
}
