// maggi-gen: options -> driver; diagnostics -> stderr; outcome -> exit code. No logic here.
#include <CLI/CLI.hpp>

#include <iostream>

#include "driver/pipeline.hpp"
#include "emit/emit.hpp"
#ifdef MAGGI_HAVE_RUN  // set by CMake when the runtime (src/run) is built
#include "run/commands.hpp"
#endif

int main(int argc, char** argv) {
  maggi::ensure_reproducible_term_order(argc, argv);
#ifdef MAGGI_HAVE_RUN
  if (argc > 1 && std::string(argv[1]) == "simulate") return maggi::run::simulate_main(argc - 1, argv + 1);
  if (argc > 1 && std::string(argv[1]) == "work-precision") return maggi::run::work_precision_main(argc - 1, argv + 1);
  if (argc > 1 && std::string(argv[1]) == "linearize") return maggi::run::linearize_main(argc - 1, argv + 1);
  if (argc > 1 && std::string(argv[1]) == "sweep") return maggi::run::sweep_main(argc - 1, argv + 1);
#endif
  CLI::App app{
      "maggi-gen: Maggi's equations of motion and constraint reactions from a model file.\n"
      "Derives E_i(T), the completed constraint matrix a and its inverse, Maggi's reaction-free\n"
      "equations (35b) and the reactions (50), and emits a self-contained C++ header.\n"
      "Subcommands (when built with the runtime): simulate SCENE.yaml, work-precision SCENE.yaml,\n"
      "linearize SCENE.yaml, sweep SCENE.yaml.",
      "maggi-gen"};
  app.set_version_flag("--version", std::string("maggi-gen ") + maggi::kVersion);
  app.footer(
      "Exit codes: 0 success; 1 an error in the model or scene (file:line:col: error: ..., with a hint);\n"
      "2 a usage error; 3 the output could not be written. simulate and work-precision: see their --help.");
  maggi::Options opt;
  std::string stop;
  app.add_option("model", opt.model, "model file (YAML; see README 'Model file format')")->required();
  app.add_option("-o,--output", opt.output,
                 "write the C++ header here (atomically: nothing is created or truncated on error)");
  app.add_flag("--latex", opt.latex, "print E_i(T), a, A, the Maggi and reaction equations as LaTeX");
  app.add_flag("--latex-doc", opt.latex_doc, "print a standalone LaTeX document (compiles with pdflatex)");
  app.add_option("--stop-after", stop, "stop after a stage and print what it produced")
      ->check(CLI::IsMember({"parse", "derive", "optimize", "emit"}));
  app.add_option("--stats", opt.stats, "write timings, operation counts and peak memory as JSON here");
  app.add_flag("-q,--quiet", opt.quiet, "no summary on stdout");
  app.add_flag("--no-simplify", opt.no_simplify,
               "skip the trigonometric and common-factor simplification of the derivation (to measure what it saves)");
  app.add_flag(
      "--no-norm-reduction", opt.no_norm_reduction,
      "keep quaternion bodies' equations unreduced modulo the unit norm e.e = 1 (to measure what it saves)");
  app.add_option("--scene", opt.scene,
                 "specialize to a scene: only its effects, its outputs, its fixed parameters folded in");
  app.add_option("--split-at", opt.split_at,
                 "emit functions with more temporaries than this as part functions of at most min(this, 500) "
                 "temporaries (faster to compile)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option(
         "--jacobian", opt.jacobian,
         "how the header's jacobian is formed: auto (symbolic where it has at most 4x the operations of "
         "rhs, else forward-mode AD: of rhs's code, or of rhs's tape when rhs has over 2000 operations), "
         "symbolic (wherever derived), ad (always AD of rhs's code), tape (always AD of rhs's tape: the "
         "fastest header to compile)")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "symbolic", "ad", "tape"}));
  app.add_option("--formulation", opt.formulation,
                 "maggi: Maggi's equations (35b) in the model's speeds; null_space: state (q, q') on a numeric "
                 "null-space basis of a (no singular set); auto: null_space where the maggi form has a singular set. "
                 "Default: the model's `formulation:` (maggi)")
      ->check(CLI::IsMember({"maggi", "null_space", "auto"}));
  app.add_option("--namespace", opt.namespace_name,
                 "emit into this C++ namespace instead of the model's name (two variants of one model in one program)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : maggi::kUsageError;
  }
  if (stop == "parse") opt.stop_after = maggi::Stage::parse;
  if (stop == "derive") opt.stop_after = maggi::Stage::derive;
  if (stop == "optimize") opt.stop_after = maggi::Stage::optimize;
  if (stop == "emit") opt.stop_after = maggi::Stage::emit;
  maggi::Diagnostics diags;
  int code = maggi::run_pipeline(opt, std::cout, diags);
  std::cerr << maggi::format(diags);
  return code;
}
