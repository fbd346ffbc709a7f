// Stage 3 entry: MaggiSystem -> one kernel per emitted function, each CSE'd over all its outputs.
#pragma once
#include "derive/derive.hpp"
#include "optimize/kernel.hpp"

namespace maggi {

// Output layouts (the emitter relies on them):
//   rhs:        q' (n), Mbar lower triangle row by row (k(k+1)/2), f (k)
//   reactions:  Mbar lower triangle, f, lambda0 (m), lambda_w row-major (m x k)
//   kinematics: q' (n);  kinetic_energy: T;  constraint_residuals: a q' + a_t (m)
//   jacobian:   Mbar lower, f, dq'/dx row-major (n x n_state), then per state j: dMbar_j lower
//               triangle and df/dx_j (k); empty when the system has no symbolic Jacobian
struct KernelSet {
  Kernel rhs, reactions, kinematics, kinetic_energy, constraint_residuals, jacobian;
  OutputSelection outputs;  // which of reactions, kinetic_energy, constraint_residuals were built
};

// Only the kernels `outputs` asks for (a scene's outputs:) besides rhs, kinematics and jacobian;
// the others stay empty and are not emitted.
KernelSet optimize(const MaggiSystem& sys, const OutputSelection& outputs = {});

}  // namespace maggi
