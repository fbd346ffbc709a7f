// maggi-gen simulate SCENE.yaml [-o FILE.csv] [--plot FILE.svg]
#include <cmath>
#include <iostream>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "driver/pipeline.hpp"
#include "emit/emit.hpp"
#include "run/commands.hpp"
#include "run/integrate.hpp"
#include "run/report.hpp"
#include "run/session.hpp"
#include "run/stabilization.hpp"

namespace maggi::run {

int simulate_main(int argc, char** argv) {
  CLI::App app{"Integrate a scene: compile the model's emitted header, run it, write CSV and a plot",
               argc > 0 ? argv[0] : "simulate"};
  SessionRequest req;
  std::string csv_path, plot_path, method;
  double rtol = 0, atol = 0, step = -1;
  bool quiet = false;
  app.set_version_flag("--version", std::string("maggi-gen ") + maggi::kVersion);
  app.footer(kExitCodesHelp);
  app.add_option("scene", req.scene_path, "scene file (YAML)")->required();
  app.add_option("-o,--output", csv_path, "write the outputs as CSV (on a failed integration: the rows up to it)");
  app.add_option("--set", req.settings,
                 "NAME=VALUE: set a parameter or an initial value (a number or a constant such as pi/4); "
                 "repeatable; no recompile")
      ->allow_extra_args(false);
  app.add_option("--plot", plot_path, "write an SVG plot of the outputs");
  app.add_option("--method", method, "override the scene's integrator: rk4, dopri5, rkf78, bulirsch_stoer, rosenbrock4, cvode_adams, cvode_bdf");
  app.add_option("--rtol", rtol, "override the relative tolerance");
  app.add_option("--atol", atol, "override the absolute tolerance");
  app.add_option("--step", step, "fixed step size (0: adaptive)");
  app.add_option("--t-end", req.t_end, "override the end time");
  app.add_option("--header", req.header_path, "use this emitted header instead of running the pipeline");
  app.add_option("--backend", req.backend,
                 "auto (the cached compiled object, else the tape evaluator now and the compile in the background), "
                 "compiled (compile and wait), interpreted (the tape evaluator)");
  app.add_flag("-q,--quiet", quiet, "no summary");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kOk : kUsage;
  }

  // Overrides are checked as given: a zero, negative or NaN tolerance must not be dropped silently.
  const auto bad = [&](const char* opt, const char* what) {
    std::cerr << "error: " << opt << " must be " << what << "\n  hint: e.g. --rtol 1e-8 --atol 1e-11 --step 0.01 "
              << "--t-end 20\n";
    return kUsage;
  };
  if (app.count("--rtol") && !(rtol > 0 && rtol < 1)) return bad("--rtol", "a number in (0, 1)");
  if (app.count("--atol") && !(atol > 0 && std::isfinite(atol))) return bad("--atol", "a positive number");
  if (app.count("--step") && !(step >= 0 && std::isfinite(step))) return bad("--step", "0 (adaptive) or a positive number");
  if (req.t_end && !std::isfinite(*req.t_end)) return bad("--t-end", "a finite number");

  int code = kOk;
  req.method = method;  // the kernel set: a jacobian only for the methods that use one
  auto session = open_session(req, &code);
  if (!session) return code;
  Scene& sc = session->scene;
  Problem& pb = session->problem;

  RunSettings rs = RunSettings::from(sc);
  if (!method.empty()) {
    auto m = method_from_name(method);
    if (!m) {
      std::cerr << "error: unknown method '" << method << "'\n  hint: methods: rk4, dopri5, rkf78, bulirsch_stoer, rosenbrock4, cvode_adams, cvode_bdf\n";
      return kUsage;
    }
    rs.method = *m;
  }
  if (rtol > 0) rs.rtol = rtol;
  if (atol > 0) rs.atol = atol;
  if (step >= 0) rs.step = step;
  if (rs.method == Method::rk4 && !(rs.step > 0)) {
    std::cerr << sc.path << ": error: rk4 is a fixed-step method and needs a step size\n"
              << "  hint: add step: under integrator: or pass --step\n";
    return kUsage;
  }

