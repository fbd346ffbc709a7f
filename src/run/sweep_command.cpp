// maggi-gen sweep SCENE.yaml [-o results.csv] [--threads N] [--trajectories DIR] [--progress]
// (issue 17): one model, every run of the scene's sweep: over threads and, under mpirun, ranks.
#include <fmt/format.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <thread>

#include "driver/pipeline.hpp"
#include "emit/emit.hpp"
#include "run/commands.hpp"
#include "run/detail/mpi.hpp"
#include "run/evaluator.hpp"
#include "run/session.hpp"
#include "run/sweep.hpp"

namespace maggi::run {

namespace {

std::string duration_text(double s) {
  if (!std::isfinite(s)) return "?";
  const long t = long(std::lround(s));
  return t >= 3600 ? fmt::format("{}:{:02d}:{:02d}", t / 3600, t / 60 % 60, t % 60)
                   : fmt::format("{}:{:02d}", t / 60, t % 60);
}

int sweep_body(int argc, char** argv, const mpi::World& world) {
  CLI::App app{
      "Run a scene's sweep: (grids, random samples, Latin hypercubes over parameters, constant inputs and "
      "initial values) on one compiled model, over threads and MPI ranks; one results table",
      argc > 0 ? argv[0] : "sweep"};
  SessionRequest req;
  std::string csv_path, traj_dir;
  int threads = 0;
  bool progress_flag = false, quiet = false, linearize = false;
  app.set_version_flag("--version", std::string("maggi-gen ") + maggi::kVersion);
  app.footer(
      std::string(kExitCodesHelp) +
      "\nsweep: a failed run is a row of the table (status: error: ...), not an exit code; 4 only when "
      "every run failed.");
  app.add_option("scene", req.scene_path, "scene file (YAML) with a sweep: section")->required();
  app.add_option("-o,--output", csv_path, "write the results table here (default: stdout)");
  app.add_option("--threads", threads,
                 "worker threads per process (default: the hardware's, shared among "
                 "the ranks of one node)")
      ->check(CLI::Range(1, 1024));
  app.add_option("--trajectories", traj_dir,
                 "write each run's outputs (the scene's outputs:) as DIR/run_NNNNNN.csv");
  app.add_flag("--progress", progress_flag,
               "show the progress line on stderr even when it is not a terminal");
  app.add_flag(
      "--linearize", linearize,
      "linearize each run about its point as `maggi-gen linearize` does (the scene's operating_point:, "
      "swept under sweep: operating_point:) and tabulate the eigenvalues instead of integrating");
  app.add_option("--backend", req.backend, "auto, compiled or interpreted (as simulate)");
  app.add_flag("-q,--quiet", quiet, "no summary");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kOk : kUsage;
  }
  const bool root = world.rank == 0;
  if (linearize) {
    if (!traj_dir.empty()) {
      if (root)
        std::cerr << "error: --trajectories writes integrated runs; --linearize integrates none\n"
                  << "  hint: drop one of them\n";
      return kUsage;
    }
    req.purpose = ScenePurpose::linearize;  // the operating_point: is the state, the header has residuals
  }

  // Rank 0 opens the session first (derivation, compile cache); the others then open it with rank
  // 0's backend, so every rank runs the same kernels (an `auto` rank must not find an object that
  // rank 0's background compile left after rank 0 chose the tape evaluator).
  int code = kOk;
  std::optional<Session> session;
  if (root) session = open_session(req, &code);
  const std::string backend = mpi::broadcast(session ? session->backend : std::string(), world);
  if (backend.empty()) return code == kOk ? kBadInput : code;
  if (!root) {
    req.backend = backend;
    std::cerr.setstate(std::ios::failbit);  // rank 0 has said it all
    session = open_session(req, &code);
    std::cerr.clear();
  }
  if (mpi::max_over_ranks(session ? 0 : 1, world) != 0) {
    if (!session && !root)
      std::cerr << "rank " << world.rank << ": error: the scene did not open (exit " << code << ")\n";
    return session ? kBadInput : code;
  }
  Scene& sc = session->scene;
  const Problem& pb = session->problem;
  const RunSettings rs = RunSettings::from(sc);
  if (!linearize && rs.method == Method::rk4 && !(rs.step > 0)) {
    if (root)
      std::cerr << sc.path << ": error: rk4 is a fixed-step method and needs a step size\n"
                << "  hint: add step: under integrator:\n";
    return kUsage;
  }

