#pragma once
#include <optional>

#include "derive/detail/assemble.hpp"
#include "derive/detail/block_solve.hpp"
#include "derive/detail/steps.hpp"

namespace maggi::detail {

// The completed matrix a of Eq. (19), constraint rows first; in the Hadamard form the rows of
// Eq. (40). Reports non-linear rows, rank-deficient constraints and singular completions.
struct QuasiVelocityMatrix {
  GiNaC::matrix a;             // n x n; m x n (the constraint rows alone) when the model has no completion
  std::vector<GiNaC::ex> a_t;
  GiNaC::matrix rows;          // m x n: the constraint rows as the model gives them (before any Hadamard solve)
  std::vector<GiNaC::ex> offsets;
  std::vector<GiNaC::symbol> w;
  std::vector<std::string> speed_names;
  bool hadamard = false;
  std::vector<int> dependent;
  std::vector<SingularSet> singular;
  std::vector<KnownBlock> known_blocks;  // the quaternion bodies' blocks of a (Completion::quasi_velocities)
};

// `constraints` are the assembled rows (detail::assemble), in order.
std::optional<QuasiVelocityMatrix> quasi_velocity_matrix(const ModelSpec& spec,
                                                         const std::vector<VelocityConstraint>& constraints,
                                                         const Symbols& s, const std::vector<GiNaC::ex>& point_syms,
                                                         Diagnostics& d);

}  // namespace maggi::detail
