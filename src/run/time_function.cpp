#include "run/time_function.hpp"

#include <array>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "parse/limits.hpp"

namespace maggi::run {

namespace {
constexpr int kMaxDepth = 64;  // evaluation stack (fixed size: no allocation per call)
struct Failure {
  std::string message;
  int offset;
};
}  // namespace

// Recursive descent: expr := term {(+|-) term}; term := unary {(*|/) unary};
// unary := (-|+) unary | power; power := primary [(^|**) unary]; primary := number | t | pi |
// name '(' expr ')' | '(' expr ')'
class ExpressionParser {
 public:
  explicit ExpressionParser(std::string_view s, TimeFunction& f) : s_(s), f_(f) {}

  void parse() {
    expr();
    skip();
    if (i_ != s_.size()) fail("unexpected '" + std::string(1, s_[i_]) + "'");
  }

 private:
  using Op = TimeFunction::Op;

  [[noreturn]] void fail(const std::string& msg) const { throw Failure{msg, int(i_)}; }
  void skip() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  bool eat(std::string_view tok) {
    skip();
    if (s_.substr(i_, tok.size()) != tok) return false;
    i_ += tok.size();
    return true;
  }
  void emit(Op op, int stack_delta, long double value = 0) {
    f_.code_.push_back({op, value});
    depth_ += stack_delta;
    if (depth_ > kMaxDepth) fail("expression too deeply nested");
    if (depth_ > f_.max_depth_) f_.max_depth_ = depth_;
  }

  void expr() {
    term();
    for (;;) {
      if (eat("+")) { term(); emit(Op::add, -1); }
      else if (eat("-")) { term(); emit(Op::sub, -1); }
      else return;
    }
  }
  void term() {
    unary();
    for (;;) {
      skip();
      if (s_.substr(i_, 2) == "**") return;  // power, handled below
      if (eat("*")) { unary(); emit(Op::mul, -1); }
      else if (eat("/")) { unary(); emit(Op::div, -1); }
      else return;
    }
  }
  // Recursion depth, as in the model's expressions (parse/limits.hpp): nested (, calls, signs and
  // powers each take a level, so 10^5 '(' cannot overflow the stack.
  struct Nest {
    ExpressionParser& p;
    explicit Nest(ExpressionParser& parser) : p(parser) {
      if (++p.nesting_ > maggi::limits::kMaxNesting)
        p.fail("expression nested more than " + std::to_string(maggi::limits::kMaxNesting) + " levels deep");
    }
    ~Nest() { --p.nesting_; }
  };
  void unary() {
    if (eat("-")) { Nest n(*this); unary(); emit(Op::neg, 0); return; }
    if (eat("+")) { Nest n(*this); unary(); return; }
    power();
  }
  void power() {
    primary();
    if (eat("^") || eat("**")) { Nest n(*this); unary(); emit(Op::pow, -1); }
  }
  void primary() {
    skip();
    if (i_ >= s_.size()) fail("expression ends too early");
    const char c = s_[i_];
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') return number();
    if (eat("(")) {
      Nest n(*this);
      expr();
      if (!eat(")")) fail("expected ')'");
      return;
    }
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') return name();
    fail("unexpected '" + std::string(1, c) + "'");
  }
  void number() {
    // only the number's own characters (copying the rest of the text for every number would be
    // quadratic in a long expression)
    std::size_t j = i_;
    while (j < s_.size() && (std::isdigit(static_cast<unsigned char>(s_[j])) || s_[j] == '.' || s_[j] == 'e' ||
                             s_[j] == 'E' || ((s_[j] == '+' || s_[j] == '-') && j > i_ && (s_[j - 1] == 'e' || s_[j - 1] == 'E'))))
      ++j;
    const std::string rest(s_.substr(i_, j - i_));
    char* end = nullptr;
    const long double v = std::strtold(rest.c_str(), &end);
    if (end == rest.c_str()) fail("bad number");
    if (!std::isfinite(v)) fail("number out of range");
    i_ += std::size_t(end - rest.c_str());
    emit(Op::number, +1, v);
  }
  void name() {
    const std::size_t start = i_;
    while (i_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[i_])) || s_[i_] == '_')) ++i_;
    const std::string id(s_.substr(start, i_ - start));
    if (id == "t") { f_.uses_t_ = true; emit(Op::time, +1); return; }
    if (id == "pi") { emit(Op::number, +1, 3.141592653589793238462643383279502884L); return; }
    static const std::array<std::pair<const char*, Op>, 14> functions{{
        {"sin", Op::sin}, {"cos", Op::cos}, {"tan", Op::tan}, {"asin", Op::asin},
        {"acos", Op::acos}, {"atan", Op::atan}, {"sinh", Op::sinh}, {"cosh", Op::cosh},
        {"tanh", Op::tanh}, {"exp", Op::exp}, {"log", Op::log}, {"sqrt", Op::sqrt},
        {"abs", Op::abs}, {"step", Op::step}}};
    for (const auto& [fname, op] : functions) {
      if (id != fname) continue;
      if (!eat("(")) fail("expected '(' after " + id);
      Nest n(*this);
      expr();
      if (!eat(")")) fail("expected ')'");
      emit(op, 0);
      return;
    }
    i_ = start;
    fail("unknown name '" + id + "' (an input may use t, pi, numbers and sin cos tan asin acos atan "
         "sinh cosh tanh exp log sqrt abs step)");
  }

  std::string_view s_;
  TimeFunction& f_;
  std::size_t i_ = 0;
  int depth_ = 0;
  int nesting_ = 0;
};

