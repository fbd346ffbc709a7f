// Scene inputs as functions of time: a number or a small expression in t, e.g. "0.5*cos(2*t)".
// Grammar: + - * / ^ (or **), unary -, parentheses, numbers, t, pi and the functions
// sin cos tan asin acos atan sinh cosh tanh exp log sqrt abs step (step(x) = x >= 0 ? 1 : 0).
// Parsed once into postfix code; evaluation allocates nothing.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace maggi::run {

class TimeFunction {
 public:
  struct ParseError {
    std::string message;
    int offset = 0;  // 0-based character offset into the text
  };

  // nullopt on a syntax error (filled into err)
  static std::optional<TimeFunction> parse(std::string_view text, ParseError& err);
  static TimeFunction constant(long double value);

  template <class S> S operator()(S t) const;

  bool depends_on_time() const { return uses_t_; }
  const std::string& text() const { return text_; }

 private:
  enum class Op : std::uint8_t {
    number, time, add, sub, mul, div, pow, neg,
    sin, cos, tan, asin, acos, atan, sinh, cosh, tanh, exp, log, sqrt, abs, step
  };
  struct Instr {
    Op op;
    long double value;  // for Op::number
  };
  friend class ExpressionParser;

  std::vector<Instr> code_;
  int max_depth_ = 0;
  bool uses_t_ = false;
  std::string text_;
};

extern template double TimeFunction::operator()(double) const;
extern template long double TimeFunction::operator()(long double) const;

}  // namespace maggi::run
