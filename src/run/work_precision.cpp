// maggi-gen work-precision SCENE.yaml [-o DIR]
#include "run/work_precision.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <thread>

#include "driver/pipeline.hpp"
#include "emit/emit.hpp"
#include "run/commands.hpp"
#include "run/free_sled.hpp"
#include "run/report.hpp"
#include "run/session.hpp"

namespace maggi::run {

namespace {

// The reactions along a long-double trajectory x (times x n_state), for the reaction error; empty
// without a reactions kernel
std::vector<long double> reactions_along(const Problem& pb, const std::vector<long double>& x) {
  std::vector<long double> out;
  const auto& k = pb.model->kernels<long double>();
  if (!k.reactions || pb.model->n_constraints == 0) return out;
  const std::size_t m = std::size_t(pb.model->n_constraints), n = std::size_t(pb.model->n_state);
  std::vector<long double> p(pb.p.begin(), pb.p.end()), u(pb.u.begin(), pb.u.end());
  out.resize(pb.times.size() * m);
  for (std::size_t j = 0; j < pb.times.size(); ++j) {
    const long double t = pb.times[j];
    pb.update_inputs(t, u.data());
    k.reactions(t, x.data() + j * n, p.data(), u.data(), out.data() + j * m);
  }
  return out;
}

}  // namespace

Reference make_reference(const Scene& sc, const Problem& pb, std::string* why, bool with_check) {
  Reference ref;
  ref.n_state = pb.model->n_state;
  const auto start = std::chrono::steady_clock::now();
  if (sc.analytic == "free_sled") {
    auto sled = free_sled_from(pb, why);
    if (!sled) return ref;
    ref.x = free_sled_solution(*sled, pb.times);
    ref.kind = "analytic free_sled (closed form, long double quadrature)";
    Trajectory<long double> tr{ref.n_state, {pb.times.begin(), pb.times.end()}, ref.x};
    ref.energy = energies(pb, tr);
  } else {
    RunSettings rs = RunSettings::from(sc.work_precision.reference);
    rs.dense = false;  // step onto every output time: no interpolation error in the reference
    Trajectory<long double> tr;
    ref.stats = integrate(pb, rs, tr);
    ref.x = tr.x;
    ref.energy = energies(pb, tr);
    ref.kind = fmt::format("long double {} rtol {:g} atol {:g}", name_of(rs.method), rs.rtol, rs.atol);
  }
  ref.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ref.reactions = reactions_along(pb, ref.x);
  if (!with_check) return ref;

  // the check: another family where one runs in long double (the closed form and rkf78 against
  // Bulirsch-Stoer extrapolation, anything else against rkf78); a stiff reference (rosenbrock4)
  // against itself at 100x the tolerance, which over- rather than under-states its error
  RunSettings check = RunSettings::from(sc.work_precision.reference);
  check.dense = false;
  const Method primary = sc.analytic.empty() ? check.method : Method::rkf78;
  if (primary == Method::rkf78)
    check.method = Method::bulirsch_stoer;
  else if (primary == Method::rosenbrock4)
    check.rtol *= 100, check.atol *= 100;
  else
    check.method = Method::rkf78;
  if (check.method == Method::bulirsch_stoer) check.dense = true;  // its interpolation error is controlled
  Trajectory<long double> ct;
  integrate(pb, check, ct);
  const auto ce = energies(pb, ct);
  const std::size_t n = std::size_t(ref.n_state), nt = pb.times.size();
  for (std::size_t k = 0; k < nt; ++k) {
    for (std::size_t i = 0; i < n; ++i) {
      const double e = double(std::abs(ct.x[k * n + i] - ref.x[k * n + i]));
      ref.error_max = std::max(ref.error_max, e);
      if (k + 1 == nt) ref.error_final = std::max(ref.error_final, e);
    }
    if (std::isfinite(ce[k])) ref.error_energy = std::max(ref.error_energy, std::abs(ce[k] - ref.energy[k]));
  }
  if (!ref.reactions.empty()) {
    const auto cr = reactions_along(pb, ct.x);
    ref.error_reaction = 0;
    for (std::size_t j = 0; j < cr.size(); ++j)
      ref.error_reaction = std::max(ref.error_reaction, double(std::abs(cr[j] - ref.reactions[j])));
  }
  ref.check_kind = fmt::format("long double {} rtol {:g} atol {:g}", name_of(check.method), check.rtol, check.atol);
  return ref;
}

Accuracy compare(const Problem& pb, const Trajectory<double>& tr, const Reference& ref) {
  Accuracy a;
  const std::size_t n = std::size_t(ref.n_state), nt = tr.t.size();
  for (std::size_t k = 0; k < nt; ++k)
    for (std::size_t i = 0; i < n; ++i) {
      const double e = double(std::abs((long double)tr.row(k)[i] - ref.x[k * n + i]));
      a.max_error = std::max(a.max_error, e);
      if (k + 1 == nt) a.final_error = std::max(a.final_error, e);
    }
  a.residual = max_residual(pb, tr);
  if (!ref.reactions.empty() && pb.model->kernels<double>().reactions) {  // a specialized header may lack it
    const auto& k = pb.model->kernels<double>();
    const std::size_t m = std::size_t(pb.model->n_constraints);
    std::vector<double> u(pb.u), lambda(m);
    a.reaction_error = 0;
    for (std::size_t j = 0; j < nt; ++j) {
      pb.update_inputs(tr.t[j], u.data());
      k.reactions(tr.t[j], tr.row(j), pb.p.data(), u.data(), lambda.data());
      for (std::size_t i = 0; i < m; ++i)
        a.reaction_error = std::max(a.reaction_error, double(std::abs(lambda[i] - ref.reactions[j * m + i])));
    }
  }
  const auto E = energies(pb, tr);
  for (std::size_t k = 0; k < nt; ++k) a.energy_drift = std::max(a.energy_drift, std::abs(E[k] - ref.energy[k]));
  if (nt > 0 &&
      !(std::isfinite(E[0]) && std::isfinite(ref.energy[0])))  // a header without the energy kernels
    a.energy_drift = std::numeric_limits<double>::quiet_NaN();
  return a;
}

namespace {

std::vector<RunSettings> settings_for(const Scene& sc, const Problem& pb, Method m) {
  std::vector<RunSettings> out;
  const auto& wp = sc.work_precision;
  if (m == Method::rk4) {
    // free steps (not cut at the outputs): by default from 16 output intervals per step, the
    // coarse end, down to 512 steps per output interval
    std::vector<double> steps;
    for (int k : wp.steps_per_output) steps.push_back(sc.output_interval / k);
    if (steps.empty())
      for (int e = 4; e >= -9; --e) steps.push_back(sc.output_interval * std::ldexp(1.0, e));
    for (double h : steps) {
      if (h > pb.t_end() - pb.t0()) continue;
      RunSettings rs;
      rs.method = m;
      rs.step = h;
      out.push_back(rs);
    }
  } else {
    for (double r : wp.rtols) {
      RunSettings rs;
      rs.method = m;
      rs.rtol = r;
      rs.atol = r * wp.atol_ratio;
      out.push_back(rs);
    }
  }
  return out;
}

std::string setting_text(const WorkPrecisionRow& r) {
  return r.step > 0 ? fmt::format("h={:.3g}", r.step) : fmt::format("rtol={:.0e}", r.rtol);
}

void print_row(const WorkPrecisionRow& r) {
  fmt::print("{:<12} {:<11} {:>10.3e} {:>10.3e} {:>10.3f} {:>9} {:>7} {:>8} {:>9.2e} {:>9.2e}  {}\n",
             name_of(r.method), setting_text(r), r.acc.max_error, r.acc.final_error, r.wall_s * 1e3,
             r.stats.rhs_evals, r.stats.jacobian_evals, r.stats.steps, r.acc.residual,
             r.acc.energy_drift, r.status == "ok" && r.max_at_floor ? "ok, at the reference floor" : r.status);
}

}  // namespace

std::vector<WorkPrecisionRow> sweep(const Scene& sc, const Problem& pb, const Reference& ref,
                                    const SweepOptions& opt) {
  std::vector<WorkPrecisionRow> rows;
  Trajectory<double> tr;
  Trajectory<long double> trl;
  for (Method m : opt.methods) {
    if (opt.long_double && is_cvode(m)) continue;  // SUNDIALS is built for double only
    for (RunSettings rs : settings_for(sc, pb, m)) {
      rs.max_steps = sc.integrator.max_steps;
      rs.max_step = sc.integrator.max_step;  // 0: rkf78's free steps stop at the output spacing
      rs.free_steps = true;  // the output grid does not limit any method's step (issue 18 item 1)
      // the scene's drift control applies to every row (the reference, a tight long-double run,
      // is left unstabilized: on the exact solution the corrections vanish)
      rs.stabilization = opt.stabilization.value_or(sc.stabilization.method);
      rs.baumgarte_alpha = sc.stabilization.alpha;
      WorkPrecisionRow row;
      row.variant = opt.variant;
      row.line = opt.variant.empty()      ? std::string(name_of(m))
                 : opt.variant_per_method ? opt.variant + " " + name_of(m)
                                          : opt.variant;
      row.method = m, row.rtol = rs.step > 0 ? 0 : rs.rtol, row.atol = rs.step > 0 ? 0 : rs.atol;
      row.step = rs.step;
      std::vector<double> walls;
      bool too_slow = false;
      try {
        for (int rep = 0; rep < opt.repeats; ++rep) {
          row.stats = opt.long_double ? integrate(pb, rs, trl) : integrate(pb, rs, tr);
          walls.push_back(row.stats.wall_s);
          if (row.stats.wall_s > opt.max_seconds_per_run / 4) break;  // slow: one sample is enough
        }
        if (opt.long_double) {  // judged in double: the reference floor is far above the rounding
          tr.n_state = trl.n_state;
          tr.t.assign(trl.t.begin(), trl.t.end());
          tr.x.assign(trl.x.begin(), trl.x.end());
        }
        std::sort(walls.begin(), walls.end());
        row.wall_s = walls[walls.size() / 2];
        row.wall_min_s = walls.front(), row.wall_max_s = walls.back();
        row.acc = compare(pb, tr, ref);
        row.max_at_floor = row.acc.max_error <= kFloorFactor * ref.error_max;
        row.final_at_floor = row.acc.final_error <= kFloorFactor * ref.error_final;
        too_slow = row.wall_s > opt.max_seconds_per_run;
      } catch (const IntegrationError& e) {
        row.acc.max_error = row.acc.final_error = std::numeric_limits<double>::infinity();
        row.status = fmt::format("failed: {}", e.what());
      }
      rows.push_back(row);
      if (opt.verbose) print_row(row);
      if (too_slow) break;  // tighter settings of this method cost more still
    }
  }
  return rows;
}

namespace {

template <class S>
double rhs_call_seconds_in(const Problem& pb) {
  const Kernels<S>& k = pb.model->kernels<S>();
  std::vector<S> p(pb.p.begin(), pb.p.end()), u(pb.u.begin(), pb.u.end()), x(pb.x0.begin(), pb.x0.end()),
      xdot(pb.x0.size());
  const auto batch = [&](long calls) {
    const auto start = std::chrono::steady_clock::now();
    for (long c = 0; c < calls; ++c) {
      const S t = S(pb.t0() + 1e-9 * double(c % 2));  // keep the call from being hoisted
      pb.update_inputs(t, u.data());
      k.rhs(t, x.data(), p.data(), u.data(), xdot.data());
    }
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  long calls = 16;
  while (batch(calls) < 5e-3 && calls < (1L << 30)) calls *= 2;
  std::vector<double> per_call;
  for (int rep = 0; rep < 5; ++rep) per_call.push_back(batch(calls) / double(calls));
  std::sort(per_call.begin(), per_call.end());
  return per_call[2];
}

}  // namespace

double rhs_call_seconds(const Problem& pb, bool long_double) {
  return long_double ? rhs_call_seconds_in<long double>(pb) : rhs_call_seconds_in<double>(pb);
}

double time_to_reach(const std::vector<WorkPrecisionRow>& rows, Method m, double level) {
  double best = -1;
  for (const auto& r : rows)
    if (r.method == m && r.status == "ok" && !r.max_at_floor && r.acc.max_error <= level && (best < 0 || r.wall_s < best))
      best = r.wall_s;
  return best;
}

double measure_of(const Accuracy& a, const std::string& name) {
  if (name == "max_error") return a.max_error;
  if (name == "final_error") return a.final_error;
  if (name == "energy_drift") return a.energy_drift;
  if (name == "residual") return a.residual;
  if (name == "reaction_error") return a.reaction_error;
  return std::numeric_limits<double>::quiet_NaN();
}

bool is_measure(const std::string& name) {
  return std::find_if(std::begin(kMeasures), std::end(kMeasures), [&](const char* m) { return name == m; }) !=
         std::end(kMeasures);
}

std::vector<std::string> ordering_statements(const std::vector<WorkPrecisionRow>& rows,
                                             const std::vector<double>& levels) {
  std::vector<std::string> out;
  const auto range = [](const WorkPrecisionRow& r) {
    return fmt::format("{:.3g} ms [{:.3g} .. {:.3g}]", r.wall_s * 1e3, r.wall_min_s * 1e3,
                       r.wall_max_s * 1e3);
  };
  for (double level : levels) {
    // the fastest setting of each line that reaches the level
    std::vector<const WorkPrecisionRow*> best;
    for (const auto& r : rows) {
      if (r.status != "ok" || r.max_at_floor || !(r.acc.max_error <= level)) continue;
      auto it = std::find_if(best.begin(), best.end(),
                             [&](const WorkPrecisionRow* b) { return b->line == r.line; });
      if (it == best.end())
        best.push_back(&r);
      else if (r.wall_s < (*it)->wall_s)
        *it = &r;
    }
    std::stable_sort(best.begin(), best.end(), [](const WorkPrecisionRow* a, const WorkPrecisionRow* b) {
      return a->wall_s < b->wall_s;
    });
    for (std::size_t i = 0; i + 1 < best.size(); ++i) {
      const WorkPrecisionRow &a = *best[i], &b = *best[i + 1];
      if (a.wall_max_s < b.wall_min_s)
        out.push_back(fmt::format("at max error <= {:.0e}: {} is faster than {} ({} vs {})", level, a.line,
                                  b.line, range(a), range(b)));
      else
        out.push_back(
            fmt::format("at max error <= {:.0e}: {} and {} are not ordered: their repeats overlap ({} vs {})",
                        level, a.line, b.line, range(a), range(b)));
    }
    if (best.size() == 1)
      out.push_back(fmt::format("at max error <= {:.0e}: only {} reaches it ({})", level, best[0]->line,
                                range(*best[0])));
  }
  return out;
}

namespace {

// One line (or one set of lines) of a --compare diagram: a session, its reference, what the
// sweep changes, and the rows measured.
struct Variant {
  std::string name;
  std::size_t session = 0;    // index into the sessions
  std::size_t reference = 0;  // index into the references
  SweepOptions opt;
  double rhs_s = 0;
  std::vector<WorkPrecisionRow> rows;
};

std::string measure_title(const std::string& m) {
  if (m == "max_error") return "max error over the grid, max |x - x_ref|";
  if (m == "final_error") return "error at t_end, max |x(t_end) - x_ref(t_end)|";
  if (m == "energy_drift") return "energy error, max |E - E_ref| (E = T + V)";
  if (m == "residual") return "constraint residual, max |residual| along the run";
  return "reaction error, max |lambda - lambda_ref|";
}

// The reference's own error for a measure (errors within kFloorFactor of it are not resolved);
// 0 where the reference plays no part (the residual is the run's own)
double floor_of(const Reference& ref, const std::string& m) {
  if (m == "max_error") return kFloorFactor * ref.error_max;
  if (m == "final_error") return kFloorFactor * ref.error_final;
  if (m == "energy_drift") return kFloorFactor * ref.error_energy;
  if (m == "reaction_error" && std::isfinite(ref.error_reaction)) return kFloorFactor * ref.error_reaction;
  return 0;
}

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> out;
  std::size_t i = 0;
  while (i <= text.size()) {
    const std::size_t j = std::min(text.find(',', i), text.size());
    out.push_back(text.substr(i, j - i));
    i = j + 1;
  }
  return out;
}

}  // namespace

int work_precision_main(int argc, char** argv) {
  CLI::App app{"Work-precision of every integrator on a scene against a reference solution",
               argc > 0 ? argv[0] : "work-precision"};
  SessionRequest req;
  std::string out_dir, methods_text, measure_text, compare, reference_out;
  int repeats = 0;
  app.set_version_flag("--version", std::string("maggi-gen ") + maggi::kVersion);
  app.footer(kExitCodesHelp);
  app.add_option("scene", req.scene_path, "scene file (YAML)")->required();
  app.add_option("-o,--output", out_dir, "write DIR/work-precision.csv and DIR/work-precision.svg");
  app.add_option("--repeats", repeats, "timing repeats per setting (median; default: the scene's, else 5)");
  app.add_option("--methods", methods_text, "comma-separated subset: rk4,dopri5,rkf78,bulirsch_stoer,rosenbrock4,cvode_adams,cvode_bdf");
  app.add_option(
      "--measure", measure_text,
      "the SVG's panels, comma-separated: max_error,final_error,energy_drift,residual,reaction_error "
      "(default: every measure the model has)");
  app.add_option("--compare", compare,
                 "formulations (maggi vs null_space), stabilization (none, baumgarte, projection), precision "
                 "(double vs long double) or specialization (the scene's header vs the full model): one line "
                 "per variant, with the scene's integrator (or --methods)");
  app.add_option("--reference-out", reference_out,
                 "also write the reference on the output grid (t and the states, 21 digits) to this CSV, for "
                 "judging another tool against the same reference (bench/work_precision/scipy_scene.py)");
  app.add_option("--header", req.header_path, "use this emitted header instead of running the pipeline");
  app.add_option("--backend", req.backend, "auto, compiled or interpreted (as for simulate)");
  req.jacobian = true;     // the sweep runs rosenbrock4 and CVODE
  req.long_double = true;  // and a long double reference
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kOk : kUsage;
  }
  if (!compare.empty() && compare != "formulations" && compare != "stabilization" && compare != "precision" &&
      compare != "specialization") {
    std::cerr << "error: unknown --compare '" << compare
              << "'\n  hint: --compare formulations, stabilization, precision or specialization\n";
    return kUsage;
  }
  if (!req.header_path.empty() && (compare == "formulations" || compare == "specialization")) {
    std::cerr << "error: --compare " << compare << " derives the model's headers, and --header gives one\n"
              << "  hint: drop --header\n";
    return kUsage;
  }
  std::vector<std::string> measures;
  if (!measure_text.empty())
    for (const auto& m : split_list(measure_text)) {
      if (!is_measure(m)) {
        std::cerr << "error: unknown measure '" << m
                  << "'\n  hint: measures: max_error, final_error, energy_drift, residual, reaction_error\n";
        return kUsage;
      }
      measures.push_back(m);
    }

