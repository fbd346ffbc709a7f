// Solving with the completed constraint matrix a without forming A = a^{-1} blindly: a is permuted
// to block lower-triangular form (maximum matching + strongly connected components, i.e. the
// Dulmage-Mendelsohn fine decomposition), each small diagonal block is inverted in closed form
// with its determinant trig-normalized, and the solve becomes forward (a z = r) or backward
// (a^T y = v) substitution through named intermediates. The n-trailer's a is block triangular with
// blocks of size 2 and 1, so this is linear in N and divides by nothing but the constants L_k.
#pragma once
#include <ginac/ginac.h>

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "derive/derive.hpp"

namespace maggi::detail {

struct BlockPlan {
  std::vector<std::vector<int>> rows, cols;  // per diagonal block, in forward-solve order
  std::vector<GiNaC::matrix> inverse;        // closed-form inverse of a[rows, cols]
  std::vector<GiNaC::ex> det;                // its trig-normalized determinant
};

enum class PlanFailure { none, structurally_singular, singular_block, block_too_large };

struct PlanResult {
  std::optional<BlockPlan> plan;
  PlanFailure failure = PlanFailure::none;
  std::vector<int> bad_rows;  // rows involved in the failure
};

inline constexpr int kMaxClosedFormBlock = 4;

// `define(name, rhs)` turns rhs into a named intermediate (or returns it when trivial).
using Define = std::function<GiNaC::ex(const std::string& name, const GiNaC::ex& rhs)>;

PlanResult plan_blocks(const GiNaC::matrix& a, const Define& define);

// z = a^{-1} r (n values)
std::vector<GiNaC::ex> solve(const GiNaC::matrix& a, const BlockPlan& plan, const std::vector<GiNaC::ex>& r,
                             const std::string& prefix, const Define& define);
// y = a^{-T} v (n values, indexed like the rows of a)
std::vector<GiNaC::ex> solve_transposed(const GiNaC::matrix& a, const BlockPlan& plan,
                                        const std::vector<GiNaC::ex>& v, const std::string& prefix,
                                        const Define& define);

std::string describe(const BlockPlan& plan, const GiNaC::lst& config_syms);

}  // namespace maggi::detail
