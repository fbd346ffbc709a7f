// Stage 2: ModelSpec -> MaggiSystem. Forms E_i(T) (Eq. 11), the completed constraint matrix a and
// its inverse A (Eqs. 19-21), Maggi's reaction-free equations (35b) as Mbar(q,t) wdot = f(q,w,t) and
// the reactions lambda_k = I_k - Theta_k (Eq. 50). Constraints are enforced only after all
// differentiations (the paper's remark 3): E_i is formed with q, q', q'' independent, and the
// kinematics q' = A w + A_{n+1} (Eq. 20) enter only through the named intermediate quantities of `steps`.
#pragma once
#include <ginac/ginac.h>

#include <optional>
#include <string>
#include <vector>

#include "diag/diagnostics.hpp"
#include "parse/model_spec.hpp"

namespace maggi {

// One named intermediate quantity: `lhs = rhs`, rhs in model symbols and earlier lhs.
struct Assignment {
  GiNaC::symbol lhs;
  GiNaC::ex rhs;
};

// Where an emitted expression divides by something that can vanish (a pivot of the solve of a).
struct SingularSet {
  std::string what;     // e.g. "pivot of the dependent velocity y'"
  GiNaC::ex expression;  // vanishes on the singular set: simplest_pivot(full), equal to it
  GiNaC::ex full;        // as the solve of a formed it (empty until derive has simplified it)
  // Where, stated once and at most kMaxWhere characters: each factor that can vanish, solved in
  // the coordinate when that simple ("phi = pi/2 + k pi"), else "FACTOR = 0".
  std::string where() const;
  static constexpr size_t kMaxWhere = 160;
};

struct MaggiSystem {
  std::string name;
  Formulation formulation = Formulation::maggi;
  // coordinates, constraints, speeds in the state: the k = n - m independent ones (maggi) or all
  // n q' (null_space)
  int n = 0, m = 0, k = 0;
  GiNaC::symbol t;
  std::vector<GiNaC::symbol> q, qd, qdd;  // (n)
  std::vector<GiNaC::symbol> w;           // (k) independent speeds: quasi-velocities or q' of the Hadamard form
  std::vector<GiNaC::symbol> wd;          // (k) their time derivatives
  std::vector<std::string> speed_names;   // (k)
  bool hadamard = false;                  // Completion::dependent (Eqs. 36-43)
  std::vector<int> dependent;             // Hadamard: dependent coordinate indices

  GiNaC::ex T;
  std::vector<GiNaC::ex> E;   // (n) E_i(T) in q, q', q'', t (Eq. 11)
  std::vector<GiNaC::ex> Q;   // (n) impressed generalized forces (Eq. 12)
  GiNaC::ex V;                // potential energy V(q,t) already in Q; the energy is T + V
  GiNaC::matrix rows;              // (m x n) the constraint rows a^k_i as the model gives them (Eq. 4)
  std::vector<GiNaC::ex> offsets;  // (m) their a^k_{n+1}
  std::vector<std::string> constraint_names;  // (m) the rows' names in the model ("" where unnamed)
  std::vector<int> holonomic_rows;            // which rows come from f(q,t) = 0 (in row order)
  std::vector<GiNaC::ex> position_residual;   // f_k(q,t) of those rows: drift at position level
  GiNaC::matrix a;            // (n x n) rows 1..m the constraints, m+1..n the completion (Eq. 19)
  std::vector<GiNaC::ex> a_t; // (n) a^k_{n+1}
  GiNaC::matrix A;            // (n x n) a^{-1} in closed form (Eq. 21); empty when not formed
  bool A_closed_form = false;

  // The kernel ingredients: steps define q' (Eq. 20) and the quantities below in order.
  std::vector<Assignment> steps;
  GiNaC::exmap qd_alias;             // q' symbols bound to a speed or a number instead of a step
  GiNaC::matrix Mbar;                // (k x k)  Sum_ij A^i_a M_ij A^j_b
  std::vector<GiNaC::ex> f;          // (k)      Maggi (35b): Mbar wdot = f
  std::vector<GiNaC::ex> lambda0;    // (m)      Eq. (50) at wdot = 0
  GiNaC::matrix lambda_w;            // (m x k)  lambda = lambda0 + lambda_w wdot
  std::vector<GiNaC::ex> residual;   // (m)      a^k q' + a^k_{n+1}, in q' symbols
  std::string strategy;              // how a is solved; stated in the emitted header
  std::string formulation_choice;    // why this formulation (set by the driver: asked for, or auto's reason)
  std::vector<SingularSet> singular;

  // Formulation::null_space, state x = [q, q'] (the speeds w are the q' symbols): M q'' + h = a^T lambda
  // (Eqs. 11, 16) with a q'' = gamma, solved in the emitted code on a numeric null-space basis of a.
  GiNaC::matrix M;             // (n x n) d^2 T / dq'_i dq'_j, the q'' coefficients of E_i (Eq. 11)
  std::vector<GiNaC::ex> h;    // (n) E_i - Q_i at q'' = 0
  std::vector<GiNaC::ex> gamma;  // (m) -d/dt(a^k q' + a^k_{n+1}) at q'' = 0: rows differentiated, then enforced (remark 3)

