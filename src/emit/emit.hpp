// Stage 4: kernels -> text. The C++ header follows the contract in the README ("The emitted
// header"); the LaTeX shows E_i(T), a, A, the Maggi equations and the reactions.
#pragma once
#include <string>

#include "derive/derive.hpp"
#include "emit/tape.hpp"
#include "optimize/optimize.hpp"
#include "parse/model_spec.hpp"

namespace maggi {

inline constexpr const char* kVersion = "0.1.0";

// Kernels with more than split_at temporaries are emitted as part functions filling a workspace
// array (g++ time grows faster than linearly with the size of one function).
std::string emit_header(const ModelSpec& spec, const MaggiSystem& sys, const KernelSet& ks, int split_at = 1500);
// The same kernels as a register tape for the runtime's evaluator (emit/tape.hpp): no compiler needed.
tape::Tape emit_tape(const ModelSpec& spec, const MaggiSystem& sys, const KernelSet& ks);
// Only rhs's program of that tape (the header's tape jacobian, --jacobian tape).
tape::Program emit_rhs_program(const ModelSpec& spec, const MaggiSystem& sys, const KernelSet& ks);
std::string emit_latex(const ModelSpec& spec, const MaggiSystem& sys, bool standalone_document);

}  // namespace maggi