  // the sessions: one, or one per formulation / with and without the scene's specialization
  std::vector<SessionRequest> requests{req};
  std::vector<std::string> session_names{""};
  if (compare == "formulations") {
    requests = {req, req}, requests[0].formulation = "maggi", requests[1].formulation = "null_space";
    session_names = {"maggi", "null_space"};
  } else if (compare == "specialization") {
    requests = {req, req}, requests[1].full_model = true;
    session_names = {"specialized", "full model"};
  }
  std::vector<Session> sessions;
  for (const auto& r : requests) {
    int code = kOk;
    auto session = open_session(r, &code);
    if (!session) return code;
    sessions.push_back(std::move(*session));
  }
  const Scene& sc = sessions[0].scene;
  const Problem& pb = sessions[0].problem;

  std::vector<Method> methods =
      compare.empty() ? sc.work_precision.methods : std::vector<Method>{sc.integrator.method};
  if (!methods_text.empty()) {
    methods.clear();
    for (const auto& name : split_list(methods_text)) {
      auto m = method_from_name(name);
      if (!m) {
        std::cerr << "error: unknown method '" << name << "'\n  hint: methods: rk4, dopri5, rkf78, bulirsch_stoer, rosenbrock4, cvode_adams, cvode_bdf\n";
        return kUsage;
      }
      methods.push_back(*m);
    }
  }

