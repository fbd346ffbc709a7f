// Linearization about a steady motion (issue 12): the operating point completed (holonomic
// coordinates by Newton, free values by the steady-motion solver), checked to be steady, and the
// minimal linear system x_r' = A x_r + B u on the constraint manifold (tangent-space basis of the
// constraint rows, cyclic coordinates dropped), its modes, and sweeps of a parameter with the
// eigenvalue branches followed continuously and the stability boundaries located.
//
// x = the compiled model's state (formulation_kind: maggi [q, w], hadamard [q, independent q'],
// null_space [q, q']); everything is in the model's own names.
#pragma once
#include <Eigen/Dense>
#include <complex>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "diag/diagnostics.hpp"
#include "run/compiled_model.hpp"
#include "run/scene.hpp"

namespace maggi::run {

// A point of the model's state space with its parameters and (constant) inputs.
struct OperatingPoint {
  double t = 0;
  std::vector<double> x, p, u;  // n_state, n_parameters, n_inputs
};

// What was done to reach and to reduce the point.
struct LinearSystem {
  OperatingPoint point;                  // completed and steady
  std::vector<int> states;               // reduced state -> index into the model's state
  std::vector<std::string> state_names;  // the model's names of the reduced state
  std::vector<std::string> input_names;
  Eigen::MatrixXd A, B;                 // (n_r x n_r), (n_r x n_inputs)
  Eigen::MatrixXd basis;                // (n_state x n_r): dx = basis dx_r (tangent space of the rows)
  std::vector<std::string> cyclic;      // coordinates dropped: their columns of A vanish
  bool cyclic_detected = true;          // false: the scene listed them (cyclic:)
  std::vector<std::string> eliminated;  // dependent states the constraint rows fix (tangent space)
  std::vector<std::string> solved;      // coordinates solved by Newton on the holonomic rows
  int newton_iterations = 0;
  int steady_iterations = 0;                           // Gauss-Newton iterations of the steady-motion solver
  std::vector<std::string> free;                       // values the steady-motion solver completed
  double steady_residual = 0;                          // max |d/dt| over the reduced states (and conditions)
  double steady_tolerance = 0;                         // what it was checked against (tolerance * scale)
  std::string jacobian_source, input_jacobian_source;  // how A and B were formed
  double invariance_defect = 0;  // |rows of J V off the tangent space| / |J V| (0 at an equilibrium)
};

// One eigenvalue (of a conjugate pair, the one with Im > 0) and what kind of motion it is.
struct Mode {
  std::complex<double> lambda;
  bool pair = false;                          // lambda and its conjugate
  std::string kind;                           // "zero", "stable real", "unstable real", "damped oscillation",
                                              // "undamped oscillation", "growing oscillation"
  double time_constant = 0;                   // real: 1/|Re|
  double omega_n = 0, omega_d = 0, zeta = 0;  // complex: |lambda|, |Im|, -Re/|lambda|
  Eigen::VectorXcd vector;                    // in the reduced state, scaled so its largest entry is 1
  std::vector<std::pair<std::string, double>> dominant;  // reduced states with |v_i| >= 0.1
};

std::vector<Mode> modes_of(const LinearSystem& sys);

// M q'' + C q' + K q = F u in the reduced coordinates q_r, when the reduced speeds and the rates
// of the reduced coordinates correspond one to one (holonomic systems; not rolling bodies, whose
// reduced state has more speeds than coordinates). M is the Hessian of T in q_r' (the header's
// kinetic_energy), or the identity when the header has none.
struct SecondOrderForm {
  std::vector<std::string> coordinates;
  Eigen::MatrixXd M, C, K, F;
  bool mass_from_kinetic_energy = false;
};
std::optional<SecondOrderForm> second_order_form(const LinearSystem& sys, const CompiledModel& m,
                                                 std::string* why_not);

// The eigenvalues of A, every one (a conjugate pair as two), in the order `linearize --sweep`
// starts its branches at the first point: real part descending, then imaginary part descending.
std::vector<std::complex<double>> sorted_eigenvalues(const Eigen::MatrixXd& A);

// Linear stability from the eigenvalues, with the threshold the sweep's boundaries use: a real part
// above tol = 1e-6 max(1, max |lambda|) is unstable; stable when every real part is below -tol;
// else marginal (a zero or undamped mode: a conserved quantity, a family of steady motions, an
// oscillation of a conservative system).
enum class Stability { stable, marginal, unstable };
double stability_tolerance(const std::vector<std::complex<double>>& lambda);
Stability stability_of(const std::vector<std::complex<double>>& lambda);
const char* name_of(Stability s);

struct SweepSpec {
  std::string name;  // a parameter, an input or a state of the operating point
  double a = 0, b = 0;
  int n = 0;
};
std::optional<SweepSpec> parse_sweep(const std::string& text, std::string* error);  // NAME=a:b:n

struct CriticalValue {
  double value = 0;  // of the swept quantity, located to 1e-12 relative
  int branch = 0;    // 0-based branch index (a conjugate pair: the first of the two)
  bool pair = false;
  std::string how;                // "Re(lambda) = 0 (oscillatory)" or "real eigenvalue through 0 (det)"
  bool becomes_unstable = false;  // along increasing values
  std::complex<double> lambda;    // the branch's eigenvalue there
};

struct SweepResult {
  std::vector<double> values;                               // n points a..b
  std::vector<std::vector<std::complex<double>>> branches;  // [point][branch], sorted continuously
  std::vector<CriticalValue> critical;
  double seconds = 0;  // the whole sweep (linearization, eigenvalues, sorting, root finding)
};

// Holds the compiled model, the resolved operating_point: request and the reduction's structure.
class Linearizer {
 public:
  // The scene's operating_point: (names checked against the model); nullopt with located errors.
  static std::optional<Linearizer> make(const Scene& scene, const Problem& pb, Diagnostics& diags);

  // Complete, check and linearize the scene's point. Errors (Newton, not steady, non-finite
  // Jacobian) are located at the scene's operating_point: keys.
  std::optional<LinearSystem> linearize(Diagnostics& diags);

  // The same request (solve:, free:, cyclic:, conditions:, tolerance:) at another point: P's state
  // (the guess), parameters and inputs; the structure (dependent states, cyclic coordinates) is
  // chosen at P as linearize() chooses it at the scene's point, and the scene's point stays. One
  // run of `maggi-gen sweep --linearize`: linearize() is linearize_at(the scene's point).
  std::optional<LinearSystem> linearize_at(OperatingPoint P, Diagnostics& diags);

  // Whether linearizers of one scene may run on threads of their own: not with conditions:, which
  // are GiNaC expressions (GiNaC's reference counts are not atomic).
  bool thread_safe() const;

  // The same at every value of the swept quantity (speed sweeps scale all speeds of the point
  // together; free values are re-solved from the previous point).
  std::optional<SweepResult> sweep(const SweepSpec& spec, Diagnostics& diags);

  const CompiledModel& model() const { return *m_; }

  struct Impl;
  ~Linearizer();
  Linearizer(Linearizer&&) noexcept;
  Linearizer& operator=(Linearizer&&) noexcept;

 private:
  explicit Linearizer(std::unique_ptr<Impl> impl);
  std::shared_ptr<const CompiledModel> m_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace maggi::run
