#include "parse/detail/expr_parser.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fmt/format.h>

namespace maggi::detail {
namespace {

using GiNaC::ex;

struct Failure {
  ExprError err;
};

class Parser {
 public:
  Parser(const std::string& s, const ExprContext& ctx) : s_(s), ctx_(ctx) {}

  ex parse_all() {
    skip_ws();
    if (pos_ >= s_.size()) fail(0, "empty expression", "write an expression, e.g. 0");
    ex e = parse_sum();
    skip_ws();
    if (pos_ < s_.size()) fail(pos_, fmt::format("unexpected '{}'", s_[pos_]), "check the operators and parentheses");
    return e;
  }

 private:
  [[noreturn]] void fail(size_t at, std::string msg, std::string hint = {}) {
    throw Failure{{static_cast<int>(at), std::move(msg), std::move(hint)}};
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
        if (d.is_zero()) fail(at, "division by zero");
        e = e / d;
      } else {
        return e;
      }
    }
  }
  ex parse_unary() {
    if (eat("-")) return -parse_unary();
    if (eat("+")) return parse_unary();
    return parse_power();
  }
  ex parse_power() {
    ex base = parse_primary();
    if (eat("^") || eat("**")) {
      ex expo = parse_unary();  // right associative: a^b^c = a^(b^c)
      return GiNaC::pow(base, expo);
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
    if (digits.empty() && frac.empty()) fail(start, "malformed number");
    long exponent = 0;
    if (pos_ < s_.size() && (s_[pos_] == 'e' || s_[pos_] == 'E')) {
      size_t e0 = pos_++;
      bool neg = false;
      if (pos_ < s_.size() && (s_[pos_] == '+' || s_[pos_] == '-')) neg = s_[pos_++] == '-';
      size_t d0 = pos_;
      while (pos_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[pos_]))) ++pos_;
      if (d0 == pos_) fail(e0, "malformed exponent in number");
      exponent = std::stol(s_.substr(d0, pos_ - d0));
      if (neg) exponent = -exponent;
    }
    // Exact rational: digits.frac * 10^exponent, so 0.1 stays 1/10 through the derivation.
    std::string all = digits + frac;
    all.erase(0, std::min(all.find_first_not_of('0'), all.size()));
    GiNaC::numeric value = all.empty() ? GiNaC::numeric(0) : GiNaC::numeric(all.c_str());
    long scale = exponent - static_cast<long>(frac.size());
    value *= GiNaC::numeric(10).power(GiNaC::numeric(scale));
    return value;
  }
  ex call(const std::string& f, const ex& a, size_t at) {
    if (f == "sin") return GiNaC::sin(a);
    if (f == "cos") return GiNaC::cos(a);
    if (f == "tan") return GiNaC::tan(a);
    if (f == "exp") return GiNaC::exp(a);
    if (f == "log") return GiNaC::log(a);
    if (f == "sqrt") return GiNaC::sqrt(a);
    fail(at, fmt::format("unknown function '{}'", f), "available: sin cos tan exp log sqrt");
  }
  ex parse_primary() {
    char c = peek();
    if (c == '(') {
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
                                s_.substr(start, pos_ - start)));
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
    return ExprError{0, std::string("cannot evaluate expression: ") + e.what(), ""};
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