  // the references: one per state layout (formulations), else one; under --compare
  // specialization the full model's (it has every kernel, and the states are the same)
  std::vector<Reference> refs;
  const std::size_t ref_sessions = compare == "formulations" ? sessions.size() : 1;
  for (std::size_t i = 0; i < ref_sessions; ++i) {
    const Session& se = sessions[compare == "specialization" ? 1 : i];
    Reference ref;
    std::string why;
    try {
      ref = make_reference(se.scene, se.problem, &why, true);
      if (ref.kind.empty() && !compare.empty()) {  // the closed form is for one formulation's state
        Scene numeric = se.scene;
        numeric.analytic.clear();
        ref = make_reference(numeric, se.problem, &why, true);
      }
    } catch (const IntegrationError& e) {
      std::cerr << sc.path << ": error: the reference run failed: " << e.what() << "\n"
                << "  hint: set work_precision: {reference: {method: rosenbrock4, rtol: 1e-16, atol: 1e-16}} "
                   "for stiff scenes\n";
      return kIntegrationFailed;
    }
    if (ref.kind.empty()) {
      std::cerr << format(Diagnostic{Severity::error, sc.analytic_at,
                                     "the closed form does not apply: " + why,
                                     "drop analytic: to use a long-double reference run"})
                << "\n";
      return kBadInput;
    }
    refs.push_back(std::move(ref));
  }

