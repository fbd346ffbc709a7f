// The sweep: section, its design, and the runs over threads (see sweep.hpp).
#include "run/sweep.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <atomic>
#include <boost/math/special_functions/erf.hpp>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <thread>

#include "parse/detail/yaml_message.hpp"
#include "parse/detail/yaml_number.hpp"
#include "run/report.hpp"
#include "run/time_function.hpp"

namespace maggi::run {

namespace {

constexpr long kMaxRuns = 100'000'000;

const char* target_name(SweepAxis::Target t) {
  return t == SweepAxis::Target::parameter ? "parameter"
         : t == SweepAxis::Target::input   ? "input"
                                           : "initial value";
}

class SweepReader {
 public:
  SweepReader(const std::string& path, Diagnostics& diags) : path_(path), diags_(diags) {}

  std::optional<SweepStudy> read() {
    const auto loaded = maggi::detail::load_scene_yaml(path_, diags_);
    if (!loaded) return std::nullopt;
    YAML::Node root = *loaded;  // non-const: a missing key reads as undefined, not a zombie
    SweepStudy spec;
    YAML::Node sw = root.IsMap() ? root["sweep"] : YAML::Node();
    if (!sw) {
      error({path_, 1, 1}, "the scene has no sweep: section",
            "add e.g. sweep: {parameters: {m: {from: 0.5, to: 2, n: 16}}} (see README, 'sweep')");
      return std::nullopt;
    }
    spec.at = at(sw);
    if (!sw.IsMap()) {
      error(at(sw), "sweep: must be a mapping",
            "e.g. sweep: {parameters: {m: {values: [1, 2]}}, samples: 100, seed: 1}");
      return std::nullopt;
    }
    const std::size_t before = diags_.all().size();
    SourceLoc samples_at, design_at;
    for (const auto& kv : sw) {
      const std::string key = kv.first.Scalar();
      const YAML::Node& v = kv.second;
      if (key == "parameters" || key == "inputs" || key == "initial" || key == "operating_point") {
        // operating_point: the state values of the point `sweep --linearize` linearizes about (the
        // scene's operating_point: replaces initial: there, as for `linearize`)
        const auto target = key == "parameters" ? SweepAxis::Target::parameter
                            : key == "inputs"   ? SweepAxis::Target::input
                                                : SweepAxis::Target::initial;
        if (!v.IsMap()) {
          error(at(v), "sweep: " + key + ": must be a mapping of names to ranges",
                "e.g. " + key + ": {NAME: {from: 0.5, to: 2, n: 16}}");
          continue;
        }
        for (const auto& axis : v) {
          const std::size_t n = spec.axes.size();
          read_axis(target, axis.first, axis.second, spec);
          if (spec.axes.size() > n) spec.axes.back().operating_point = key == "operating_point";
        }
      } else if (key == "samples") {
        samples_at = at(v);
        double d = 0;
        if (!parse_number(v, d) || d != std::floor(d) || d < 1 || d > double(kMaxRuns))
          error(at(v), "samples must be a whole number from 1 to 100000000", "e.g. samples: 1000");
        else
          spec.samples = long(d);
      } else if (key == "seed") {
        double d = 0;
        if (!parse_number(v, d) || d != std::floor(d) || d < 0 || d > 9007199254740992.0)
          error(at(v), "seed must be a non-negative whole number", "e.g. seed: 1");
        else
          spec.seed = std::uint64_t(d);
      } else if (key == "design") {
        design_at = at(v);
        if (!v.IsScalar() || (v.Scalar() != "lhs" && v.Scalar() != "random"))
          error(at(v), "design must be random or lhs",
                "random: independent draws; lhs: a Latin hypercube over the samples");
        else
          spec.lhs = v.Scalar() == "lhs";
      } else {
        error(at(kv.first), "unknown key '" + key + "' in sweep",
              "sweep keys: parameters, inputs, initial, operating_point (each NAME: a range), samples, seed, "
              "design");
      }
    }
    const bool random = std::any_of(spec.axes.begin(), spec.axes.end(),
                                    [](const SweepAxis& a) { return a.kind != SweepAxis::Kind::grid; });
    if (spec.axes.empty() && diags_.all().size() == before)
      error(spec.at, "the sweep varies nothing",
            "add parameters:, inputs: or initial: with NAME: {from, to, n}");
    if (random && spec.samples == 0)
      error(spec.at, "the sweep has random axes (normal:, uniform:) but no samples:",
            "add samples: N (draws per grid point) and seed: S");
    if (!random && spec.samples > 0)
      error(samples_at, "samples: without a random axis",
            "samples: counts draws of normal: or uniform: axes");
    if (spec.lhs && !random)
      error(design_at, "design: lhs without a random axis", "lhs stratifies normal: and uniform: axes");
    double runs = double(std::max(spec.samples, 1L));
    for (const auto& a : spec.axes)
      if (a.kind == SweepAxis::Kind::grid) runs *= double(a.values.size());
    if (runs > double(kMaxRuns))
      error(spec.at, fmt::format("the sweep has {:.3g} runs; the limit is {}", runs, kMaxRuns),
            "split the study into several scene files (the grids multiply)");
    if (diags_.all().size() != before) return std::nullopt;
    return spec;
  }

