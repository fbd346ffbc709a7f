// Reduction modulo a quaternion's unit norm e.e = 1, after every differentiation (remark 3):
// README "Quaternion orientation", src/derive/unit_norm.cpp.
#pragma once
#include <ginac/ginac.h>

#include <array>
#include <vector>

namespace maggi {
struct MaggiSystem;
}

namespace maggi::detail {

// A quaternion body's four coordinates, e0 (the scalar part) first, whose norm row e.e - 1 = 0 is a
// holonomic row of the system.
using UnitQuaternion = std::array<GiNaC::symbol, 4>;

// p's remainder modulo e.e - 1 with e[lead] leading: every e[lead]^k, k >= 2, written as
// e[lead]^(k mod 2) (1 - sum of the other squares)^(k div 2), expanded. Equal to p where e.e = 1.
GiNaC::ex remainder_modulo_norm(const GiNaC::ex& p, const UnitQuaternion& e, int lead);

// The fewest operations (tree_ops) of p and its remainders over each leading component, for each
// quaternion in turn.
GiNaC::ex shortest_on_unit_norm(const GiNaC::ex& p, const std::vector<UnitQuaternion>& quats);

// The named steps (those the kinematics q' = A w use excepted) and Mbar, f, lambda rewritten as
// their shortest form on e.e = 1, each step's reduced polynomial substituted into its users first
// (up to a size). Called by derive after the Maggi projection, before simplify_steps. The emitted
// rhs equals the unreduced one on the constraint manifold, differs off it.
void reduce_unit_norm(MaggiSystem& S, const std::vector<UnitQuaternion>& quats);

}  // namespace maggi::detail