  if (!reference_out.empty()) {
    const Reference& ref = refs[0];
    const auto& names = sessions[compare == "specialization" ? 1 : 0].problem.model->state_names;
    std::string text =
        fmt::format("# maggi-gen work-precision {} reference: {}; check: {} (differs by {:.2e})\nt", sc.path,
                    ref.kind, ref.check_kind, ref.error_max);
    for (const auto& n : names) text += "," + n;
    text += "\n";
    const std::size_t n = std::size_t(ref.n_state);
    for (std::size_t k = 0; k < pb.times.size(); ++k) {
      text += fmt::format("{:.17g}", pb.times[k]);
      for (std::size_t i = 0; i < n; ++i) text += fmt::format(",{:.21Lg}", ref.x[k * n + i]);
      text += "\n";
    }
    std::string error;
    if (!maggi::write_atomically(reference_out, text, error)) {
      std::cerr << "error: " << error << "\n  hint: check that the folder of " << reference_out
                << " exists and is writable\n";
      return kBadInput;
    }
    fmt::print("wrote the reference to {}\n", reference_out);
  }

  std::vector<Variant> variants;
  const auto add = [&](std::string name, std::size_t session, std::size_t reference) {
    Variant v;
    v.name = std::move(name), v.session = session, v.reference = reference;
    v.opt.methods = methods;
    v.opt.repeats = repeats > 0 ? repeats : sc.work_precision.repeats;
    v.opt.verbose = true;
    v.opt.variant = v.name;
    v.opt.variant_per_method = methods.size() > 1;
    variants.push_back(std::move(v));
    return &variants.back();
  };
  if (compare.empty()) {
    add("", 0, 0);
  } else if (compare == "formulations") {
    add("maggi", 0, 0), add("null_space", 1, 1);
  } else if (compare == "specialization") {
    add("specialized", 0, 0), add("full model", 1, 0);
  } else if (compare == "stabilization") {
    add("none", 0, 0)->opt.stabilization = Stabilization::none;
    add("baumgarte", 0, 0)->opt.stabilization = Stabilization::baumgarte;
    add("projection", 0, 0)->opt.stabilization = Stabilization::projection;
  } else {
    add("double", 0, 0);
    add("long double", 0, 0)->opt.long_double = true;
  }