  // A singular set the scene asked for (formulation: maggi) is a note, not a warning with a hint to undo it.
  const bool forced = sc.formulation != "auto";
  if (pb.model->n_pivots > 0 && !quiet) {
    std::cerr << sc.path << (forced ? ": note: " : ": warning: ") << "the " << pb.model->formulation_kind
              << " formulation of model '" << pb.model->name << "' divides by "
              << fmt::format("{}", fmt::join(pb.model->pivot_names, ", "))
              << "; the run stops if the trajectory reaches that singular set\n";
    if (!forced) std::cerr << "  hint: formulation: null_space has none\n";
  }
  const std::string formulation =
      session->formulation_choice.empty() ? pb.model->formulation_kind : session->formulation_choice;
  std::vector<std::string> comments{
      fmt::format("maggi-gen {} simulate {}: model {}", maggi::kVersion, sc.path, pb.model->name),
      "formulation " + formulation, "method " + describe(rs)};
  for (const auto& item : req.settings) comments.push_back("--set " + item);

  ProgressBar bar(pb.t0(), pb.t_end(), "simulate");
  rs.progress = [&bar](double t) { bar.update(t); };
  Trajectory<double> tr;
  RunStats st;
  try {
    st = integrate(pb, rs, tr);
  } catch (const IntegrationError& e) {
    bar.finish();
    const std::string what = e.what();
    const char* hint = what.find("singular set") != std::string::npos
                           ? "this formulation cannot pass its singular set; formulation: null_space integrates through it"
                       : what.find("scene's input") != std::string::npos
                           ? "change the input's expression under inputs: so that it is finite from t_start to t_end"
                       : what.find("right-hand side is not finite") != std::string::npos
                           ? "check the parameters (masses and inertias positive) and the initial state"
                           : "tighten the tolerances, reduce the step, or use rosenbrock4 for stiff scenes";
    std::cerr << sc.path << ": error: integration failed: " << what << "\n  hint: " << hint << "\n";
    if (!csv_path.empty()) {  // the rows up to the failure are kept (integrate cuts off the rest)
      const Columns cols = output_columns(pb, tr, sc.outputs);
      comments.push_back(fmt::format("integration failed: {}; the rows end at the last output time before it", what));
      if (!write_csv(csv_path, cols, comments)) {
        std::cerr << csv_path << ": error: cannot write the CSV file\n";
      } else {
        std::cerr << csv_path << ": note: wrote the " << cols.rows() << " rows up to the failure"
                  << (cols.rows() ? fmt::format(" (t = {:g} .. {:g})", cols.at(0, 0), cols.at(cols.rows() - 1, 0)) : "")
                  << "\n";
      }
    }
    return kIntegrationFailed;
  }
  bar.finish();

  const Columns cols = output_columns(pb, tr, sc.outputs);
  // The CSV and the plot are written together or not at all (temporaries, then renames).
  std::vector<std::pair<std::string, std::string>> files;
  if (!csv_path.empty()) files.emplace_back(csv_path, csv_text(cols, comments));
  if (!plot_path.empty()) files.emplace_back(plot_path, time_plot_svg(cols, fmt::format("{}: {}", pb.model->name, sc.path)));
  std::string write_error;
  if (!files.empty() && !maggi::write_all_atomically(files, write_error)) {
    std::cerr << "error: " << write_error << "\n  hint: check that the output folders exist and are writable; "
              << "nothing was written\n";
    return kBadInput;
  }
  if (quiet) return kOk;

