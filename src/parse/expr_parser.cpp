#include "parse/detail/expr_parser.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fmt/format.h>

#include <sstream>

#include "parse/limits.hpp"

namespace maggi::detail {
namespace {

using GiNaC::ex;

struct Failure {
  ExprError err;
};

// For messages: a constant or subexpression as text, cut to 40 characters.
std::string str(const ex& e) {
  std::ostringstream os;
  os << e;
  std::string s = os.str();
  return s.size() > 40 ? s.substr(0, 37) + "..." : s;
}

// Terms of e once fully expanded, estimated from above: sums add, products multiply, a power of a
// sum of k terms to the n has C(n+k-1, k-1) terms (the multinomial count). Saturates at 1e300.
double expanded_terms(const ex& e) {
  using namespace GiNaC;
  if (is_a<add>(e)) {
    double n = 0;
    for (const auto& x : e) n += expanded_terms(x);
    return std::min(n, 1e300);
  }
  if (is_a<mul>(e)) {
    double n = 1;
    for (const auto& x : e) n = std::min(n * expanded_terms(x), 1e300);
    return n;
  }
  if (is_a<power>(e) && is_a<numeric>(e.op(1)) && ex_to<numeric>(e.op(1)).is_pos_integer()) {
    const double k = expanded_terms(e.op(0)), n = ex_to<numeric>(e.op(1)).to_double();
    return std::min(std::exp(std::lgamma(n + k) - std::lgamma(n + 1) - std::lgamma(k)), 1e300);
  }
  return 1;
}

class Parser {
 public:
  Parser(const std::string& s, const ExprContext& ctx) : s_(s), ctx_(ctx) {}

  ex parse_all() {
    if (static_cast<long>(s_.size()) > limits::kMaxExpressionLength)
      fail(0, fmt::format("expression longer than {} characters", limits::kMaxExpressionLength),
           "split it with intermediate quantities (bodies:, effects:) or simplify it");
    skip_ws();
    if (pos_ >= s_.size()) fail(0, "empty expression", "write an expression, e.g. 0");
    ex e = parse_sum();
    skip_ws();
    if (pos_ < s_.size()) fail(pos_, fmt::format("unexpected '{}'", s_[pos_]), "check the operators and parentheses");
    check_result(e);
    return e;
  }

 private:
  [[noreturn]] void fail(size_t at, std::string msg, std::string hint = {}) {
    throw Failure{{static_cast<int>(at), std::move(msg), std::move(hint)}};
  }
  // Recursion depth: every nested (, call, sign and exponent passes here, so a hostile text cannot
  // overflow the stack.
  struct Nest {
    Parser& p;
    explicit Nest(Parser& parser) : p(parser) {
      if (++p.depth_ > limits::kMaxNesting)
        p.fail(p.pos_, fmt::format("expression nested more than {} levels deep", limits::kMaxNesting),
               "name intermediate quantities or simplify the expression");
    }
    ~Nest() { --p.depth_; }
  };
  // GiNaC evaluates as it builds (0^0, log(0), tan(pi/2) throw): such an error is this operator's.
  template <class F>
  ex at_op(size_t at, F&& f) {
    try {
      return f();
    } catch (const Failure&) {
      throw;
    } catch (const std::exception& e) {
      fail(at, fmt::format("the expression is undefined here: {}", e.what()),
           "a division by zero, 0^0, log(0) or a pole such as tan(pi/2): change the expression");
    }
  }
  // Every constant is a double the emitted code can hold, and every value real: sqrt(-1) or
  // log(-1) would otherwise lose the imaginary unit in the emitted header.
  void check_result(const ex& e) {
    for (auto it = e.preorder_begin(); it != e.preorder_end(); ++it) {
      if (!GiNaC::is_a<GiNaC::numeric>(*it)) continue;
      const GiNaC::numeric& x = GiNaC::ex_to<GiNaC::numeric>(*it);
      if (!x.is_real())
        fail(0, fmt::format("the expression has the complex value {}: model quantities are real", str(x)),
             "sqrt and log of negative numbers, and negative numbers to fractional powers, are not real");
      if (x.is_zero()) continue;
      check_magnitude(0, x);
    }
    const double terms = expanded_terms(e);
    if (terms > limits::kMaxExpandedTerms)
      fail(0, fmt::format("the expression grows to about {:.3g} terms when expanded (the limit is {:.0e})", terms,
                          limits::kMaxExpandedTerms),
           "a power of a long sum expands multinomially: lower the exponent or name intermediate quantities");
    // A divisor that only sin^2 + cos^2 = 1 reveals as zero (the derivation applies the identity).
    for (auto it = e.preorder_begin(); it != e.preorder_end(); ++it) {
      if (!GiNaC::is_a<GiNaC::power>(*it) || !GiNaC::is_a<GiNaC::numeric>(it->op(1)) ||
          !GiNaC::ex_to<GiNaC::numeric>(it->op(1)).is_negative())
        continue;
      bool zero = false;
      try {
        GiNaC::ex d = GiNaC::expand(it->op(0));
        zero = d.is_zero() || cos_squared_to_sine_test(d).is_zero();
      } catch (const std::exception&) {
        zero = true;
      }
      if (zero)
        fail(0, fmt::format("the expression divides by {}, which is identically zero", str(it->op(0))),
             "sin(u)^2 + cos(u)^2 = 1 makes this divisor vanish: change the expression");
    }
  }
  static GiNaC::ex cos_squared_to_sine_test(const GiNaC::ex& d) {
    GiNaC::exmap m;
    m[GiNaC::pow(GiNaC::cos(GiNaC::wild()), 2)] = 1 - GiNaC::pow(GiNaC::sin(GiNaC::wild()), 2);
    return d.subs(m, GiNaC::subs_options::algebraic).expand();
  }
  void check_magnitude(size_t at, const GiNaC::numeric& x) {
    const GiNaC::numeric a = GiNaC::abs(x);
    const int e = static_cast<int>(std::floor(GiNaC::log(a).to_double() / std::log(10.0)));
    if (e > limits::kMaxDecimalExponent || e < -limits::kMaxDecimalExponent)
      fail(at, fmt::format("the constant ~1e{} is outside the range 1e-{} .. 1e{}", e, limits::kMaxDecimalExponent,
                           limits::kMaxDecimalExponent),
           "change the units of the model, or make the value a parameter");
  }
  void skip_ws() {
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
  }
  bool eat(const char* tok) {
    skip_ws();
    size_t n = std::char_traits<char>::length(tok);
    if (s_.compare(pos_, n, tok) == 0) {
      pos_ += n;
      return true;
    }
    return false;
  }
  char peek() {
    skip_ws();
    return pos_ < s_.size() ? s_[pos_] : '\0';
  }