 private:
  SourceLoc at(const YAML::Node& n) const { return detail::yaml_loc(path_, n); }
  void error(SourceLoc where, std::string msg, std::string hint) {
    diags_.error(std::move(where), std::move(msg), std::move(hint));
  }
  // a decimal number, or a constant expression (pi/4) as --set takes
  static bool parse_number(const YAML::Node& n, double& out) {
    if (const auto d = detail::yaml_decimal(n)) {
      out = *d;
      return std::isfinite(out);
    }
    if (!n.IsScalar()) return false;
    TimeFunction::ParseError pe;
    const auto f = TimeFunction::parse(n.Scalar(), pe);
    if (!f || f->depends_on_time()) return false;
    out = (*f)(0.0);
    return std::isfinite(out);
  }
  bool number(const YAML::Node& n, double& out) {
    if (parse_number(n, out)) return true;
    error(at(n), "expected a number, got '" + (n.IsScalar() ? n.Scalar() : std::string("a collection")) + "'",
          "write a finite number such as 0.25, 1e-8 or pi/4");
    return false;
  }

  void read_axis(SweepAxis::Target target, const YAML::Node& key, const YAML::Node& v, SweepStudy& spec) {
    SweepAxis a;
    a.target = target;
    a.name = key.Scalar();
    a.at = at(key);
    const char* forms =
        "{from: A, to: B, n: N} (spacing: log for a geometric grid), {values: [...]}, "
        "{normal: {mean: M, sd: S}} or {uniform: [A, B]}";
    for (const auto& other : spec.axes)
      if (other.target == target && other.name == a.name) {
        error(a.at, fmt::format("{} '{}' is swept twice", target_name(target), a.name),
              fmt::format("line {} sweeps it already; give each name one range", other.at.line));
        return;
      }
    if (!v.IsMap()) {
      error(at(v), fmt::format("the range of '{}' must be a mapping", a.name),
            std::string("one of ") + forms);
      return;
    }
    const std::size_t before = diags_.all().size();
    if (v["values"]) {
      a.kind = SweepAxis::Kind::grid;
      const YAML::Node& list = v["values"];
      if (!list.IsSequence() || list.size() == 0) {
        error(at(list), "values: must be a non-empty list of numbers", "e.g. values: [0.5, 1, 2]");
        return;
      }
      for (const auto& x : list) {
        double d = 0;
        if (number(x, d)) a.values.push_back(d);
      }
      check_keys(v, {"values"}, forms);
    } else if (v["from"] || v["to"] || v["n"]) {
      a.kind = SweepAxis::Kind::grid;
      double from = 0, to = 0, n = 0;
      bool ok = true;
      for (const char* k : {"from", "to", "n"})
        if (!v[k]) {
          error(at(v), fmt::format("the grid of '{}' has no {}:", a.name, k),
                "a grid is {from: A, to: B, n: N}");
          ok = false;
        }
      if (!ok) return;
      ok = number(v["from"], from) && number(v["to"], to);
      if (!parse_number(v["n"], n) || n != std::floor(n) || n < 1 || n > double(kMaxRuns)) {
        error(at(v["n"]), "n must be a whole number of at least 1",
              "n is the number of grid points, ends included");
        ok = false;
      }
      bool log = false;
      if (v["spacing"]) {
        const YAML::Node& s = v["spacing"];
        if (!s.IsScalar() || (s.Scalar() != "linear" && s.Scalar() != "log")) {
          error(at(s), "spacing must be linear or log", "log: geometric steps from A to B (both positive)");
          ok = false;
        }
        log = s.IsScalar() && s.Scalar() == "log";
        if (ok && log && !(from > 0 && to > 0)) {
          error(at(s), fmt::format("a log grid needs positive ends, got from {} to {}", from, to),
                "use spacing: linear, or ends above 0");
          ok = false;
        }
      }
      check_keys(v, {"from", "to", "n", "spacing"}, forms);
      if (!ok) return;
      const long count = long(n);
      for (long k = 0; k < count; ++k) {
        // the ends exactly as written; interior points from the end points (no accumulated sum)
        const double f = count == 1 ? 0.0 : double(k) / double(count - 1);
        a.values.push_back(k == 0           ? from
                           : k == count - 1 ? to
                           : log            ? std::exp(std::log(from) + f * (std::log(to) - std::log(from)))
                                            : from + f * (to - from));
      }
    } else if (v["normal"]) {
      a.kind = SweepAxis::Kind::normal;
      const YAML::Node& d = v["normal"];
      if (!d.IsMap() || !d["mean"] || !d["sd"]) {
        error(at(d), "normal: needs mean: and sd:", "e.g. normal: {mean: 1, sd: 0.1}");
        return;
      }
      if (number(d["mean"], a.a) && number(d["sd"], a.b) && !(a.b >= 0))
        error(at(d["sd"]), "sd must not be negative", "sd is the standard deviation");
      check_keys(d, {"mean", "sd"}, "normal: {mean: M, sd: S}");
      check_keys(v, {"normal"}, forms);
    } else if (v["uniform"]) {
      a.kind = SweepAxis::Kind::uniform;
      const YAML::Node& d = v["uniform"];
      if (!d.IsSequence() || d.size() != 2) {
        error(at(d), "uniform: must be a list of two numbers [lower, upper]", "e.g. uniform: [0.5, 2]");
        return;
      }
      if (number(d[0], a.a) && number(d[1], a.b) && !(a.a <= a.b))
        error(at(d), fmt::format("uniform: [{}, {}]: the lower end is above the upper", a.a, a.b),
              "write uniform: [lower, upper]");
      check_keys(v, {"uniform"}, forms);
    } else {
      error(at(v), fmt::format("the range of '{}' is none of the known forms", a.name),
            std::string("one of ") + forms);
      return;
    }
    if (diags_.all().size() == before) spec.axes.push_back(std::move(a));
  }

