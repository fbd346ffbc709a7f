// Expressions of the model file: numbers (decimals are exact rationals), identifiers, q' for the
// velocity of coordinate q, + - * / ^ (or **), parentheses and sin cos tan exp log sqrt.
// Hand-written (GiNaC's parser reports no positions) so every error points at its column.
#pragma once
#include <ginac/ginac.h>

#include <map>
#include <string>
#include <variant>

namespace maggi::detail {

struct SymbolEntry {
  enum class Kind { time, coordinate, parameter, input, constant } kind;
  GiNaC::ex value;
  GiNaC::ex velocity;  // coordinates only: the symbol q'
};

struct ExprContext {
  std::map<std::string, SymbolEntry> symbols;
  bool allow_velocities = true;
  const char* velocities_forbidden_reason = "";
};

struct ExprError {
  int offset = 0;  // 0-based offset into the text
  std::string message;
  std::string hint;
};

std::variant<GiNaC::ex, ExprError> parse_expression(const std::string& text, const ExprContext& ctx);

// A constant expression (numbers, pi, + - * / ^, the functions): parameter defaults and a scene's
// fixed: values such as `pi/10` or `9.81*2`, kept exact (rationals, pi). An error when it names
// anything else or is not a finite real number.
std::variant<GiNaC::ex, ExprError> parse_constant(const std::string& text);

// The closest declared name, for "did you mean" hints; empty when nothing is close.
std::string closest_name(const std::string& name, const ExprContext& ctx);

}  // namespace maggi::detail