  fmt::print("work-precision {} (model {}, {} outputs, t = {:g} .. {:g}){}\n", sc.path, pb.model->name,
             pb.times.size(), pb.t0(), pb.t_end(), compare.empty() ? "" : ", --compare " + compare);
  for (std::size_t i = 0; i < sessions.size(); ++i) {
    const Session& se = sessions[i];
    const std::string tag = session_names[i].empty() ? "" : " (" + session_names[i] + ")";
    fmt::print("  model{}  {} {} ({:.2f} s; {})\n", tag, se.build.cache_hit ? "cached" : "compiled",
               se.build.directory, se.build.seconds, se.build_options.command_line());
    fmt::print("  backend{}  {}: {}\n", tag, se.backend, se.backend_reason);
    if (!se.formulation_choice.empty() && !compare.empty())
      fmt::print("  formulation{}  {}\n", tag, se.formulation_choice);
  }
  fmt::print("  jacobian   {} (rosenbrock4, cvode_adams, cvode_bdf)\n", pb.model->jacobian_kind);
  for (std::size_t i = 0; i < refs.size(); ++i) {
    const Reference& ref = refs[i];
    const std::string tag = refs.size() > 1 ? " (" + session_names[i] + ")" : "";
    fmt::print("  reference{}  {} ({:.3f} s{})\n", tag, ref.kind, ref.wall_s,
               ref.stats.steps ? fmt::format(", {} steps", ref.stats.steps) : "");
    fmt::print(
        "  check      {}: differs from the reference by {:.2e} (max over the grid), {:.2e} (t_end),\n"
        "             {:.2e} (energy), {:.2e} (reactions); errors below {:g}x that are at the reference "
        "floor\n",
        ref.check_kind, ref.error_max, ref.error_final, ref.error_energy, ref.error_reaction, kFloorFactor);
  }
  if (compare == "formulations")
    fmt::print(
        "  note       the state errors are in each formulation's own state (speeds vs q'), each against its "
        "own\n"
        "             reference; energy, residuals and reactions are the same quantities in both\n");
  fmt::print("  steps      free: no method's step is cut at the outputs; rkf78 and fixed steps reach them by\n"
             "             Hermite interpolation of the method's order (src/run/detail/hermite.hpp)\n");
  for (auto& v : variants) {
    v.rhs_s = rhs_call_seconds(sessions[v.session].problem, v.opt.long_double);
    fmt::print(
        "  rhs call{}  {:.3g} us (median of 5 batches at x0): rhs x that is the equations' share of a run\n",
        v.name.empty() ? "" : " (" + v.name + ")", v.rhs_s * 1e6);
  }
  fmt::print(
      "  error = max |x - x_ref| over the grid and all states; wall = median of {} runs, [min .. max] their "
      "spread\n\n",
      variants[0].opt.repeats);
  std::vector<WorkPrecisionRow> all;
  for (auto& v : variants) {
    if (!v.name.empty()) fmt::print("{}:\n", v.name);
    fmt::print("{:<12} {:<11} {:>10} {:>10} {:>10} {:>9} {:>7} {:>8} {:>9} {:>9}  {}\n", "method", "setting",
               "max_err", "final_err", "wall_ms", "rhs", "jac", "steps", "residual", "energy", "status");
    const Session& se = sessions[v.session];
    v.rows = sweep(se.scene, se.problem, refs[v.reference], v.opt);
    all.insert(all.end(), v.rows.begin(), v.rows.end());
  }
  std::vector<std::string> lines;  // the diagram's lines in order
  for (const auto& r : all)
    if (std::find(lines.begin(), lines.end(), r.line) == lines.end()) lines.push_back(r.line);