  const CompiledModel& m = *pb.model;
  const auto E = energies(pb, tr);
  double drift = 0;
  for (double e : E) drift = std::max(drift, std::abs(e - E.front()));
  std::string final_state;
  for (int i = 0; i < m.n_state; ++i)
    final_state += fmt::format("{}{} = {:.10g}", i ? ", " : "", m.state_names[std::size_t(i)], tr.row(tr.t.size() - 1)[i]);
  fmt::print("simulate {} (model {}, {} states)\n", sc.path, m.name, m.n_state);
  if (session->backend == "interpreted")
    fmt::print("  model     {} (tape evaluator)\n", m.name);
  else
    fmt::print("  model     {} {} ({:.2f} s)\n", session->build.cache_hit ? "cached" : "compiled",
               session->build.directory, session->build.seconds);
  fmt::print("  backend   {}: {}\n", session->backend, session->backend_reason);
  if (m.backend == "compiled" && m.kernel_sources != "all kernels from the compiled object")
    fmt::print("  kernels   {}\n", m.kernel_sources);
  fmt::print("  compiler  {} (kernel set {})\n", session->build_options.command_line(), session->build_options.kernel_set());
  if (const auto& sp = session->specialization) {
    std::vector<std::string> folded;
    for (const auto& f : sp->folded) folded.push_back(f.name + " = " + f.text);
    fmt::print("  effects   {}{}{}\n", sp->enabled.empty() ? "none" : fmt::format("{}", fmt::join(sp->enabled, ", ")),
               sp->disabled.empty() ? "" : fmt::format(" (compiled out: {})", fmt::join(sp->disabled, ", ")),
               folded.empty() ? "" : fmt::format("; fixed {}", fmt::join(folded, ", ")));
  }
  if (rs.method == Method::rosenbrock4 || is_cvode(rs.method))
    fmt::print("  jacobian  {}\n", m.jacobian_kind);
  fmt::print("  formulation {}\n", formulation);
  if (!req.settings.empty()) fmt::print("  set       {} (--set; parameters and initial values at run time)\n", fmt::join(req.settings, ", "));
  fmt::print("  method    {}\n", describe(rs));
  const bool drifts = m.n_holonomic > 0 || (m.formulation_kind == "null_space" && m.n_constraints > 0);
  if (rs.stabilization != Stabilization::none && !drifts)
    fmt::print("  drift     nothing to stabilize: no holonomic rows, and this layout keeps the velocity rows by construction\n");
  else if (rs.stabilization == Stabilization::baumgarte)
    fmt::print("  drift     Baumgarte, alpha = {:g} /time ({})\n", st.baumgarte_alpha, gain_rule(rs));
  else if (rs.stabilization == Stabilization::projection)
    fmt::print("  drift     projection after each step: {} projections, {} Gauss-Newton iterations\n", st.projections,
               st.projection_iterations);
  fmt::print("  span      t = {:g} .. {:g}, {} outputs\n", pb.t0(), pb.t_end(), tr.t.size());
  fmt::print("  work      {} steps{}, {} rhs evaluations, {} jacobians, {:.3f} ms\n", st.steps,
             st.rejected >= 0 ? fmt::format(" ({} rejected)", st.rejected) : "", st.rhs_evals,
             st.jacobian_evals, st.wall_s * 1e3);
  fmt::print("  final     {}\n", final_state);
  if (m.f64.kinetic_energy)
    fmt::print("  energy    E = T + V: E(0) = {:.12g}, E(end) = {:.12g}, max |E - E(0)| = {:.3g}\n", E.front(), E.back(),
               drift);
  if (m.f64.constraint_residuals || m.n_constraints == 0) {  // a scene without residuals has no code for them
    const ResidualMaxima res = residual_maxima(pb, tr);
    fmt::print("  residual  position level max |f(q,t)| = {}, velocity level max |a q' + a_t| = {:.3g}\n",
               m.n_holonomic > 0 ? fmt::format("{:.3g}", res.position) : "- (no holonomic rows)", res.velocity);
  }
  if (!csv_path.empty()) fmt::print("  wrote     {} ({} rows: {})\n", csv_path, cols.rows(), fmt::format("{}", fmt::join(cols.names, ",")));
  if (!plot_path.empty()) fmt::print("  wrote     {}\n", plot_path);
  return kOk;
}

}  // namespace maggi::run
