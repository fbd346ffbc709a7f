// Simplification that pays (issue 14): the pieces shared by the step pass, the readable equations
// and the singular sets.
#pragma once
#include <ginac/ginac.h>

namespace maggi {
struct MaggiSystem;
}

namespace maggi::detail {

// The named steps and the kernel outputs (Mbar, f, lambda) rewritten by simplify_polynomial_trig
// where that lowers their operations, steps of at most 3 operations substituted into their users
// first. Called by derive before the Jacobian and the kernels are formed.
void simplify_steps(MaggiSystem& S);

// Operations of e counted over the tree (every occurrence, unlike count_ops): what a rewrite of
// one expression costs before CSE; multiplying by -1 is free.
int tree_ops(const GiNaC::ex& e);

// The shortest (by tree_ops) of e, its expansion with sin^2 + cos^2 = 1 applied either way round,
// and (factor_trig) those with common factors collected and 2 sin u cos u = sin 2u; a sum without
// both sin and cos gets its common factors collected; e itself past max_nodes nodes.
GiNaC::ex simplify_polynomial_trig(const GiNaC::ex& e, int max_nodes, bool factor_trig);

}  // namespace maggi::detail
