// Stage 4, third printer: the optimized kernels as a register tape (SSA bytecode) that the runtime
// evaluates without a compiler (src/run/evaluator.hpp). A tape is plain data (no GiNaC) with a
// line-based text form that the compile cache stores beside the header.
//
// Each instruction writes its own register (register i = result of instruction i) from
// registers written before it, so one pass in order evaluates a kernel. The outputs of a
// program are register indices in the layout of optimize.hpp; what the header does after the
// outputs (the Mbar solve, lambda = lambda0 + lambda_w wdot, the null-space QR) the evaluator
// does in the same order.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace maggi::tape {

enum class Op : std::uint8_t {
  x,         // x[a]
  p,         // p[a] (parameter_names order)
  u,         // u[a] (input_names order)
  t,         // time
  constant,  // constants[a]
  add,       // r[a] + r[b]
  sub,       // r[a] - r[b]
  mul,       // r[a] * r[b]
  div,       // r[a] / r[b]
  neg,       // -r[a]
  powi,      // r[a]^b, b an integer (std::pow, as the header's std::pow(x, n))
  pow,       // r[a]^r[b]
  sqrt,      // sqrt(r[a])
  sin,
  cos,
  tan,
  exp,
  log,
};

// How many registers an instruction reads: 0 for the loads (x, p, u, t, constant), 2 for the
// binary operations, 1 for the others (powi's b is its exponent, not a register).
constexpr int register_operands(Op op) {
  if (op < Op::add) return 0;
  return op == Op::add || op == Op::sub || op == Op::mul || op == Op::div || op == Op::pow ? 2 : 1;
}

struct Instr {
  Op op;
  std::int32_t a = 0, b = 0;
};

struct Program {
  std::vector<Instr> code;
  std::vector<long double> constants;
  std::vector<std::int32_t> outputs;  // registers, in the kernel's output layout
  bool present = false;               // the header has this function
  bool diagonal_mass = false;         // maggi rhs/reactions: Mbar's off-diagonal outputs are 0
  std::size_t ops = 0;                // arithmetic instructions (without loads and constants)
};

struct Tape {
  std::string name;              // the header's namespace
  std::string formulation_kind;  // maggi, hadamard, null_space
  int n = 0, m = 0, k = 0;       // coordinates, constraints, speeds
  std::vector<std::string> state_names, parameter_names, input_names, reaction_names, pivot_names;
  std::vector<double> parameter_defaults;
  std::vector<int> holonomic_rows;
  // the header's rhs, reactions, kinematics, kinetic_energy, potential_energy,
  // constraint_residuals, position_residuals, constraint_matrix, pivots
  Program rhs, reactions, kinematics, kinetic_energy, potential_energy, constraint_residuals,
      position_residuals, constraint_matrix, pivots;
  int n_state() const { return n + k; }
};

// The registers of a program packed for a fixed-size register file (the header's tape jacobian):
// slot[i] is where instruction i's result lives; a slot is reused once its value has no reader
// left, outputs stay live to the end. count slots in all (the most values live at once).
struct Slots {
  std::vector<std::int32_t> slot;
  std::int32_t count = 0;
};
Slots allocate_slots(const Program& pr);

// Text form: a first line "maggi-tape VERSION", then sections; parse_tape refuses anything else
// (a damaged cache entry) with a reason in *error.
inline constexpr int kTapeVersion = 1;
std::string serialize(const Tape& tape);
std::optional<Tape> parse_tape(const std::string& text, std::string* error);

}  // namespace maggi::tape