  ex parse_sum() {
    ex e = parse_product();
    for (;;) {
      if (eat("+")) e = e + parse_product();
      else if (eat("-")) e = e - parse_product();
      else return e;
    }
  }
  ex parse_product() {
    ex e = parse_unary();
    for (;;) {
      skip_ws();
      if (s_.compare(pos_, 2, "**") == 0) return e;  // handled in parse_power
      if (eat("*")) {
        e = e * parse_unary();
      } else if (peek() == '/') {
        size_t at = pos_;
        eat("/");
        ex d = parse_unary();
        if (d.is_zero()) fail(at, "division by zero", "the divisor is identically zero: change the expression");
        e = at_op(at, [&] { return e / d; });
      } else {
        return e;
      }
    }
  }
  ex parse_unary() {
    if (eat("-")) {
      Nest nest(*this);
      return -parse_unary();
    }
    if (eat("+")) {
      Nest nest(*this);
      return parse_unary();
    }
    return parse_power();
  }
  ex parse_power() {
    ex base = parse_primary();
    size_t at = pos_;
    if (eat("^") || eat("**")) {
      Nest nest(*this);
      skip_ws();
      size_t expo_at = pos_;
      ex expo = parse_unary();  // right associative: a^b^c = a^(b^c)
      if (!GiNaC::is_a<GiNaC::numeric>(expo) || !GiNaC::ex_to<GiNaC::numeric>(expo).is_rational())
        fail(expo_at, "the exponent must be a number (a rational constant)",
             "for a variable exponent write exp(b*log(a)) instead of a^b");
      const GiNaC::numeric& p = GiNaC::ex_to<GiNaC::numeric>(expo);
      if (GiNaC::abs(p.numer()) > limits::kMaxExponent || p.denom() > limits::kMaxExponent)
        fail(expo_at, fmt::format("exponent {} is too large: numerator and denominator are limited to {}", str(expo),
                                  limits::kMaxExponent),
             "write the power with a smaller exponent, e.g. as a product of named quantities");
      if (GiNaC::is_a<GiNaC::numeric>(base)) {
        const GiNaC::numeric& b = GiNaC::ex_to<GiNaC::numeric>(base);
        if (b.is_negative() && !p.is_integer())
          fail(at, fmt::format("({})^({}) is not real", str(base), str(expo)),
               "a negative number to a fractional power is complex; model quantities are real");
        if (!b.is_zero()) {
          const double e10 = p.to_double() * GiNaC::log(GiNaC::abs(b)).to_double() / std::log(10.0);
          if (std::abs(e10) > limits::kMaxDecimalExponent)
            fail(at, fmt::format("{}^{} is outside the range 1e-{} .. 1e{}", str(base), str(expo), limits::kMaxDecimalExponent,
                                 limits::kMaxDecimalExponent),
                 "change the units of the model, or make the value a parameter");
        }
      }
      return at_op(at, [&] { return GiNaC::pow(base, expo); });
    }
    return base;
  }
  ex parse_number() {
    size_t start = pos_;
    while (pos_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[pos_]))) ++pos_;
    std::string digits = s_.substr(start, pos_ - start), frac;
    if (pos_ < s_.size() && s_[pos_] == '.') {
      ++pos_;
      size_t f0 = pos_;
      while (pos_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[pos_]))) ++pos_;
      frac = s_.substr(f0, pos_ - f0);
    }
    if (digits.empty() && frac.empty()) fail(start, "malformed number", "write a decimal number such as 0.25 or 1e-8");
    long exponent = 0;
    if (pos_ < s_.size() && (s_[pos_] == 'e' || s_[pos_] == 'E')) {
      size_t e0 = pos_++;
      bool neg = false;
      if (pos_ < s_.size() && (s_[pos_] == '+' || s_[pos_] == '-')) neg = s_[pos_++] == '-';
      size_t d0 = pos_;
      while (pos_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[pos_]))) ++pos_;
      if (d0 == pos_) fail(e0, "malformed exponent in number", "write e.g. 1e-8 or 2.5E3");
      std::string ed = s_.substr(d0, pos_ - d0);
      ed.erase(0, std::min(ed.find_first_not_of('0'), ed.size() - 1));
      if (ed.size() > 6) ed = "999999";  // beyond any limit below; keeps stol in range
      exponent = std::stol(ed);
      if (neg) exponent = -exponent;
    }
    // Exact rational: digits.frac * 10^exponent, so 0.1 stays 1/10 through the derivation.
    std::string all = digits + frac;
    all.erase(0, std::min(all.find_first_not_of('0'), all.size()));
    long scale = exponent - static_cast<long>(frac.size());
    if (all.empty()) return GiNaC::numeric(0);
    std::string significant = all;
    significant.erase(std::min(significant.find_last_not_of('0') + 1, significant.size()));
    if (static_cast<int>(significant.size()) > limits::kMaxLiteralDigits)
      fail(start, fmt::format("number with more than {} significant digits", limits::kMaxLiteralDigits),
           "the emitted code computes in double or long double: 21 digits are more than enough");
    const long magnitude = scale + static_cast<long>(all.size()) - 1;  // decimal exponent of the value
    if (magnitude > limits::kMaxDecimalExponent || magnitude < -limits::kMaxDecimalExponent)
      fail(start, fmt::format("number out of range: |x| must lie in 1e-{} .. 1e{}", limits::kMaxDecimalExponent,
                              limits::kMaxDecimalExponent),
           "change the units of the model, or make the value a parameter");
    GiNaC::numeric value(all.c_str());
    value *= GiNaC::numeric(10).power(GiNaC::numeric(scale));
    return value;
  }
  ex call(const std::string& f, const ex& a, size_t at) {
    if ((f == "log" || f == "sqrt") && GiNaC::is_a<GiNaC::numeric>(a)) {
      const GiNaC::numeric& x = GiNaC::ex_to<GiNaC::numeric>(a);
      if (x.is_negative() || (f == "log" && x.is_zero()))
        fail(at, fmt::format("{}({}) is not a real number", f, str(a)),
             f == "log" ? "log needs a positive argument" : "sqrt needs a non-negative argument");
    }
    if (f == "exp" && GiNaC::is_a<GiNaC::numeric>(a) &&
        std::abs(GiNaC::ex_to<GiNaC::numeric>(a).to_double()) > limits::kMaxDecimalExponent * std::log(10.0))
      fail(at, fmt::format("exp({}) is outside the range 1e-{} .. 1e{}", str(a), limits::kMaxDecimalExponent,
                           limits::kMaxDecimalExponent),
           "change the units of the model, or make the value a parameter");
    return at_op(at, [&]() -> ex {
      if (f == "sin") return GiNaC::sin(a);
      if (f == "cos") return GiNaC::cos(a);
      if (f == "tan") return GiNaC::tan(a);
      if (f == "exp") return GiNaC::exp(a);
      if (f == "log") return GiNaC::log(a);
      if (f == "sqrt") return GiNaC::sqrt(a);
      fail(at, fmt::format("unknown function '{}'", f), "available: sin cos tan exp log sqrt");
    });
  }
  ex parse_primary() {
    char c = peek();
    if (c == '(') {
      Nest nest(*this);
      eat("(");
      ex e = parse_sum();
      if (!eat(")")) fail(pos_, "expected ')'", "parentheses do not balance");
      return e;
    }
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') return parse_number();
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
      size_t start = pos_;
      while (pos_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[pos_])) || s_[pos_] == '_')) ++pos_;
      std::string id = s_.substr(start, pos_ - start);
      if (peek() == '(') {
        Nest nest(*this);
        eat("(");
        ex arg = parse_sum();
        if (!eat(")")) fail(pos_, "expected ')' after the function argument", "functions take one argument");
        return call(id, arg, start);
      }
      auto it = ctx_.symbols.find(id);
      if (it == ctx_.symbols.end()) {
        std::string near = closest_name(id, ctx_);
        fail(start, fmt::format("symbol '{}' is used but never declared", id),
             near.empty() ? "declare it under parameters: or inputs:, or as a coordinate"
                          : fmt::format("did you mean '{}'? Otherwise declare it under parameters: or inputs:", near));
      }
      int primes = 0;
      while (pos_ < s_.size() && s_[pos_] == '\'') ++pos_, ++primes;
      if (primes == 0) return it->second.value;
      if (it->second.kind != SymbolEntry::Kind::coordinate)
        fail(start, fmt::format("'{}' is not a coordinate, so {}' has no meaning", id, id),
             "the prime q' denotes the velocity of a generalized coordinate");
      if (primes > 1)
        fail(start, fmt::format("{} is an acceleration; model expressions may use coordinates and velocities only",
                                s_.substr(start, pos_ - start)),
             "the equations of motion give the accelerations; write q' for a velocity");
      if (!ctx_.allow_velocities)
        fail(start, fmt::format("velocity {}' is not allowed here", id), ctx_.velocities_forbidden_reason);
      return it->second.velocity;
    }
    if (c == '\0') fail(pos_, "unexpected end of expression", "an operand is missing");
    fail(pos_, fmt::format("unexpected '{}'", c), "check the operators and parentheses");
  }

  const std::string& s_;
  const ExprContext& ctx_;
  size_t pos_ = 0;
  int depth_ = 0;
};