  Diagnostics diags;
  auto spec = read_sweep(sc.path, diags);
  std::optional<SweepPlan> plan;
  if (spec)
    plan = SweepPlan::make(std::move(*spec), sc, pb, rs,
                           session->specialization ? &*session->specialization : nullptr,
                           session->speed_rows ? &*session->speed_rows : nullptr, diags);
  if (root) std::cerr << format(diags);
  if (!plan) return kBadInput;

  // One model per thread, all made here (an evaluator's registers serve one thread; nothing
  // symbolic runs in the workers): the compiled object's kernels with the tape's for what it lacks.
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  if (threads == 0) threads = int(std::max(1u, hw / unsigned(mpi::local_size())));
  std::vector<std::shared_ptr<const CompiledModel>> models{pb.model};
  std::string error;
  for (int k = 1; k < threads; ++k) {
    std::shared_ptr<const CompiledModel> m;
    if (session->backend == "interpreted")
      m = interpreted_model(*session->tape, &error);
    else if (session->tape)
      m = completed_model(session->object, *session->tape, &error);
    else
      m = session->object;  // --header: every kernel compiled, no evaluator state
    if (!m) {
      std::cerr << "error: " << error << "\n";
      return kCompileFailed;
    }
    models.push_back(std::move(m));
  }

  // --linearize: one linearizer per model (made here: the operating_point: request is resolved
  // symbolically); conditions: are GiNaC expressions, evaluated on one thread only
  std::vector<Linearizer> linearizers;
  if (linearize) {
    for (std::size_t k = 0; k < models.size(); ++k) {
      Problem pk = plan->base;
      pk.model = models[k];
      auto lin = Linearizer::make(sc, pk, diags);
      if (!lin) {
        if (root) std::cerr << format(diags);
        return kBadInput;
      }
      linearizers.push_back(std::move(*lin));
      if (!linearizers.front().thread_safe()) break;
    }
    if (linearizers.size() < models.size()) {
      if (root)
        std::cerr << sc.path << ": note: the operating point's conditions: are symbolic expressions "
                  << "(GiNaC, not thread-safe): the runs use 1 thread per process\n";
      threads = 1;
      models.resize(1);
    }
  }

  const long runs = plan->runs();
  // static blocks by run id: rank r runs [N r / K, N (r + 1) / K), so rank order is run order
  const long first = runs * world.rank / world.size, last = runs * (world.rank + 1) / world.size;
  const std::string formulation =
      session->formulation_choice.empty() ? pb.model->formulation_kind : session->formulation_choice;
  const std::vector<std::string> comments{
      fmt::format("maggi-gen {} sweep {}{}: model {}", maggi::kVersion, linearize ? "--linearize " : "",
                  sc.path, pb.model->name),
      "formulation " + formulation,
      linearize ? "linearization about each run's operating point" : "method " + describe(rs),
      "backend " + session->backend};
  SweepRunOptions options;
  if (!traj_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(traj_dir, ec);
    if (ec) {
      std::cerr << traj_dir << ": error: cannot create the directory: " << ec.message() << "\n";
      return kBadInput;
    }
    options.trajectories_dir = traj_dir;
    options.trajectory_comments = comments;
  }
  const auto start = std::chrono::steady_clock::now();
  const bool show = root && (progress_flag || isatty(STDERR_FILENO));
  if (show) {
    const long mine = last - first;
    options.progress = [&, mine](long done) {
      const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const double rate = el > 0 ? double(done) / el : 0;
      std::fprintf(stderr, "\rsweep %ld/%ld runs%s, %.1f runs/s, %s left   ", done, mine,
                   world.size > 1 ? fmt::format(" (rank 0 of {})", world.size).c_str() : "",
                   rate * world.size, duration_text(rate > 0 ? double(mine - done) / rate : NAN).c_str());
      std::fflush(stderr);
    };
  }
  const auto results = linearize ? run_linearize_sweep(*plan, first, last, models, linearizers, options)
                                 : run_sweep(*plan, first, last, models, options);
  if (show) std::fprintf(stderr, "\n");
  if (linearize) {  // the table's eigenvalue columns: the most any run of any rank has
    int most = 0;
    for (const auto& r : results) most = std::max(most, int(r.eigenvalues.size()));
    plan->eigenvalue_columns = std::size_t(mpi::max_over_ranks(most, world));
  }

