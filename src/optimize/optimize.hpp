// Stage 3 entry: MaggiSystem -> one kernel per emitted function, each CSE'd over all its outputs.
#pragma once
#include "derive/derive.hpp"
#include "optimize/kernel.hpp"

namespace maggi {

// Output layouts (the emitter relies on them):
//   rhs:        q' (n), Mbar lower triangle row by row (k(k+1)/2), f (k)
//   reactions:  Mbar lower triangle, f, lambda0 (m), lambda_w row-major (m x k); it continues rhs
//               (extend_kernel: rhs's temporaries it needs, then its own), Mbar and f being rhs's outputs
//   kinematics: q' (n);  kinetic_energy: T;  constraint_residuals: a q' + a_t (m)
//   jacobian:   Mbar lower, f, dq'/dx row-major (n x n_state), then per state j: dMbar_j lower
//               triangle and df/dx_j (k); empty when the system has no symbolic Jacobian, and
//               built but not emitted when jacobian_symbolic is false (its ops are reported)
// In the null-space formulation rhs and reactions are instead: q' (n; rhs only), M lower triangle
// (n(n+1)/2), h (n), a row-major (m x n), gamma (m).
// Both: potential_energy: V;  position_residuals: f_k(q,t) of the holonomic rows;
//   constraint_matrix: the model's rows a^k_i, row-major (m x n);  pivots: the singular-set
//   expressions of the formulation (SingularSet::expression), in order.
struct KernelSet {
  Kernel rhs, reactions, kinematics, kinetic_energy, constraint_residuals, jacobian;
  Kernel potential_energy, position_residuals, constraint_matrix, pivots;
  // Emit the symbolic jacobian kernel (true) or forward-mode AD of rhs (false); see
  // kSymbolicJacobianMaxRatio.
  bool jacobian_symbolic = false;
  // The AD jacobian on rhs's tape (a table the header interprets on dual numbers) instead of rhs's
  // own code instantiated on them; see kTapeJacobianMinOps. Never with jacobian_symbolic.
  bool jacobian_tape = false;
  OutputSelection outputs;  // which of reactions, kinetic_energy + potential_energy, constraint_residuals +
                            // position_residuals were built
};

// The symbolic Jacobian is kept when its operations are at most this multiple of rhs's: the AD
// Jacobian costs no code but about (1 + 2 n_state) rhs-sized passes of arithmetic per call
// (bench/jacobian_bench measures both), so beyond this the symbolic one is larger to compile and
// not faster enough to pay for it.
inline constexpr double kSymbolicJacobianMaxRatio = 4.0;

// Where the AD jacobian is not the symbolic one, an rhs of more operations than this is
// differentiated on its tape: rhs's code instantiated on dual numbers is then most of the
// header's compile time (n-trailer N = 32: 12 of 21 s at g++ -O2), the tape's table costs
// almost none, and its interpreter runs within a small factor of the compiled dual code
// (bench/jacobian/run.sh measures both).
inline constexpr int kTapeJacobianMinOps = 2000;

// --jacobian: the rules above (automatic), or the symbolic one wherever the derivation formed it,
// or always forward-mode AD of rhs's code (for benchmarks and for users who want the smallest
// header), or always AD on rhs's tape.
enum class JacobianChoice { automatic, symbolic, forward_ad, tape_ad };

// The header's jacobian_kind (and the --stats JSON's): how its jacobian is formed.
inline const char* jacobian_kind(const KernelSet& ks) {
  return ks.jacobian_symbolic ? "symbolic"
         : ks.jacobian_tape   ? "forward-mode AD on the rhs tape"
                              : "forward-mode AD";
}

// Only the kernels `outputs` asks for (a scene's outputs:) besides rhs, kinematics and jacobian;
// the others stay empty and are not emitted.
KernelSet optimize(const MaggiSystem& sys, const OutputSelection& outputs = {},
                   JacobianChoice jacobian = JacobianChoice::automatic);

}  // namespace maggi
