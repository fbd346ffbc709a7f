// Work-precision: each method over a sweep of tolerances (or step sizes) against a reference
// trajectory -- the scene's closed form where it has one, else a long-double run at tolerance
// 1e-17 by default (rkf78, or the scene's work_precision.reference) -- whose own error is
// estimated by a second reference from another method family.
#pragma once
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "run/integrate.hpp"

namespace maggi::run {

struct Reference {
  std::string kind;            // "analytic free_sled" or "long double <method> rtol ..."
  int n_state = 0;
  std::vector<long double> x;  // (times x n_state), row-major, on the problem's grid
  std::vector<double> energy;  // T along the reference
  std::vector<long double> reactions;  // (times x n_constraints); empty without a reactions kernel
  double wall_s = 0;
  RunStats stats;
  // A second reference of another method family (rosenbrock4: the same at 100x the tolerance,
  // the only long-double implicit method) and the two's difference, the estimate of the
  // reference's own error: errors within kFloorFactor of it are not resolved.
  std::string check_kind;
  double error_max = 0, error_final = 0, error_energy = 0;
  double error_reaction = std::numeric_limits<double>::quiet_NaN();  // NaN: no reactions kernel
};
inline constexpr double kFloorFactor = 10;

// Throws IntegrationError if the reference run fails; sets *why and returns an empty kind if the
// scene's analytic solution does not apply. with_check: also run the second reference and fill
// check_kind and error_* (the work-precision command does; a test comparing against the
// reference alone need not pay for it).
Reference make_reference(const Scene& sc, const Problem& pb, std::string* why, bool with_check = false);

struct Accuracy {
  double max_error = 0;    // max over the grid and all states of |x - x_ref|
  double final_error = 0;  // max over the states at t_end
  double residual = 0;     // max |constraint residual| along the run
  double energy_drift = 0; // max |T - T_ref| (for a conservative scene: the drift of T)
  double reaction_error = std::numeric_limits<double>::quiet_NaN();  // max |lambda - lambda_ref|; NaN: no kernel
};
Accuracy compare(const Problem& pb, const Trajectory<double>& tr, const Reference& ref);

struct WorkPrecisionRow {
  std::string line;  // the diagram line: the method's name, or "VARIANT" / "VARIANT METHOD" under --compare
  std::string variant;  // --compare's variant ("" without)
  Method method{};
  double rtol = 0, atol = 0, step = 0;  // step > 0 for fixed-step rows
  Accuracy acc;
  double wall_s = 0;                    // median over repeats
  double wall_min_s = 0, wall_max_s = 0;  // their spread
  RunStats stats;
  std::string status = "ok";            // or why the run failed
  bool max_at_floor = false, final_at_floor = false;  // within kFloorFactor of the reference's error
};

struct SweepOptions {
  std::vector<Method> methods;
  int repeats = 5;
  double max_seconds_per_run = 5;  // stop tightening a method once one run takes longer
  bool verbose = false;            // print each row as it finishes
  // --compare: the variant's name (the rows' line label), its drift control instead of the
  // scene's, and long double runs instead of double (methods without long double are skipped)
  std::string variant;
  bool variant_per_method = false;  // label the lines "VARIANT METHOD" (several methods per variant)
  std::optional<Stabilization> stabilization;
  bool long_double = false;
};

std::vector<WorkPrecisionRow> sweep(const Scene& sc, const Problem& pb, const Reference& ref,
                                    const SweepOptions& opt);

// Wall time of one rhs call with the inputs updated (the integrators' Evaluator::f without its
// checks), the median of 5 batches of calls at x0 of about 5 ms each: rhs_evals times it is the
// part of a run's time the equations themselves take (issue 18 item 6).
double rhs_call_seconds(const Problem& pb, bool long_double = false);

// Fastest wall time (s) of a method whose max error is <= level; < 0 if none reached it.
double time_to_reach(const std::vector<WorkPrecisionRow>& rows, Method m, double level);

// The error measures of a row (issue 18 item 4), by their CSV column names: max_error (over the
// grid), final_error (at t_end), energy_drift (max |E - E_ref|), residual (max |constraint
// residual|), reaction_error (max |lambda - lambda_ref|). NaN where the header lacks the kernel.
inline constexpr const char* kMeasures[] = {"max_error", "final_error", "energy_drift", "residual",
                                            "reaction_error"};
double measure_of(const Accuracy& a, const std::string& name);
bool is_measure(const std::string& name);

// What the spread of the repeats allows one to say about the order of the lines at each error
// level (issue 18 item 3): per level, the lines whose fastest ok setting reaches max error <=
// level (not at the reference floor), fastest median first; for each neighbouring pair either
// "A is faster than B at max error <= E" -- only when A's slowest repeat is faster than B's
// fastest (the min..max ranges do not overlap) -- or "A and B are not ordered" with both ranges.
std::vector<std::string> ordering_statements(const std::vector<WorkPrecisionRow>& rows,
                                             const std::vector<double>& levels);

}  // namespace maggi::run