std::optional<TimeFunction> TimeFunction::parse(std::string_view text, ParseError& err) {
  TimeFunction f;
  f.text_ = std::string(text);
  try {
    ExpressionParser(text, f).parse();
  } catch (const Failure& fail) {
    err = {fail.message, fail.offset};
    return std::nullopt;
  }
  return f;
}

TimeFunction TimeFunction::constant(long double value) {
  TimeFunction f;
  f.code_.push_back({Op::number, value});
  f.max_depth_ = 1;
  return f;
}

template <class S> S TimeFunction::operator()(S t) const {
  std::array<S, kMaxDepth> st;
  int n = 0;
  for (const Instr& in : code_) {
    switch (in.op) {
      case Op::number: st[n++] = S(in.value); break;
      case Op::time: st[n++] = t; break;
      case Op::add: --n; st[n - 1] += st[n]; break;
      case Op::sub: --n; st[n - 1] -= st[n]; break;
      case Op::mul: --n; st[n - 1] *= st[n]; break;
      case Op::div: --n; st[n - 1] /= st[n]; break;
      case Op::pow: --n; st[n - 1] = std::pow(st[n - 1], st[n]); break;
      case Op::neg: st[n - 1] = -st[n - 1]; break;
      case Op::sin: st[n - 1] = std::sin(st[n - 1]); break;
      case Op::cos: st[n - 1] = std::cos(st[n - 1]); break;
      case Op::tan: st[n - 1] = std::tan(st[n - 1]); break;
      case Op::asin: st[n - 1] = std::asin(st[n - 1]); break;
      case Op::acos: st[n - 1] = std::acos(st[n - 1]); break;
      case Op::atan: st[n - 1] = std::atan(st[n - 1]); break;
      case Op::sinh: st[n - 1] = std::sinh(st[n - 1]); break;
      case Op::cosh: st[n - 1] = std::cosh(st[n - 1]); break;
      case Op::tanh: st[n - 1] = std::tanh(st[n - 1]); break;
      case Op::exp: st[n - 1] = std::exp(st[n - 1]); break;
      case Op::log: st[n - 1] = std::log(st[n - 1]); break;
      case Op::sqrt: st[n - 1] = std::sqrt(st[n - 1]); break;
      case Op::abs: st[n - 1] = std::abs(st[n - 1]); break;
      case Op::step: st[n - 1] = st[n - 1] >= S(0) ? S(1) : S(0); break;
    }
  }
  return st[0];
}

template double TimeFunction::operator()(double) const;
template long double TimeFunction::operator()(long double) const;

}  // namespace maggi::run