  const std::vector<double> levels{1e-4, 1e-8, 1e-12};
  fmt::print("\ntime to reach a maximum error (ms, fastest setting per line):\n");
  for (double level : levels) {
    std::string text;
    for (const auto& l : lines) {
      double best = -1;
      for (const auto& r : all)
        if (r.line == l && r.status == "ok" && !r.max_at_floor && r.acc.max_error <= level &&
            (best < 0 || r.wall_s < best))
          best = r.wall_s;
      text += fmt::format("  {} {}", l, best < 0 ? std::string("-") : fmt::format("{:.3f}", best * 1e3));
    }
    fmt::print("  {:.0e}:{}\n", level, text);
  }
  fmt::print(
      "\nwhat the spread of the repeats allows (fastest first; \"faster\" only where the ranges do not "
      "overlap):\n");
  for (const auto& s : ordering_statements(all, levels)) fmt::print("  {}\n", s);

  if (!out_dir.empty()) {
    std::filesystem::create_directories(out_dir);
    const std::string csv = out_dir + "/work-precision.csv", svg = out_dir + "/work-precision.svg";
    // the load the timings were taken at: other processes share the cores, and the spread
    // (wall_min_s .. wall_max_s over the repeats) says which differences are noise
    double load[3] = {-1, -1, -1};
    if (std::FILE* f = std::fopen("/proc/loadavg", "r")) {
      if (std::fscanf(f, "%lf %lf %lf", &load[0], &load[1], &load[2]) != 3) load[0] = load[1] = load[2] = -1;
      std::fclose(f);
    }
    std::string ref_text;
    for (std::size_t i = 0; i < refs.size(); ++i)
      ref_text +=
          fmt::format("{}reference{}: {}; check: {}", i ? "; " : "",
                      refs.size() > 1 ? " (" + session_names[i] + ")" : "", refs[i].kind, refs[i].check_kind);
    std::string out = fmt::format(
        "# maggi-gen work-precision {}{}; repeats {}; load average {:.2f} {:.2f} {:.2f} "
        "(1, 5, 15 min) on {} cores; {}\n",
        sc.path, compare.empty() ? "" : " --compare " + compare, variants[0].opt.repeats, load[0], load[1],
        load[2], std::thread::hardware_concurrency(), ref_text);
    out +=
        "method,rtol,atol,step,max_error,final_error,wall_s,rhs_evals,jacobian_evals,steps,rejected,"
        "residual,energy_drift,status,max_at_floor,final_at_floor,ref_error_max,ref_error_final,wall_min_s,"
        "wall_max_s,"
        "rhs_cost_s,reaction_error,ref_error_energy,ref_error_reaction,variant\n";
    for (const auto& v : variants) {
      const Reference& ref = refs[v.reference];
      for (const auto& r : v.rows)
        out += fmt::format(
            "{},{:g},{:g},{:.17g},{:.6e},{:.6e},{:.6e},{},{},{},{},{:.3e},{:.3e},{},{},{},{:.3e},{:.3e},{:."
            "6e},{:.6e},"
            "{:.6e},{:.3e},{:.3e},{:.3e},{}\n",
            name_of(r.method), r.rtol, r.atol, r.step, r.acc.max_error, r.acc.final_error, r.wall_s,
            r.stats.rhs_evals, r.stats.jacobian_evals, r.stats.steps, r.stats.rejected, r.acc.residual,
            r.acc.energy_drift, r.status == "ok" ? "ok" : "failed", int(r.max_at_floor),
            int(r.final_at_floor), ref.error_max, ref.error_final, r.wall_min_s, r.wall_max_s,
            double(r.stats.rhs_evals) * v.rhs_s, r.acc.reaction_error, ref.error_energy, ref.error_reaction,
            r.variant);
    }
    // the panels: the measures asked for, else every one some row has a value for
    if (measures.empty())
      for (const char* m : kMeasures) {
        bool any = false;
        for (const auto& r : all)
          any = any || (r.status == "ok" && std::isfinite(measure_of(r.acc, m)) && measure_of(r.acc, m) > 0);
        if (std::string(m) == "energy_drift")  // 0 everywhere when no header has the energy kernels
          any = any && std::any_of(refs.begin(), refs.end(), [](const Reference& r) {
                  return !r.energy.empty() && std::isfinite(r.energy[0]);
                });
        if (any) measures.push_back(m);
      }
    std::vector<LogLogPanel> panels;
    for (const auto& m : measures) {
      LogLogPanel panel{measure_title(m), m, {}, 0};
      for (const auto& ref : refs) panel.floor = std::max(panel.floor, floor_of(ref, m));
      for (const auto& l : lines) {
        Series s{l, {}, {}}, limit{l + " rhs only", {}, {}, true};
        for (const auto& v : variants)
          for (const auto& r : v.rows) {
            if (r.line != l || r.status != "ok") continue;
            const double y = measure_of(r.acc, m);
            s.x.push_back(r.wall_s), s.y.push_back(y), s.x_lo.push_back(r.wall_min_s),
                s.x_hi.push_back(r.wall_max_s);
            // the limit: rhs evaluations x the measured cost of one, dashed in the line's colour
            limit.x.push_back(double(r.stats.rhs_evals) * v.rhs_s), limit.y.push_back(y);
          }
        panel.series.push_back(s);
        panel.series.push_back(limit);
      }
      panels.push_back(std::move(panel));
    }
    const std::string title = fmt::format("work-precision: {} ({}){}", pb.model->name, sc.path,
                                          compare.empty() ? "" : ", --compare " + compare);
    // both files or neither
    std::string error;
    if (!maggi::write_all_atomically(
            {{csv, out}, {svg, loglog_panels_svg(panels, title, "wall time per run (s)")}}, error)) {
      std::cerr << "error: " << error << "\n  hint: check that " << out_dir
                << " is a writable folder; nothing was written\n";
      return kBadInput;
    }
    fmt::print("\nwrote {} and {} ({} panels: {})\n", csv, svg, panels.size(), fmt::join(measures, ", "));
  }
  return kOk;
}

}  // namespace maggi::run