  // d(xdot)/dx by forward differentiation through the steps (a linear pass per state direction),
  // formed when the model is small enough for it to pay: xdot = [q', Mbar^{-1} f], so
  // d(wdot)/dx_j = Mbar^{-1} (df/dx_j - dMbar/dx_j wdot).
  bool jacobian_symbolic = false;
  GiNaC::matrix dqd;                 // (n x n_state)
  std::vector<GiNaC::matrix> dMbar;  // n_state of (k x k)
  GiNaC::matrix df;                  // (k x n_state)

  // Closed forms for display and tests: everything in q, w, wdot, t (steps substituted), with
  // sin^2 + cos^2 = 1 applied. Empty when the model is too large for closed forms to be useful.
  std::vector<GiNaC::ex> qd_closed;        // (n) Eq. (20)
  std::vector<GiNaC::ex> maggi_closed;     // (k) I_k - Theta_k = 0, k = m+1..n (Eq. 35b)
  std::vector<GiNaC::ex> reaction_closed;  // (m) lambda_k = I_k - Theta_k (Eq. 50)
  std::vector<GiNaC::ex> I_closed;         // (n) I_k = Sum_i A^i_k E_i (Eq. 33), in q, q'', ... (before kinematics)
};

struct DeriveOptions {
  // Trigonometric identities and common factors on the named steps where they lower the operation
  // count (simplify_steps); off only to measure what it saves.
  bool simplify = true;
  // Maggi's equations and the reactions of a model with quaternion bodies reduced modulo each unit
  // norm e.e = 1 where that lowers the operation count (remark 3; detail/unit_norm.hpp); off only to
  // measure what it saves and to compare the two forms.
  bool reduce_unit_norm = true;
};

std::optional<MaggiSystem> derive(const ModelSpec& spec, Diagnostics& diags, const DeriveOptions& options = {});

// The name of row j's reaction: lambda_NAME for a named row (lambda_front), else lambda_{j+1}.
// The header's reaction_names, the CSV columns and the LaTeX use it.
std::string reaction_name(const MaggiSystem& sys, int j);

// What a person reads, for any n (issue 14): the kinematics (Eq. 20), Maggi's equations (35b) and
// the reactions (50) written with named intermediate quantities. A step is written out where it is
// used when it is short (or short enough and used once); the others become definitions z_j. Every
// expression is the kernels' own (the same steps), simplified by simplify_for_reading.
struct ReadableEquations {
  std::vector<Assignment> defs;       // z_j = ..., dependencies first (lhs named z_1, z_2, ...)
  std::vector<GiNaC::ex> qd;          // (n) q'_i; a q' symbol in the other expressions stands for this
  std::vector<GiNaC::ex> maggi;       // (k) sum_b Mbar_ab wdot_b - f_a, = 0 (Eq. 35b)
  std::vector<GiNaC::ex> reactions;   // (m) lambda_j = lambda0_j + lambda_w_j wdot (Eq. 50)
};
ReadableEquations readable_equations(const MaggiSystem& sys);

// sin^2 + cos^2 = 1 (either way round), 2 sin u cos u = sin 2u and common factors, on numerator and
// denominator, kept only where the result is shorter: for display. keep_sum: a sum stays a sum (the
// identities only), for equations whose terms are read one by one.
GiNaC::ex simplify_for_reading(const GiNaC::ex& e, bool keep_sum = false);

// A singular set's expression in its simplest form: factored, in the trig normal form that factors
// shortest (the snakeboard's four-term pivot is -2 l cos^2 phi). Vanishes exactly where e does.
GiNaC::ex simplest_pivot(const GiNaC::ex& e);

// Substitute the steps back (last to first) so e is in model symbols only.
GiNaC::ex inline_steps(const GiNaC::ex& e, const std::vector<Assignment>& steps);

// Polynomial normal form in sin/cos with cos(u)^2 -> 1 - sin(u)^2 applied: used where the model
// makes a quantity exact (det a = 1 for the sled) and for closed forms.
GiNaC::ex trig_normalize(const GiNaC::ex& e);

// Forward-mode directional derivative: Sum_s d e/d s * tangent[s], structure-preserving
// (shared sub-expressions are differentiated once).
// Operations to evaluate e, shared nodes once: n-ary + and * count n-1, a power, division,
// square root or function call counts 1; multiplying by -1 is free (it becomes a subtraction).
// Comparable to SymPy's count_ops after cse.
int count_ops(const GiNaC::ex& e);

GiNaC::ex directional_derivative(const GiNaC::ex& e, const GiNaC::exmap& tangent);

}  // namespace maggi
