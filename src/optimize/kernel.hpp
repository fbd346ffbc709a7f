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
  // body[0, base_body) are temporaries of the kernel named `base`, in its order (extend_kernel):
  // the emitter may compute them with the base's own code instead of a second copy of it.
  std::string base;
  size_t base_body = 0;
};

// Common subexpressions over all outputs at once (and over the derivation's named steps, which
// become temporaries when needed). Linear in the size of the expression DAG: every distinct node
// is visited once, shared sub-expressions are hashed by value.
// factor_pairs: also factor pairs of factors/terms shared across products/sums, in a bounded
// number of rounds, each linear in the kernel's DAG (worth it for the functions an integrator
// calls every step).
Kernel build_kernel(const std::string& name, const std::vector<GiNaC::ex>& outputs,
                    const std::vector<Assignment>& steps, bool factor_pairs = false);

// A kernel that continues `base`: its body is base's temporaries that it needs followed by its own (named
// with the kernel name's first letter, r_s0_, so they never meet base's), its outputs base_outputs
// (expressions in base's temporaries, e.g. some of base's outputs) followed by `outputs`, CSE'd
// with the steps base's body defines taken as computed. A kernel that needs most of what another
// computes (reactions needs rhs' Mbar and f, Eq. 50) then costs its own operations only, to
// compile, while evaluating it stays one straight-line pass (the tape's too).
Kernel extend_kernel(const std::string& name, const Kernel& base, const std::vector<GiNaC::ex>& base_outputs,
                     const std::vector<GiNaC::ex>& outputs, const std::vector<Assignment>& steps,
                     bool factor_pairs = false);

// Number of distinct nodes of the expression DAG (how big it is in memory).
size_t dag_size(const std::vector<GiNaC::ex>& exprs);

}  // namespace maggi