  void check_keys(const YAML::Node& v, std::initializer_list<const char*> allowed, const char* forms) {
    for (const auto& kv : v) {
      const std::string k = kv.first.Scalar();
      if (std::none_of(allowed.begin(), allowed.end(), [&](const char* a) { return k == a; }))
        error(at(kv.first), "unknown or misplaced key '" + k + "' in a sweep range",
              std::string("a range is ") + forms);
    }
  }

  std::string path_;
  Diagnostics& diags_;
};

// SplitMix64's finalizer: a bijection of 64-bit words with full avalanche (Steele et al. 2014).
std::uint64_t mix(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

// A uniform number in (0, 1) that depends only on (seed, stream, counter): 53 random bits, centred
// in their cell so that neither end is reached (the normal's quantile is finite).
double uniform01(std::uint64_t seed, std::uint64_t stream, std::uint64_t counter) {
  const std::uint64_t z = mix(mix(mix(seed) ^ (stream * 0xD1B54A32D192ED03ULL)) ^ counter);
  return (double(z >> 11) + 0.5) * 0x1p-53;
}

double draw(const SweepAxis& a, double u) {
  if (a.kind == SweepAxis::Kind::uniform) return a.a + (a.b - a.a) * u;
  // the normal quantile: mean + sd sqrt(2) erf^-1(2u - 1)
  return a.a + a.b * std::sqrt(2.0) * boost::math::erf_inv(2.0 * u - 1.0);
}

std::string csv_field(const std::string& text) {
  std::string s = "\"";
  for (char c : text) {
    if (c == '"')
      s += "\"\"";
    else if (c == '\n' || c == '\r')
      s += ' ';
    else
      s += c;
  }
  return s + "\"";
}

std::string number_text(double v) {
  return std::isnan(v) ? std::string() : fmt::format("{}", v);
}

}  // namespace

std::string SweepAxis::column() const {
  if (operating_point) return "operating_point." + name;
  return target == Target::initial ? "initial." + name : name;
}

long SweepStudy::runs() const {
  long n = std::max(samples, 1L);
  for (const auto& a : axes)
    if (a.kind == SweepAxis::Kind::grid) n *= long(a.values.size());
  return n;
}

std::optional<SweepStudy> read_sweep(const std::string& scene_path, Diagnostics& diags) {
  return SweepReader(scene_path, diags).read();
}

std::vector<double> sweep_design(const SweepStudy& spec) {
  const std::size_t A = spec.axes.size();
  const long runs = spec.runs(), S = std::max(spec.samples, 1L);
  std::vector<double> d(std::size_t(runs) * A);
  std::vector<long> perm(static_cast<std::size_t>(S));
  for (long g = 0; g < runs / S; ++g) {
    // grid point g: mixed radix over the grid axes, the last one fastest
    long rest = g;
    for (std::size_t a = A; a-- > 0;) {
      const SweepAxis& ax = spec.axes[a];
      if (ax.kind != SweepAxis::Kind::grid) continue;
      const long n = long(ax.values.size());
      const double v = ax.values[std::size_t(rest % n)];
      rest /= n;
      for (long k = 0; k < S; ++k) d[std::size_t(g * S + k) * A + a] = v;
    }
    for (std::size_t a = 0; a < A; ++a) {
      const SweepAxis& ax = spec.axes[a];
      if (ax.kind == SweepAxis::Kind::grid) continue;
      if (spec.lhs) {
        // Latin hypercube: the samples of grid point g take each of S strata of (0, 1) once, in an
        // order shuffled (Fisher-Yates) by a stream of (seed, g, axis)
        std::iota(perm.begin(), perm.end(), 0L);
        const std::uint64_t stream = (std::uint64_t(g) << 16) ^ (a + 1) ^ 0x4C48ULL << 48;
        for (long i = S - 1; i > 0; --i) {
          const auto j = long(uniform01(spec.seed, stream, std::uint64_t(i)) * double(i + 1));
          std::swap(perm[std::size_t(i)], perm[std::size_t(std::min(j, i))]);
        }
      }
      for (long k = 0; k < S; ++k) {
        const long run = g * S + k;
        double u = uniform01(spec.seed, a + 1, std::uint64_t(run));
        if (spec.lhs) u = (double(perm[std::size_t(k)]) + u) / double(S);
        d[std::size_t(run) * A + a] = draw(ax, u);
      }
    }
  }
  return d;
}

std::optional<SweepPlan> SweepPlan::make(SweepStudy spec, const Scene& scene, const Problem& base,
                                         const RunSettings& rs, const maggi::Specialization* sp,
                                         const SpeedRows* speed_rows, Diagnostics& diags) {
  SweepPlan plan;
  const CompiledModel& m = *base.model;
  const bool linearize = scene.purpose == ScenePurpose::linearize;
  plan.linearize = linearize;
  const std::size_t before = diags.all().size();
  bool rebind = !scene.velocities.empty();
  for (const auto& nv : scene.initial) rebind = rebind || m.index_of_state(nv.name) < 0;
  const auto listed = [](const std::vector<std::string>& v, const std::string& n) {
    return std::find(v.begin(), v.end(), n) != v.end();
  };
  for (const auto& a : spec.axes) {
    int i = -1;
    if (a.target == SweepAxis::Target::parameter) {
      i = m.index_of_parameter(a.name);
      bool fixed = false;
      for (const auto& f : scene.request.fixed) fixed = fixed || f.name == a.name;
      if (fixed)
        diags.error(a.at,
                    "parameter '" + a.name + "' is folded into the generated code by the scene's fixed:",
                    "a fixed parameter is a constant of the compiled code; drop it from fixed: to sweep it");
      else if (i < 0 && sp && listed(sp->dropped_parameters, a.name))
        diags.error(a.at, "parameter '" + a.name + "' is used only by effects this scene disables",
                    "enable the effect under effects:, or sweep another parameter");
      else if (i < 0)
        diags.error(a.at, "unknown parameter '" + a.name + "' for model " + m.name,
                    m.parameter_names.empty() ? "the model has no parameters"
                                              : "the model's parameters are " +
                                                    fmt::format("{}", fmt::join(m.parameter_names, ", ")));
    } else if (a.target == SweepAxis::Target::input) {
      i = m.index_of_input(a.name);
      if (i < 0 && sp && listed(sp->dropped_inputs, a.name))
        diags.error(a.at, "input '" + a.name + "' is used only by effects this scene disables",
                    "enable the effect under effects:, or sweep another input");
      else if (i < 0)
        diags.error(a.at, "unknown input '" + a.name + "' for model " + m.name,
                    m.input_names.empty()
                        ? "the model has no inputs"
                        : "the model's inputs are " + fmt::format("{}", fmt::join(m.input_names, ", ")));
    } else {
      i = m.index_of_state(a.name);
      // a model speed the formulation's state lacks (null space): bind_scene converts it per run
      if (i < 0) rebind = true;
      if (linearize && !a.operating_point)
        diags.error(a.at, "initial value '" + a.name + "': sweep --linearize has no initial state",
                    "the state is the operating point's: sweep it under operating_point: (NAME: a range)");
      else if (!linearize && a.operating_point)
        diags.error(a.at, "operating_point: values are swept by sweep --linearize",
                    "run maggi-gen sweep --linearize SCENE, or sweep the initial state under initial:");
    }
    plan.index.push_back(i);
  }
  if (diags.all().size() != before) return std::nullopt;

  plan.design = sweep_design(spec);
  plan.base = base;
  // a swept input is a constant of each run, whatever the scene gave it
  std::erase_if(plan.base.time_inputs, [&](const auto& ti) {
    for (std::size_t a = 0; a < spec.axes.size(); ++a)
      if (spec.axes[a].target == SweepAxis::Target::input && plan.index[a] == ti.first) return true;
    return false;
  });
  plan.settings = rs;
  plan.settings.progress = nullptr;
  plan.outputs = scene.outputs;
  plan.state_names = m.state_names;
  plan.has_energy = static_cast<bool>(m.f64.kinetic_energy);
  plan.has_residuals = static_cast<bool>(m.f64.constraint_residuals) || m.n_constraints == 0;
  plan.spec = std::move(spec);

  if (rebind) {
    // the speeds are solved from velocities: (or converted from the model's own speeds): each run's
    // initial state is bound as a scene with its values, here, before any worker starts
    const std::size_t A = plan.spec.axes.size(), n = std::size_t(m.n_state);
    const long runs = plan.runs();
    plan.bound_x0.assign(std::size_t(runs) * n, std::nan(""));
    plan.bind_errors.assign(std::size_t(runs), std::string());
    for (long r = 0; r < runs; ++r) {
      Scene sc = scene;
      for (std::size_t a = 0; a < A; ++a) {
        const SweepAxis& ax = plan.spec.axes[a];
        const double v = plan.design[std::size_t(r) * A + a];
        const auto set_in = [&](std::vector<NamedValue>& list) {
          for (auto& nv : list)
            if (nv.name == ax.name) return (void)(nv.value = v);
          list.push_back({ax.name, v, ax.at});
        };
        if (ax.target == SweepAxis::Target::parameter)
          set_in(sc.parameters);
        else if (ax.target == SweepAxis::Target::initial)
          set_in(sc.initial);
        else {
          std::erase_if(sc.inputs, [&](const InputSpec& s) { return s.name == ax.name; });
          sc.inputs.push_back({ax.name, TimeFunction::constant(v), ax.at});
        }
      }
      Diagnostics run_diags;
      auto pb = bind_scene(sc, base.model, run_diags, sp, speed_rows);
      if (pb) {
        std::copy(pb->x0.begin(), pb->x0.end(), plan.bound_x0.begin() + std::ptrdiff_t(std::size_t(r) * n));
      } else {
        std::string text;
        for (const auto& d : run_diags.all())
          if (d.severity == Severity::error) text += (text.empty() ? "" : "; ") + d.message;
        if (r == 0 || runs == 1) {
          // the first run does not bind: a mistake in the sweep rather than one bad point
          for (const auto& d : run_diags.all())
            if (d.severity == Severity::error) diags.error(d.loc, d.message, d.hint);
          return std::nullopt;
        }
        plan.bind_errors[std::size_t(r)] = "initial state: " + text;
      }
    }
  }
  return plan;
}

void SweepPlan::apply(long run, Problem& pb) const {
  const std::size_t A = spec.axes.size();
  std::copy(base.p.begin(), base.p.end(), pb.p.begin());
  std::copy(base.u.begin(), base.u.end(), pb.u.begin());
  if (bound_x0.empty())
    std::copy(base.x0.begin(), base.x0.end(), pb.x0.begin());
  else
    std::copy_n(bound_x0.begin() + std::ptrdiff_t(std::size_t(run) * pb.x0.size()), pb.x0.size(),
                pb.x0.begin());
  for (std::size_t a = 0; a < A; ++a) {
    const double v = design[std::size_t(run) * A + a];
    const auto i = std::size_t(index[a]);
    switch (spec.axes[a].target) {
      case SweepAxis::Target::parameter:
        pb.p[i] = v;
        break;
      case SweepAxis::Target::input:
        pb.u[i] = v;
        break;
      case SweepAxis::Target::initial:
        if (bound_x0.empty()) pb.x0[i] = v;
        break;
    }
  }
  pb.autonomous = is_autonomous(pb);
}

namespace {

// Hands out the run ids [first, last) over threads (a shared counter): thread k runs
// make_worker(k)(r) for each run r it takes; the calling thread reports progress when asked
// (a thread of its own runs worker 0 then).
template <class MakeWorker>
void run_pool(long first, long last, std::size_t threads, const std::function<void(long)>& progress,
              MakeWorker make_worker) {
  std::atomic<long> next{first}, done{0};
  const auto thread_main = [&](std::size_t k) {
    auto work = make_worker(k);
    for (long r; (r = next.fetch_add(1)) < last; done.fetch_add(1)) work(r);
  };
  std::vector<std::thread> pool;
  for (std::size_t k = 1; k < threads; ++k) pool.emplace_back(thread_main, k);
  if (!progress) {
    thread_main(0);
  } else {
    pool.emplace_back(thread_main, std::size_t(0));
    const long total = last - first;
    while (done.load() < total) {
      std::this_thread::sleep_for(std::chrono::milliseconds(250));
      progress(done.load());
    }
  }
  for (auto& t : pool) t.join();
}

// The run's values into pb (its p, u, x0), or false with the reason its initial state did not bind
// (rebound plans) in res.error.
bool bind_run(const SweepPlan& plan, long r, Problem& pb, SweepRun& res) {
  if (!plan.bind_errors.empty() && !plan.bind_errors[std::size_t(r)].empty()) {
    res.error = plan.bind_errors[std::size_t(r)];
    return false;
  }
  plan.apply(r, pb);
  return true;
}

}  // namespace

std::vector<SweepRun> run_sweep(const SweepPlan& plan, long first, long last,
                                const std::vector<std::shared_ptr<const CompiledModel>>& models,
                                const SweepRunOptions& options) {
  std::vector<SweepRun> results(std::size_t(std::max(0L, last - first)));
  run_pool(first, last, models.size(), options.progress, [&](std::size_t k) {
    Problem pb = plan.base;  // this thread's: its own p, u, x0 and kernels
    pb.model = models[k];
    return [&, pb, tr = Trajectory<double>()](long r) mutable {
      SweepRun& res = results[std::size_t(r - first)];
      const auto start = std::chrono::steady_clock::now();
      if (!bind_run(plan, r, pb, res)) return;
      try {
        const RunStats st = integrate(pb, plan.settings, tr);
        res.rhs_evals = st.rhs_evals, res.steps = st.steps;
        res.final_state.assign(tr.row(tr.t.size() - 1), tr.row(tr.t.size() - 1) + tr.n_state);
        res.max_residual = plan.has_residuals ? max_residual(pb, tr) : std::nan("");
        res.energy_drift = std::nan("");
        if (plan.has_energy) {
          const auto E = energies(pb, tr);
          res.energy_drift = 0;
          for (double e : E) res.energy_drift = std::max(res.energy_drift, std::abs(e - E.front()));
        }
        res.ok = true;
      } catch (const IntegrationError& e) {
        res.error = e.what();
      } catch (const std::exception& e) {
        res.error = e.what();
      }
      if (!options.trajectories_dir.empty()) {
        auto comments = options.trajectory_comments;
        comments.push_back(
            fmt::format("run {}: {}", r, res.ok ? "ok" : "failed: " + res.error + "; rows up to it"));
        std::ofstream(std::filesystem::path(options.trajectories_dir) / fmt::format("run_{:06d}.csv", r))
            << csv_text(output_columns(pb, tr, plan.outputs), comments);
      }
      res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    };
  });
  return results;
}

std::vector<SweepRun> run_linearize_sweep(const SweepPlan& plan, long first, long last,
                                          const std::vector<std::shared_ptr<const CompiledModel>>& models,
                                          std::vector<Linearizer>& linearizers,
                                          const SweepRunOptions& options) {
  std::vector<SweepRun> results(std::size_t(std::max(0L, last - first)));
  run_pool(first, last, linearizers.size(), options.progress, [&](std::size_t k) {
    Problem pb = plan.base;  // this thread's p, u, x0, and its model (apply evaluates the rhs)
    pb.model = models[k];
    return [&, pb, lin = &linearizers[k]](long r) mutable {
      SweepRun& res = results[std::size_t(r - first)];
      const auto start = std::chrono::steady_clock::now();
      if (!bind_run(plan, r, pb, res)) return;
      Diagnostics diags;
      try {
        if (auto sys = lin->linearize_at(OperatingPoint{pb.t0(), pb.x0, pb.p, pb.u}, diags)) {
          res.eigenvalues = sorted_eigenvalues(sys->A);
          res.stability = stability_of(res.eigenvalues);
          res.ok = true;
        } else {
          for (const auto& d : diags.all())
            if (d.severity == Severity::error) res.error += (res.error.empty() ? "" : "; ") + d.message;
        }
      } catch (const std::exception& e) {
        res.error = e.what();
      }
      res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    };
  });
  return results;
}

std::string sweep_header_row(const SweepPlan& plan) {
  std::string s = "run";
  for (const auto& a : plan.spec.axes) s += "," + a.column();
  s += ",status";
  if (plan.linearize) {
    s += ",stability,max_re,n_eigenvalues";
    for (std::size_t k = 1; k <= plan.eigenvalue_columns; ++k) s += fmt::format(",re_{},im_{}", k, k);
    return s + ",wall_s\n";
  }
  for (const auto& n : plan.state_names) s += ",final." + n;
  return s + ",max_residual,energy_drift,rhs_evals,steps,wall_s\n";
}

std::string sweep_row(const SweepPlan& plan, long run, const SweepRun& r) {
  const std::size_t A = plan.spec.axes.size();
  std::string s = fmt::format("{}", run);
  for (std::size_t a = 0; a < A; ++a) s += "," + number_text(plan.design[std::size_t(run) * A + a]);
  s += "," + (r.ok ? std::string("ok") : csv_field("error: " + r.error));
  if (plan.linearize) {
    if (r.ok)
      s += fmt::format(",{},{},{}", name_of(r.stability),
                       r.eigenvalues.empty() ? std::string() : number_text(r.eigenvalues.front().real()),
                       r.eigenvalues.size());
    else
      s += ",,,";
    for (std::size_t k = 0; k < plan.eigenvalue_columns; ++k)
      s += k < r.eigenvalues.size()
               ? "," + number_text(r.eigenvalues[k].real()) + "," + number_text(r.eigenvalues[k].imag())
               : std::string(",,");
    return s + fmt::format(",{:.6f}\n", r.wall_s);
  }
  for (std::size_t i = 0; i < plan.state_names.size(); ++i)
    s += "," + (r.ok ? number_text(r.final_state[i]) : std::string());
  s += "," + (r.ok ? number_text(r.max_residual) : std::string());
  s += "," + (r.ok ? number_text(r.energy_drift) : std::string());
  s += fmt::format(",{},{},{:.6f}\n", r.rhs_evals, r.steps, r.wall_s);
  return s;
}

}  // namespace maggi::run
