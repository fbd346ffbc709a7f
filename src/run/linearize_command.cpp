// maggi-gen linearize SCENE.yaml [--sweep NAME=a:b:n] [-o sweep.csv] [--plot sweep.svg] [--second-order]
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <iostream>

#include "run/commands.hpp"
#include "run/linearize.hpp"
#include "run/report.hpp"
#include "run/session.hpp"

namespace maggi::run {

namespace {

std::string num(double v) {
  return std::abs(v) < 5e-16 ? "0" : fmt::format("{:.6g}", v);
}

// parts below 1e-13 |lambda| are rounding (printed as 0)
std::string complex_text(std::complex<double> l, bool pair) {
  const double re = std::abs(l.real()) <= 1e-13 * std::abs(l) ? 0 : l.real();
  if (!pair) return num(re);
  return fmt::format("{} ± {}i", num(re), num(std::abs(l.imag())));
}

void print_matrix(const char* name, const Eigen::MatrixXd& M, const std::vector<std::string>& rows,
                  const std::vector<std::string>& cols) {
  fmt::print("  {} ({} x {}){}\n", name, M.rows(), M.cols(), M.size() == 0 ? ": empty" : "");
  if (M.size() == 0) return;
  std::size_t w = 6;
  for (const auto& r : rows) w = std::max(w, r.size());
  fmt::print("    {:>{}}", "", w);
  for (const auto& c : cols) fmt::print(" {:>13}", c.substr(0, 13));
  fmt::print("\n");
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    fmt::print("    {:>{}}", rows[std::size_t(i)], w);
    for (Eigen::Index j = 0; j < M.cols(); ++j) fmt::print(" {:>13}", num(M(i, j)));
    fmt::print("\n");
  }
}

void print_modes(const std::vector<Mode>& modes) {
  fmt::print(
      "  modes (eigenvalues of A, most unstable first; dominant: |component| of the eigenvector scaled to "
      "its largest, in the reduced state's units)\n");
  int k = 0;
  for (const Mode& md : modes) {
    std::string what;
    if (md.kind == "zero")
      what = "zero: neutral (a conserved quantity or a family of steady motions)";
    else if (!md.pair)
      what =
          fmt::format("{}: time constant {} ({} {})", md.kind, num(md.time_constant),
                      md.lambda.real() < 0 ? "decay rate" : "growth rate", num(std::abs(md.lambda.real())));
    else
      what =
          fmt::format("{}: frequency {} rad/s ({} Hz), natural {} rad/s, damping ratio {}{}", md.kind,
                      num(md.omega_d), num(md.omega_d / (2 * M_PI)), num(md.omega_n), num(md.zeta),
                      md.time_constant > 0 ? fmt::format(", time constant {}", num(md.time_constant)) : "");
    std::string dom;
    for (const auto& [n, a] : md.dominant) dom += fmt::format("{}{} {:.2g}", dom.empty() ? "" : ", ", n, a);
    fmt::print("    {:>2}  lambda = {:<26} {}\n        dominant: {}\n", ++k, complex_text(md.lambda, md.pair),
               what, dom);
  }
}

}  // namespace

