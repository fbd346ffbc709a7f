#include <fmt/format.h>

#include <algorithm>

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


std::string integer_text(const numeric& x) {
  // Integers beyond 2^53 would round in double; models do not produce them, so refuse.
  if (abs(x) > numeric("9007199254740992")) throw std::invalid_argument("integer too large to print exactly");
  return num_str(x);
}
}  // namespace

std::string CppPrinter::number(const numeric& x, int prec) const {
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
  if (c.numer() != 1 || num.empty()) num.insert(num.begin(), fmt::format("Scalar({})", integer_text(c.numer())));
  for (size_t i = 0; i < num.size(); ++i) s += (i ? "*" : "") + num[i];
  if (c.denom() != 1) den.insert(den.begin(), fmt::format("Scalar({})", integer_text(c.denom())));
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
