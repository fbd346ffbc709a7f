// Stage 3: the small kernel IR between derive and emit. A kernel is straight-line code: named
// temporaries assigned in order, then outputs, all GiNaC expressions whose leaves are model
// symbols (q, q', speeds, parameters, inputs, t) or earlier temporaries.
#pragma once
#include <ginac/ginac.h>

#include <string>
#include <vector>

#include "derive/derive.hpp"

namespace maggi {

struct Kernel {
  std::string name;
  std::vector<Assignment> body;    // temporaries, dependencies first
  std::vector<GiNaC::ex> outputs;  // in terms of leaves and temporaries
  int ops = 0;                     // arithmetic operations of body + outputs (see count_ops)
};

// Common subexpressions over all outputs at once (and over the derivation's named steps, which
// become temporaries when needed). Linear in the size of the expression DAG: every distinct node
// is visited once, shared sub-expressions are hashed by value.
// factor_pairs: also factor pairs of factors/terms shared across products/sums, in a bounded
// number of rounds, each linear in the kernel's DAG (worth it for the functions an integrator
// calls every step).
Kernel build_kernel(const std::string& name, const std::vector<GiNaC::ex>& outputs,
                    const std::vector<Assignment>& steps, bool factor_pairs = false);

// Number of distinct nodes of the expression DAG (how big it is in memory).
size_t dag_size(const std::vector<GiNaC::ex>& exprs);

}  // namespace maggi