size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> d(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) d[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t prev = d[0];
    d[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      size_t cur = d[j];
      d[j] = std::min({d[j] + 1, d[j - 1] + 1, prev + (a[i - 1] == b[j - 1] ? 0 : 1)});
      prev = cur;
    }
  }
  return d[b.size()];
}

}  // namespace

std::string closest_name(const std::string& name, const ExprContext& ctx) {
  std::string best;
  size_t best_d = 3;  // at most two edits away
  for (const auto& [k, v] : ctx.symbols) {
    size_t d = edit_distance(name, k);
    if (d < best_d) best_d = d, best = k;
  }
  return best;
}

std::variant<GiNaC::ex, ExprError> parse_expression(const std::string& text, const ExprContext& ctx) {
  try {
    Parser p(text, ctx);
    return p.parse_all();
  } catch (const Failure& f) {
    return f.err;
  } catch (const std::exception& e) {
    return ExprError{0, std::string("cannot evaluate expression: ") + e.what(),
                     "a division by zero, 0^0, log(0) or a pole such as tan(pi/2): change the expression"};
  }
}

std::variant<GiNaC::ex, ExprError> parse_constant(const std::string& text) {
  ExprContext numbers;
  numbers.symbols["pi"] = {SymbolEntry::Kind::constant, GiNaC::Pi, {}};
  auto r = parse_expression(text, numbers);
  if (auto* e = std::get_if<GiNaC::ex>(&r)) {
    const GiNaC::ex v = e->evalf();
    if (!GiNaC::is_a<GiNaC::numeric>(v) || !GiNaC::ex_to<GiNaC::numeric>(v).is_real() ||
        !std::isfinite(GiNaC::ex_to<GiNaC::numeric>(v).to_double()))
      return ExprError{0, "'" + text + "' is not a finite real number", "e.g. 0.25, pi/10, 9.81*2, sqrt(2)/2"};
  } else {
    std::get<ExprError>(r).hint = "a constant: numbers, pi, + - * / ^ and sin cos tan exp log sqrt, e.g. pi/10";
  }
  return r;
}

}  // namespace maggi::detail
