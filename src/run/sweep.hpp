// Parameter studies and Monte Carlo (issue 17): a scene's `sweep:` section -> a design (one row of
// values per run) -> every run of it on one model, over threads (and MPI ranks: sweep_command.cpp)
// -> one results table. Everything symbolic (the scene, the model, the values) is done before the
// worker threads start; a worker holds its own copy of the model's kernels and of the problem.
#pragma once
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "diag/diagnostics.hpp"
#include "run/integrate.hpp"
#include "run/linearize.hpp"
#include "run/scene.hpp"

namespace maggi::run {

// One varied quantity: a grid (its values, combined with the other grids as a Cartesian product)
// or a distribution (one draw per sample).
struct SweepAxis {
  enum class Target { parameter, input, initial };
  enum class Kind { grid, normal, uniform };
  Target target = Target::parameter;
  std::string name;
  SourceLoc at;
  Kind kind = Kind::grid;
  std::vector<double> values;  // grid
  double a = 0, b = 0;         // normal: mean, sd; uniform: lower, upper
  bool operating_point = false;  // initial: given under operating_point: (sweep --linearize)
  std::string column() const;    // "m", "X", "initial.w", "operating_point.spin_rate"
};

struct SweepStudy {
  SourceLoc at;
  std::vector<SweepAxis> axes;  // in the file's order (the table's column order)
  long samples = 0;             // draws of the random axes per grid point (0: no random axes)
  std::uint64_t seed = 0;
  bool lhs = false;   // design: lhs (Latin hypercube over the samples of one grid point), else random
  long runs() const;  // product of the grid sizes times max(samples, 1)
};

// The `sweep:` section of a scene file, checked alone (names are checked against the model by
// SweepPlan::make): nullopt with located errors in diags; a scene without one is an error too.
std::optional<SweepStudy> read_sweep(const std::string& scene_path, Diagnostics& diags);

// The values of every run, runs() x axes.size(), row-major. Run r is grid point r / samples,
// sample r % samples (grids vary the last axis fastest). A random value depends on (seed, run id,
// axis) only (a counter-based generator, SplitMix64), LHS strata on (seed, grid point, axis): the
// design is the same whatever the thread or rank count.
std::vector<double> sweep_design(const SweepStudy& spec);

// One run's outcome.
struct SweepRun {
  bool ok = false;
  std::string error;                // the integration's error text when !ok
  std::vector<double> final_state;  // x(t_end) (empty when !ok)
  double max_residual = 0;          // NaN: the header has no residual code
  double energy_drift = 0;          // max |E - E(0)| over the outputs; NaN: no energy code
  long rhs_evals = 0, steps = 0;
  // sweep --linearize: the eigenvalues of the run's reduced A (sorted_eigenvalues) and what they say
  std::vector<std::complex<double>> eigenvalues;
  Stability stability = Stability::marginal;
  double wall_s = 0;
};

// A sweep bound to a session's problem: where each axis goes (parameter, input or state index)
// and, when the scene's speeds are solved from velocities: (or given in the model's own speeds),
// every run's initial state bound up front (bind_scene, which may do symbolic work).
struct SweepPlan {
  SweepStudy spec;
  std::vector<double> design;  // sweep_design(spec)
  Problem base;
  RunSettings settings;
  Outputs outputs;
  std::vector<int> index;                // per axis: parameter, input or state index in the model
  std::vector<double> bound_x0;          // runs x n_state when rebound, else empty
  std::vector<std::string> bind_errors;  // when rebound: per run, empty or why its state did not bind
  std::vector<std::string> state_names;
  bool has_residuals = false, has_energy = false;
  // sweep --linearize (the scene loaded for linearize): each run is a linearization about the
  // run's point, not an integration; the table has eigenvalue_columns (re, im) pairs, the most any
  // run has (set by the caller from the results of every rank before the rows are written)
  bool linearize = false;
  std::size_t eigenvalue_columns = 0;

  static std::optional<SweepPlan> make(SweepStudy spec, const Scene& scene, const Problem& base,
                                       const RunSettings& rs, const maggi::Specialization* sp,
                                       const SpeedRows* speed_rows, Diagnostics& diags);
  long runs() const { return spec.runs(); }
  // The run's problem: p, u and x0 of the base with the run's values (pb must be a copy of base,
  // possibly with another model of the same code).
  void apply(long run, Problem& pb) const;
};

struct SweepRunOptions {
  std::string trajectories_dir;  // non-empty: DIR/run_NNNNNN.csv per run (the scene's outputs)
  std::vector<std::string> trajectory_comments;
  // called now and then from the calling thread with the number of runs done
  std::function<void(long done)> progress;
};

// Runs the plan's runs [first, last) on one thread per model (a shared counter hands out run ids;
// each model's kernel workspace serves its thread only, so make them before: one per thread, of
// one code); results in run order. A run that fails is recorded and the others go on.
std::vector<SweepRun> run_sweep(const SweepPlan& plan, long first, long last,
                                const std::vector<std::shared_ptr<const CompiledModel>>& models,
                                const SweepRunOptions& options);

// sweep --linearize: the plan's runs [first, last), each linearized as `maggi-gen linearize` does
// (Linearizer::linearize_at the run's state, parameters and inputs), one linearizer per thread,
// linearizers[k] made before on models[k] (one model per thread of one code, like run_sweep's); a
// point that is not steady (or whose Newton fails, ...) is recorded with the linearizer's message
// and the others go on.
std::vector<SweepRun> run_linearize_sweep(const SweepPlan& plan, long first, long last,
                                          const std::vector<std::shared_ptr<const CompiledModel>>& models,
                                          std::vector<Linearizer>& linearizers,
                                          const SweepRunOptions& options);

// The table: a header row, then one row per run: run, the varied values, status (ok, or the error
// in quotes), final.STATE..., max_residual, energy_drift, rhs_evals, steps, wall_s (last, the only
// column that differs between reruns); with --linearize: run, the varied values, status,
// stability, max_re, n_eigenvalues, re_1, im_1, ..., re_K, im_K (K = eigenvalue_columns; a run
// with fewer leaves the rest empty), wall_s. Numbers as the shortest text that reads back to the
// same double.
std::string sweep_header_row(const SweepPlan& plan);
std::string sweep_row(const SweepPlan& plan, long run, const SweepRun& r);

}  // namespace maggi::run