int linearize_main(int argc, char** argv) {
  CLI::App app{
      "Linearize a scene's model about a steady motion (the scene's operating_point:): the minimal "
      "linear system on the constraint manifold, its modes, and sweeps of a parameter",
      argc > 0 ? argv[0] : "linearize"};
  SessionRequest req;
  req.purpose = ScenePurpose::linearize;
  std::string sweep_text, csv_path, plot_path;
  bool second = false, quiet = false;
  app.add_option("scene", req.scene_path, "scene file (YAML) with an operating_point: section")->required();
  app.add_option(
      "--sweep", sweep_text,
      "NAME=a:b:n: n values of a parameter, input or state from a to b (a speed scales all speeds of "
      "the point together; free: values are re-solved at each)");
  app.add_option("-o,--output", csv_path, "write the sweep as CSV (NAME, re_k, im_k per branch)");
  app.add_option("--plot", plot_path, "write an SVG plot of the sweep's real and imaginary parts");
  app.add_flag("--second-order", second, "also print M q'' + C q' + K q = F u in the reduced coordinates");
  app.add_option("--header", req.header_path, "use this emitted header instead of running the pipeline");
  app.add_flag("-q,--quiet", quiet, "only the eigenvalues (and the critical values of a sweep)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kOk : kUsage;
  }
  std::optional<SweepSpec> sweep;
  if (!sweep_text.empty()) {
    std::string err;
    sweep = parse_sweep(sweep_text, &err);
    if (!sweep) {
      std::cerr << "error: " << err << "\n  hint: e.g. --sweep spin_rate=0:20:201\n";
      return kUsage;
    }
  } else if (!csv_path.empty() || !plot_path.empty()) {
    std::cerr << "error: -o and --plot write a sweep\n  hint: add --sweep NAME=a:b:n\n";
    return kUsage;
  }

  int code = kOk;
  auto session = open_session(req, &code);
  if (!session) return code;
  const Scene& sc = session->scene;
  const CompiledModel& m = *session->problem.model;
  Diagnostics diags;
  auto lin = Linearizer::make(sc, session->problem, diags);
  if (!lin) {
    std::cerr << format(diags);
    return kBadInput;
  }
  const auto t0 = std::chrono::steady_clock::now();
  auto sys = lin->linearize(diags);
  const double lin_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!sys) {
    std::cerr << format(diags);
    return kBadInput;
  }
  const auto modes = modes_of(*sys);
  if (!quiet) {
    fmt::print("linearize {} (model {}, {} formulation, {} states)\n", sc.path, m.name, m.formulation_kind,
               m.n_state);
    fmt::print("  model     {} {} ({:.2f} s)\n", session->build.cache_hit ? "cached" : "compiled",
               session->build.directory, session->build.seconds);
    std::string pt;
    for (int i = 0; i < m.n_state; ++i)
      pt += fmt::format("{}{} = {:.12g}", i ? ", " : "", m.state_names[std::size_t(i)],
                        sys->point.x[std::size_t(i)]);
    fmt::print("  point     {}\n", pt);
    if (!sys->solved.empty())
      fmt::print("  holonomic {} solved by Newton on f(q) = 0 ({} iterations)\n",
                 fmt::join(sys->solved, ", "), sys->newton_iterations);
    if (!sys->free.empty())
      fmt::print("  completed {} by the steady-motion solver ({} Gauss-Newton iterations)\n",
                 fmt::join(sys->free, ", "), sys->steady_iterations);
    fmt::print("  steady    max |d/dt| of the reduced states{} = {:.3g} (tolerance {:.3g})\n",
               sc.operating_point && !sc.operating_point->conditions.empty() ? " and the conditions" : "",
               sys->steady_residual, sys->steady_tolerance);
    fmt::print("  cyclic    {} ({})\n",
               sys->cyclic.empty() ? "none" : fmt::format("{}", fmt::join(sys->cyclic, ", ")),
               sys->cyclic_detected ? "detected: their columns of A vanish; dropped"
                                    : "as the scene lists them; dropped");
    if (!sys->eliminated.empty())
      fmt::print(
          "  tangent   {} eliminated: the constraint rows fix them (basis of the tangent space in the other "
          "states)\n",
          fmt::join(sys->eliminated, ", "));
    fmt::print("  A from    {}\n", sys->jacobian_source);
    fmt::print("  B from    {}\n", sys->input_jacobian_source);
    fmt::print("  state     {} ({} of {})\n", fmt::join(sys->state_names, ", "), sys->state_names.size(),
               m.n_state);
    print_matrix("A", sys->A, sys->state_names, sys->state_names);
    print_matrix("B", sys->B, sys->state_names, sys->input_names);
  }
  print_modes(modes);
  if (second) {
    std::string why;
    if (auto f = second_order_form(*sys, m, &why)) {
      fmt::print("  second-order form M q'' + C q' + K q = F u in ({}), M {}\n",
                 fmt::join(f->coordinates, ", "),
                 f->mass_from_kinetic_energy ? "the Hessian of T" : "= I (no kinetic_energy in the header)");
      print_matrix("M", f->M, f->coordinates, f->coordinates);
      print_matrix("C", f->C, f->coordinates, f->coordinates);
      print_matrix("K", f->K, f->coordinates, f->coordinates);
      print_matrix("F", f->F, f->coordinates, sys->input_names);
    } else {
      fmt::print("  second-order form: none: {}\n", why);
    }
  }
  if (!quiet) fmt::print("  time      {:.3f} ms (completion, Jacobians, reduction)\n", lin_s * 1e3);
  if (!sweep) return kOk;

  auto res = lin->sweep(*sweep, diags);
  if (!res) {
    std::cerr << format(diags);
    return kBadInput;
  }
  const std::size_t nb = res->branches.front().size();
  fmt::print("  sweep     {} = {:g} .. {:g}, {} points, {} branches: {:.3f} s\n", sweep->name, sweep->a,
             sweep->b, sweep->n, nb, res->seconds);
  if (res->critical.empty()) fmt::print("  critical  none: no real part changes sign in the range\n");
  for (const auto& cv : res->critical)
    fmt::print("  critical  {} = {:.15g}: {} (branch {}{}: {}; lambda there {})\n", sweep->name, cv.value,
               cv.becomes_unstable ? "unstable above" : "stable above", cv.branch + 1,
               cv.pair ? " and its conjugate" : "", cv.how,
               complex_text(cv.lambda, std::abs(cv.lambda.imag()) > 0));
  if (!csv_path.empty()) {
    Columns c;
    c.names.push_back(sweep->name);
    for (std::size_t b = 0; b < nb; ++b) {
      c.names.push_back(fmt::format("re_{}", b + 1));
      c.names.push_back(fmt::format("im_{}", b + 1));
    }
    for (std::size_t k = 0; k < res->values.size(); ++k) {
      c.values.push_back(res->values[k]);
      for (const auto& l : res->branches[k]) c.values.push_back(l.real()), c.values.push_back(l.imag());
    }
    if (!write_csv(csv_path, c)) {
      std::cerr << csv_path << ": error: cannot write the CSV file\n";
      return kBadInput;
    }
    fmt::print("  wrote     {}\n", csv_path);
  }
  if (!plot_path.empty()) {
    Panel re{"Re(lambda)", {}}, im{"Im(lambda)", {}};
    for (std::size_t b = 0; b < nb; ++b) {
      Series sr{fmt::format("branch {}", b + 1), res->values, {}}, si = sr;
      for (const auto& l : res->branches) sr.y.push_back(l[b].real()), si.y.push_back(l[b].imag());
      re.series.push_back(sr);
      im.series.push_back(si);
    }
    std::vector<double> marks;
    for (const auto& cv : res->critical) marks.push_back(cv.value);
    if (!write_panels_plot(plot_path, {re, im}, marks,
                           fmt::format("{}: eigenvalues vs {}", m.name, sweep->name), sweep->name)) {
      std::cerr << plot_path << ": error: cannot write the plot\n";
      return kBadInput;
    }
    fmt::print("  wrote     {}\n", plot_path);
  }
  return kOk;
}

}  // namespace maggi::run
