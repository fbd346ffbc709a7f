// maggi-gen work-precision SCENE.yaml [-o DIR]
#include "run/work_precision.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <cstdio>
#include <limits>
#include <thread>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "driver/pipeline.hpp"
#include "emit/emit.hpp"
#include "run/commands.hpp"
#include "run/free_sled.hpp"
#include "run/report.hpp"
#include "run/session.hpp"

namespace maggi::run {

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
  // the reactions along the reference, in long double, for the reaction error
  if (const auto& k = pb.model->kernels<long double>(); k.reactions && pb.model->n_constraints > 0) {
    const std::size_t m = std::size_t(pb.model->n_constraints), n = std::size_t(ref.n_state);
    std::vector<long double> p(pb.p.begin(), pb.p.end()), u(pb.u.begin(), pb.u.end());
    ref.reactions.resize(pb.times.size() * m);
    for (std::size_t j = 0; j < pb.times.size(); ++j) {
      const long double t = pb.times[j];
      pb.update_inputs(t, u.data());
      k.reactions(t, ref.x.data() + j * n, p.data(), u.data(), ref.reactions.data() + j * m);
    }
  }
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
  if (!ref.reactions.empty()) {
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
  for (Method m : opt.methods) {
    for (RunSettings rs : settings_for(sc, pb, m)) {
      rs.max_steps = sc.integrator.max_steps;
      rs.free_steps = true;  // the output grid does not limit any method's step (issue 18 item 1)
      // the scene's drift control applies to every row (the reference, a tight long-double run,
      // is left unstabilized: on the exact solution the corrections vanish)
      rs.stabilization = sc.stabilization.method, rs.baumgarte_alpha = sc.stabilization.alpha;
      WorkPrecisionRow row;
      row.method = m, row.rtol = rs.step > 0 ? 0 : rs.rtol, row.atol = rs.step > 0 ? 0 : rs.atol;
      row.step = rs.step;
      std::vector<double> walls;
      bool too_slow = false;
      try {
        for (int rep = 0; rep < opt.repeats; ++rep) {
          row.stats = integrate(pb, rs, tr);
          walls.push_back(row.stats.wall_s);
          if (row.stats.wall_s > opt.max_seconds_per_run / 4) break;  // slow: one sample is enough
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

double rhs_call_seconds(const Problem& pb) {
  const Kernels<double>& k = pb.model->kernels<double>();
  std::vector<double> p(pb.p), u(pb.u), x(pb.x0), xdot(pb.x0.size());
  const auto batch = [&](long calls) {
    const auto start = std::chrono::steady_clock::now();
    for (long c = 0; c < calls; ++c) {
      const double t = pb.t0() + 1e-9 * double(c % 2);  // keep the call from being hoisted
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

double time_to_reach(const std::vector<WorkPrecisionRow>& rows, Method m, double level) {
  double best = -1;
  for (const auto& r : rows)
    if (r.method == m && r.status == "ok" && !r.max_at_floor && r.acc.max_error <= level && (best < 0 || r.wall_s < best))
      best = r.wall_s;
  return best;
}

int work_precision_main(int argc, char** argv) {
  CLI::App app{"Work-precision of every integrator on a scene against a reference solution",
               argc > 0 ? argv[0] : "work-precision"};
  SessionRequest req;
  std::string out_dir, methods_text;
  int repeats = 0;
  app.set_version_flag("--version", std::string("maggi-gen ") + maggi::kVersion);
  app.footer(kExitCodesHelp);
  app.add_option("scene", req.scene_path, "scene file (YAML)")->required();
  app.add_option("-o,--output", out_dir, "write DIR/work-precision.csv and DIR/work-precision.svg");
  app.add_option("--repeats", repeats, "timing repeats per setting (median; default: the scene's, else 5)");
  app.add_option("--methods", methods_text, "comma-separated subset: rk4,dopri5,rkf78,bulirsch_stoer,rosenbrock4,cvode_adams,cvode_bdf");
  app.add_option("--header", req.header_path, "use this emitted header instead of running the pipeline");
  app.add_option("--backend", req.backend, "auto, compiled or interpreted (as for simulate)");
  req.jacobian = true;     // the sweep runs rosenbrock4 and CVODE
  req.long_double = true;  // and a long double reference
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kOk : kUsage;
  }
  int code = kOk;
  auto session = open_session(req, &code);
  if (!session) return code;
  const Scene& sc = session->scene;
  const Problem& pb = session->problem;

  SweepOptions opt;
  opt.methods = sc.work_precision.methods;
  opt.repeats = repeats > 0 ? repeats : sc.work_precision.repeats;
  opt.verbose = true;
  if (!methods_text.empty()) {
    opt.methods.clear();
    std::size_t i = 0;
    while (i <= methods_text.size()) {
      const std::size_t j = std::min(methods_text.find(',', i), methods_text.size());
      const std::string name = methods_text.substr(i, j - i);
      auto m = method_from_name(name);
      if (!m) {
        std::cerr << "error: unknown method '" << name << "'\n  hint: methods: rk4, dopri5, rkf78, bulirsch_stoer, rosenbrock4, cvode_adams, cvode_bdf\n";
        return kUsage;
      }
      opt.methods.push_back(*m);
      i = j + 1;
    }
  }

  Reference ref;
  std::string why;
  try {
    ref = make_reference(sc, pb, &why, true);
  } catch (const IntegrationError& e) {
    std::cerr << sc.path << ": error: the reference run failed: " << e.what() << "\n"
              << "  hint: set work_precision: {reference: {method: rosenbrock4, rtol: 1e-16, atol: 1e-16}} for stiff scenes\n";
    return kIntegrationFailed;
  }
  if (ref.kind.empty()) {
    std::cerr << format(Diagnostic{Severity::error, sc.analytic_at, "the closed form does not apply: " + why,
                                   "drop analytic: to use a long-double reference run"})
              << "\n";
    return kBadInput;
  }

  fmt::print("work-precision {} (model {}, {} outputs, t = {:g} .. {:g})\n", sc.path, pb.model->name,
             pb.times.size(), pb.t0(), pb.t_end());
  fmt::print("  model      {} {} ({:.2f} s; {})\n", session->build.cache_hit ? "cached" : "compiled",
             session->build.directory, session->build.seconds, session->build_options.command_line());
  fmt::print("  backend    {}: {}\n", session->backend, session->backend_reason);
  fmt::print("  jacobian   {} (rosenbrock4, cvode_adams, cvode_bdf)\n", pb.model->jacobian_kind);
  fmt::print("  reference  {} ({:.3f} s{})\n", ref.kind, ref.wall_s,
             ref.stats.steps ? fmt::format(", {} steps", ref.stats.steps) : "");
  fmt::print("  check      {}: differs from the reference by {:.2e} (max over the grid), {:.2e} (t_end),\n"
             "             {:.2e} (energy); errors below {:g}x that are at the reference floor\n",
             ref.check_kind, ref.error_max, ref.error_final, ref.error_energy, kFloorFactor);
  fmt::print("  steps      free: no method's step is cut at the outputs; rkf78 and fixed steps reach them by\n"
             "             Hermite interpolation of the method's order (src/run/detail/hermite.hpp)\n");
  const double rhs_s = rhs_call_seconds(pb);
  fmt::print("  rhs call   {:.3g} us (median of 5 batches at x0): rhs x that is the equations' share of a run\n",
             rhs_s * 1e6);
  fmt::print("  error = max |x - x_ref| over the grid and all states; wall = median of {} runs\n\n", opt.repeats);
  fmt::print("{:<12} {:<11} {:>10} {:>10} {:>10} {:>9} {:>7} {:>8} {:>9} {:>9}  {}\n", "method", "setting",
             "max_err", "final_err", "wall_ms", "rhs", "jac", "steps", "residual", "energy", "status");
  const auto rows = sweep(sc, pb, ref, opt);

  fmt::print("\ntime to reach a maximum error (ms, fastest setting per method):\n");
  for (double level : {1e-4, 1e-8, 1e-12}) {
    std::string line;
    for (Method m : opt.methods) {
      const double t = time_to_reach(rows, m, level);
      line += fmt::format("  {} {}", name_of(m), t < 0 ? std::string("-") : fmt::format("{:.3f}", t * 1e3));
    }
    fmt::print("  {:.0e}:{}\n", level, line);
  }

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
    std::string out = fmt::format("# maggi-gen work-precision {}; repeats {}; load average {:.2f} {:.2f} {:.2f} "
                                  "(1, 5, 15 min) on {} cores; reference: {}; check: {}\n",
                                  sc.path, opt.repeats, load[0], load[1], load[2],
                                  std::thread::hardware_concurrency(), ref.kind, ref.check_kind);
    out +=
        "method,rtol,atol,step,max_error,final_error,wall_s,rhs_evals,jacobian_evals,steps,rejected,"
           "residual,energy_drift,status,max_at_floor,final_at_floor,ref_error_max,ref_error_final,wall_min_s,wall_max_s,rhs_cost_s,reaction_error\n";
    for (const auto& r : rows)
      out += fmt::format("{},{:g},{:g},{:.17g},{:.6e},{:.6e},{:.6e},{},{},{},{},{:.3e},{:.3e},{},{},{},{:.3e},{:.3e},{:.6e},{:.6e},{:.6e},{:.3e}\n",
                         name_of(r.method),
                         r.rtol, r.atol, r.step, r.acc.max_error, r.acc.final_error, r.wall_s, r.stats.rhs_evals,
                         r.stats.jacobian_evals, r.stats.steps, r.stats.rejected, r.acc.residual,
                         r.acc.energy_drift, r.status == "ok" ? "ok" : "failed", int(r.max_at_floor),
                         int(r.final_at_floor), ref.error_max, ref.error_final, r.wall_min_s, r.wall_max_s,
                         double(r.stats.rhs_evals) * rhs_s, r.acc.reaction_error);
    std::vector<Series> series;
    for (Method m : opt.methods) {
      Series s{name_of(m), {}, {}};
      for (const auto& r : rows)
        if (r.method == m && r.status == "ok") s.x.push_back(r.wall_s), s.y.push_back(r.acc.max_error);
      series.push_back(s);
      // the limit: rhs evaluations x the measured cost of one, dashed in the method's colour
      Series limit{name_of(m) + std::string(" rhs only"), {}, {}, true};
      for (const auto& r : rows)
        if (r.method == m && r.status == "ok") limit.x.push_back(double(r.stats.rhs_evals) * rhs_s), limit.y.push_back(r.acc.max_error);
      series.push_back(limit);
    }
    // both files or neither
    std::string error;
    if (!maggi::write_all_atomically(
            {{csv, out},
             {svg, loglog_plot_svg(series, fmt::format("work-precision: {} ({})", pb.model->name, sc.path),
                                   "wall time per run (s)", "max error over the grid", kFloorFactor * ref.error_max)}},
            error)) {
      std::cerr << "error: " << error << "\n  hint: check that " << out_dir
                << " is a writable folder; nothing was written\n";
      return kBadInput;
    }
    fmt::print("\nwrote {} and {}\n", csv, svg);
  }
  return kOk;
}

}  // namespace maggi::run
