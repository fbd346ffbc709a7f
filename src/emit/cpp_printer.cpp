#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include <stdexcept>

#include "emit/detail/print_common.hpp"
#include "emit/printers.hpp"

#include <sstream>

namespace maggi {

using namespace GiNaC;

namespace {
using detail::kAtom;
using detail::kProduct;
using detail::kSum;
using detail::negative_term;
using detail::num_str;

std::string paren(const std::string& s, bool wrap) { return wrap ? "(" + s + ")" : s; }


// Integers up to 2^53 print exactly; a rational with a larger numerator or denominator (1e-18,
// 23-digit literals, binomial coefficients of (1+x)^64) prints as its nearest double (relative
// error 1.1e-16, the precision the emitted code computes in by default).
bool exact(const numeric& x) {
  static const numeric kMax("9007199254740992");
  return abs(x.numer()) <= kMax && x.denom() <= kMax;
}
std::string integer_text(const numeric& x) { return num_str(x); }
std::string float_text(const numeric& x) {
  const double d = x.to_double();
  if (!std::isfinite(d) || d == 0)
    throw std::range_error("a constant of the derived equations is outside the range of double: " + num_str(x).substr(0, 40));
  return fmt::format("Scalar({:.21g}L)", d);
}
}  // namespace

std::string CppPrinter::number(const numeric& x, int prec) const {
  if (x.is_rational() && !exact(x)) return paren(float_text(x), prec > kSum && x.is_negative());
  if (x.is_integer()) {
    std::string s = fmt::format("Scalar({})", integer_text(x));
    return s;
  }
  if (x.is_rational()) {
    std::string s = fmt::format("Scalar({})/Scalar({})", integer_text(x.numer()), integer_text(x.denom()));
    return paren(s, prec > kSum);
  }
  if (x.is_real()) return fmt::format("Scalar({:.21g}L)", x.to_double());
  throw std::invalid_argument("cannot print a complex number");
}

std::string CppPrinter::power(const ex& base, const numeric& expo, int prec) const {
  if (expo.is_integer() && expo.is_positive()) {
    int n = expo.to_int();
    if (n == 1) return print(base, prec);
    std::string b = print(base, kAtom);
    bool simple = is_a<symbol>(base);
    if (simple && n <= 4) {
      std::string s = b;
      for (int i = 1; i < n; ++i) s += "*" + b;
      return paren(s, prec > kProduct);
    }
    return fmt::format("pow({}, {})", print(base, kSum), n);
  }
  if (expo == numeric(1, 2)) return fmt::format("sqrt({})", print(base, kSum));
  if (expo.is_negative()) {
    std::string den = power(base, -expo, kAtom);
    return paren("Scalar(1)/" + den, prec > kSum);
  }
  return fmt::format("pow({}, {})", print(base, kSum), number(expo, kSum));
}

std::string CppPrinter::product(const ex& e, int prec) const {
  numeric coeff = 1;
  std::vector<std::string> num, den;
  for (size_t i = 0; i < e.nops(); ++i) {
    const ex& f = e.op(i);
    if (is_a<numeric>(f)) {
      coeff *= ex_to<numeric>(f);
    } else if (is_a<GiNaC::power>(f) && is_a<numeric>(f.op(1)) && ex_to<numeric>(f.op(1)).is_negative()) {
      den.push_back(power(f.op(0), -ex_to<numeric>(f.op(1)), kAtom));
    } else {
      num.push_back(print(f, kProduct));
    }
  }
  std::string s;
  bool neg = coeff.is_negative();
  numeric c = abs(coeff);
  if (!exact(c)) {
    num.insert(num.begin(), float_text(c));
  } else {
    if (c.numer() != 1 || num.empty()) num.insert(num.begin(), fmt::format("Scalar({})", integer_text(c.numer())));
    if (c.denom() != 1) den.insert(den.begin(), fmt::format("Scalar({})", integer_text(c.denom())));
  }
  for (size_t i = 0; i < num.size(); ++i) s += (i ? "*" : "") + num[i];
  if (den.size() == 1) s += "/" + den[0];
  if (den.size() > 1) {
    std::string d;
    for (size_t i = 0; i < den.size(); ++i) d += (i ? "*" : "") + den[i];
    s += "/(" + d + ")";
  }
  if (neg) return paren("-" + s, prec > kSum);
  return paren(s, prec > kProduct);
}

std::string CppPrinter::print(const ex& e, int prec) const {
  if (is_a<numeric>(e)) return number(ex_to<numeric>(e), prec);
  if (is_a<symbol>(e)) {
    std::string s = namer_(ex_to<symbol>(e));
    if (s.empty()) throw std::invalid_argument("no name for symbol " + ex_to<symbol>(e).get_name());
    return s;
  }
  if (is_a<constant>(e)) {
    if (e.is_equal(Pi)) return "Scalar(3.141592653589793238462643383279502884L)";
    throw std::invalid_argument("cannot print constant");
  }
  if (is_a<add>(e)) {
    return paren(detail::print_sum(e, [this](const ex& x, int p) { return print(x, p); }), prec > kSum);
  }
  if (is_a<mul>(e)) return product(e, prec);
  if (is_a<GiNaC::power>(e)) {
    if (!is_a<numeric>(e.op(1))) throw std::invalid_argument("symbolic exponents are not supported");
    return power(e.op(0), ex_to<numeric>(e.op(1)), prec);
  }
  if (is_a<function>(e)) {
    static const std::map<std::string, std::string> fns = {
        {"sin", "sin"}, {"cos", "cos"}, {"tan", "tan"}, {"exp", "exp"}, {"log", "log"}};
    std::string name = ex_to<function>(e).get_name();
    auto it = fns.find(name);
    if (it == fns.end() || e.nops() != 1) throw std::invalid_argument("cannot print function " + name);
    return fmt::format("{}({})", it->second, print(e.op(0), kSum));
  }
  throw std::invalid_argument("cannot print expression node");
}

}  // namespace maggi
