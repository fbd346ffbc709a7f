// Solving with the completed constraint matrix a without forming A = a^{-1} blindly: a is permuted
// to block lower-triangular form (maximum matching + strongly connected components, i.e. the
// Dulmage-Mendelsohn fine decomposition), each small diagonal block is inverted in closed form
// with its determinant trig-normalized, and the solve becomes forward (a z = r) or backward
// (a^T y = v) substitution through named intermediates. The n-trailer's a is block triangular with
// blocks of size 2 and 1, so this is linear in N and divides by nothing but the constants L_k.
// A block of more than kMaxClosedFormBlock rows (a four-bar in the bars' Cartesian coordinates has
// one of 6) is reduced by structured elimination: pivots free of q and t (the +-1 of a joint row in
// x, y) are eliminated one at a time into a Schur complement until it is small enough for the
// closed form; the inverse's entries become named intermediates, evaluated at run time. Only when
// no such pivot is left is one that depends on q taken, and it is reported as a singular set.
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
  // Structured elimination (blocks above kMaxClosedFormBlock rows): how many pivots were
  // eliminated before the closed-form Schur complement (0 for a closed-form block), and the
  // eliminated pivots that depend on q or t (each is divided by: a singular set of its own).
  std::vector<int> eliminated;
  std::vector<std::vector<GiNaC::ex>> config_pivots;
  std::vector<std::string> known;  // per block: KnownBlock::what when its inverse was given, else empty
};

// A diagonal block of a whose inverse the model knows in closed form: a quaternion body's unit-norm
// row and its three angular-velocity rows, 2 [e^T; G(e)] in the columns of e, whose inverse on
// |e| = 1 is [e, G^T] / 2 (parse/quaternion.hpp). It is taken as it is, dividing by nothing, where
// the adjugate would divide by det = 16 |e|^8 and expand 3 x 3 minors of a dense block.
struct KnownBlock {
  std::vector<int> rows, cols;  // rows and columns of a
  GiNaC::matrix inverse;        // inverse(i, j): column cols[i] from row rows[j]
  GiNaC::ex det;                // its determinant where the inverse holds (16 on |e| = 1)
  std::string what;             // for the strategy, e.g. "quaternion of ball"
};

enum class PlanFailure { none, structurally_singular, singular_block };

struct PlanResult {
  std::optional<BlockPlan> plan;
  PlanFailure failure = PlanFailure::none;
  std::vector<int> bad_rows;  // rows involved in the failure
};

// Larger diagonal blocks are reduced by structured elimination (block_solve.cpp).
inline constexpr int kMaxClosedFormBlock = 4;

// `define(name, rhs)` turns rhs into a named intermediate (or returns it when trivial).
using Define = std::function<GiNaC::ex(const std::string& name, const GiNaC::ex& rhs)>;

// config_syms: q and t, to tell pivots that depend on the configuration from parameters.
// known: blocks whose inverse is given; used when a diagonal block has exactly their rows and columns.
PlanResult plan_blocks(const GiNaC::matrix& a, const Define& define, const GiNaC::lst& config_syms,
                       const std::vector<KnownBlock>& known = {});

// z = a^{-1} r (n values)
std::vector<GiNaC::ex> solve(const GiNaC::matrix& a, const BlockPlan& plan, const std::vector<GiNaC::ex>& r,
                             const std::string& prefix, const Define& define);
// y = a^{-T} v (n values, indexed like the rows of a)
std::vector<GiNaC::ex> solve_transposed(const GiNaC::matrix& a, const BlockPlan& plan,
                                        const std::vector<GiNaC::ex>& v, const std::string& prefix,
                                        const Define& define);

std::string describe(const BlockPlan& plan, const GiNaC::lst& config_syms);

}  // namespace maggi::detail