  std::string mine;
  long failed = 0, rhs = 0;
  for (long r = first; r < last; ++r) {
    const SweepRun& res = results[std::size_t(r - first)];
    mine += sweep_row(*plan, r, res);
    failed += res.ok ? 0 : 1;
    rhs += res.rhs_evals;
  }
  const auto parts = mpi::gather(mine, world);
  failed = mpi::sum_over_ranks(failed, world);
  rhs = mpi::sum_over_ranks(rhs, world);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!root) return failed == runs ? kIntegrationFailed : kOk;

  std::string table;
  for (const auto& c : comments) table += "# " + c + "\n";
  std::string design;
  for (const auto& a : plan->spec.axes)
    if (a.kind == SweepAxis::Kind::grid)
      design += fmt::format("{}{} x {}", design.empty() ? "" : ", ", a.column(), a.values.size());
  if (plan->spec.samples > 0)
    design += fmt::format("{}{} samples ({}, seed {})", design.empty() ? "" : "; ", plan->spec.samples,
                          plan->spec.lhs ? "Latin hypercube" : "random", plan->spec.seed);
  if (linearize)
    table += fmt::format(
        "# {} runs ({}), each linearized about its point as maggi-gen linearize does; re_k, im_k: the "
        "eigenvalues of the reduced A, real part descending, then imaginary part descending (a conjugate "
        "pair as two); max_re = re_1; stability: unstable if max_re > 1e-6 max(1, |lambda|), stable if "
        "below -that, else marginal; status error: the point's linearization failed (e.g. not a steady "
        "motion); wall_s: this run's time (the one column that differs between reruns)\n",
        runs, design);
  else
    table += fmt::format(
        "# {} runs ({}); final.*: the state at t_end; max_residual: the largest constraint residual over "
        "the outputs; energy_drift: max |E - E(0)|, E = T + V; wall_s: this run's time (the one column "
        "that differs between reruns)\n",
        runs, design);
  table += sweep_header_row(*plan);
  for (const auto& p : parts) table += p;
  if (csv_path.empty()) {
    std::cout << table;
  } else {
    std::string werr;
    if (!maggi::write_atomically(csv_path, table, werr)) {
      std::cerr << "error: " << werr << "\n  hint: check that the output folder exists and is writable\n";
      return kBadInput;
    }
  }
  if (failed > 0)
    std::cerr << sc.path << ": warning: " << failed << " of " << runs
              << " runs failed; their rows say why (status), the others completed\n";
  if (!quiet) {
    auto& out = csv_path.empty() ? std::cerr : std::cout;
    out << fmt::format("sweep {} (model {}, {} states)\n", sc.path, pb.model->name, pb.model->n_state)
        << fmt::format("  backend   {}: {}\n", session->backend, session->backend_reason)
        << fmt::format("  method    {}\n",
                       linearize ? "linearize (the scene's operating_point:)" : describe(rs))
        << fmt::format("  runs      {} ({} ok, {} failed) on {} rank{} x {} thread{}\n", runs, runs - failed,
                       failed, world.size, world.size > 1 ? "s" : "", threads, threads > 1 ? "s" : "")
        << (linearize ? fmt::format("  work      {:.3f} s, {:.1f} runs/s\n", wall, double(runs) / wall)
                      : fmt::format("  work      {} rhs evaluations, {:.3f} s, {:.1f} runs/s\n", rhs, wall,
                                    double(runs) / wall));
    if (!csv_path.empty()) out << fmt::format("  wrote     {} ({} rows)\n", csv_path, runs);
  }
  return failed == runs ? kIntegrationFailed : kOk;
}

}  // namespace

int sweep_main(int argc, char** argv) {
  if (!mpi::built_with_mpi() && mpi::launcher_size() > 1) {
    if (mpi::launcher_rank() == 0)
      std::cerr << "error: maggi-gen was started as " << mpi::launcher_size()
                << " MPI ranks but was built without MPI: every rank would run the whole sweep\n"
                << "  hint: install libopenmpi-dev (scripts/setup.sh) and reconfigure (CMake reports "
                   "'sweep: MPI found'), or run without mpirun (--threads N uses this machine's cores)\n";
    return kUsage;
  }
  const mpi::World world = mpi::init(&argc, &argv);
  const int code = sweep_body(argc, argv, world);
  mpi::finalize(world);
  return code;
}

}  // namespace maggi::run
