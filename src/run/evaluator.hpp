// The tape evaluator: runs the register tape of a model (emit/tape.hpp) without a compiler, and
// does after each kernel what the emitted header does (the Mbar LDL^T or diagonal solve, the
// reactions lambda = lambda0 + lambda_w wdot, the null-space QR solve), so a model can be
// simulated the moment it is derived. Scalars: double and long double. jacobian and
// input_jacobian are forward-mode derivatives of the tape (a dual number through the same
// instructions and solves): exact up to rounding, no compiled header needed.
//
// One evaluator serves one thread at a time: its registers are preallocated per scalar type, so
// a call allocates nothing.
#pragma once
#include <memory>
#include <optional>
#include <string>

#include "emit/tape.hpp"
#include "run/compiled_model.hpp"

namespace maggi::run {

class Evaluator;

// A model whose kernels are all the evaluator's (backend "interpreted"); nullptr with a reason
// in *error when the tape's outputs do not fit its sizes (a damaged cache entry).
std::shared_ptr<const CompiledModel> interpreted_model(tape::Tape tape, std::string* error);

// The evaluator's kernels for what `compiled` lacks (jacobian, input_jacobian or the long double
// set when the object was compiled without them): a model whose missing Kernels are bound to
// the tape. kernel_sources says which came from where.
std::shared_ptr<const CompiledModel> completed_model(std::shared_ptr<const CompiledModel> compiled,
                                                     tape::Tape tape, std::string* error);

}  // namespace maggi::run
