#include <fmt/format.h>

#include <algorithm>
#include <cctype>

#include <regex>
#include <set>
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
std::string paren(const std::string& s, bool wrap) { return wrap ? "\\left(" + s + "\\right)" : s; }
std::string function_name(const ex& e) {
  static const std::map<std::string, std::string> fns = {
      {"sin", "\\sin"}, {"cos", "\\cos"}, {"tan", "\\tan"}, {"exp", "\\exp"}, {"log", "\\log"}};
  std::string name = ex_to<function>(e).get_name();
  auto it = fns.find(name);
  if (it == fns.end() || e.nops() != 1) throw std::invalid_argument("cannot print function " + name);
  return it->second;
}
}  // namespace

namespace {
const std::set<std::string>& greek_letters() {
  static const std::set<std::string> greek = {
      "alpha", "beta",  "gamma", "delta", "epsilon", "zeta",  "eta",   "theta", "iota",  "kappa",   "lambda",
      "mu",    "nu",    "xi",    "pi",    "rho",     "sigma", "tau",   "upsilon", "phi", "chi",     "psi",
      "omega", "Gamma", "Delta", "Theta", "Lambda",  "Xi",    "Pi",    "Sigma", "Upsilon", "Phi", "Psi", "Omega"};
  return greek;
}
// One part of a name: a Greek letter name, one letter, a number, or a word (upright when it is a
// label such as "front" in a subscript, italic when it is the base of a name).
std::string tex_part(const std::string& p, bool subscript) {
  if (greek_letters().count(p)) return "\\" + p;
  if (p.size() == 1 || std::all_of(p.begin(), p.end(), [](char c) { return c >= '0' && c <= '9'; })) return p;
  return (subscript ? "\\mathrm{" : "\\mathit{") + p + "}";
}
}  // namespace

std::string tex_name(const std::string& name) {
  // name = base [digits] [_part]...: the base a Greek letter or a word, the rest one subscript with
  // its parts separated by commas (tau_psi -> \tau_{\psi}, theta_1 -> \theta_{1}, a_b_c -> a_{b,c}); a base
  // like phiR or th0 (a Greek letter or word, then capitals or digits) reads phi_R, th_0.
  static const std::regex lead("([A-Za-z]*?[A-Za-z])([A-Z]+|[0-9]+)?");
  std::vector<std::string> parts;
  size_t start = 0;
  for (size_t i = 0; i <= name.size(); ++i)
    if (i == name.size() || name[i] == '_') {
      if (i > start) parts.push_back(name.substr(start, i - start));
      start = i + 1;
    }
  if (parts.empty()) return name;
  std::string base = parts[0];
  std::vector<std::string> sub;
  std::smatch mt;
  if (std::regex_match(parts[0], mt, lead) && mt[2].matched && (mt[1].length() > 1 || std::isdigit(static_cast<unsigned char>(mt.str(2)[0])))) {
    base = mt[1];
    sub.push_back(mt[2]);
  }
  for (size_t i = 1; i < parts.size(); ++i) sub.push_back(parts[i]);
  std::string s = tex_part(base, false);
  if (sub.empty()) return s;
  s += "_{";
  for (size_t i = 0; i < sub.size(); ++i) s += (i ? "," : "") + tex_part(sub[i], true);
  return s + "}";
}

std::string LatexPrinter::product(const ex& e, int prec) const {
  numeric coeff = 1;
  std::vector<std::string> num, den;
  std::vector<ex> numf, denf;
  for (size_t i = 0; i < e.nops(); ++i) {
    const ex& f = e.op(i);
    if (is_a<numeric>(f)) {
      coeff *= ex_to<numeric>(f);
    } else if (is_a<GiNaC::power>(f) && is_a<numeric>(f.op(1)) && ex_to<numeric>(f.op(1)).is_negative()) {
      denf.push_back(pow(f.op(0), -f.op(1)));
    } else {
      numf.push_back(f);
    }
  }
  // a lone sum over a fraction bar needs no parentheses: \frac{a + b}{L}
  const bool lone = !denf.empty() && numf.size() == 1 && abs(coeff).numer() == 1;
  const bool lone_den = denf.size() == 1 && abs(coeff).denom() == 1;
  for (const auto& f : numf) num.push_back(print(f, lone ? kSum : kProduct));
  for (const auto& f : denf) den.push_back(print(f, lone_den ? kSum : kProduct));
  // functions last: m s \ddot{\phi} \sin\phi, not m s \sin\phi \ddot{\phi} (which reads as sin(phi phi''))
  std::stable_partition(num.begin(), num.end(), [](const std::string& f) {
    return f.rfind("\\sin", 0) != 0 && f.rfind("\\cos", 0) != 0 && f.rfind("\\tan", 0) != 0 &&
           f.rfind("\\exp", 0) != 0 && f.rfind("\\log", 0) != 0;
  });
  bool neg = coeff.is_negative();
  numeric c = abs(coeff);
  if (c.numer() != 1) num.insert(num.begin(), num_str(c.numer()));
  if (c.denom() != 1) den.insert(den.begin(), num_str(c.denom()));
  auto join = [](const std::vector<std::string>& v) {
    std::string s;
    for (size_t i = 0; i < v.size(); ++i) s += (i ? " " : "") + v[i];
    return s.empty() ? std::string("1") : s;
  };
  std::string s = den.empty() ? join(num) : "\\frac{" + join(num) + "}{" + join(den) + "}";
  if (neg) return paren("-" + s, prec > kSum);
  return paren(s, prec > kProduct);
}

std::string LatexPrinter::print(const ex& e, int prec) const {
  if (is_a<numeric>(e)) {
    numeric x = ex_to<numeric>(e);
    std::string s;
    if (x.is_integer()) s = num_str(x);
    else if (x.is_rational()) s = fmt::format("\\frac{{{}}}{{{}}}", num_str(abs(x.numer())), num_str(x.denom()));
    else s = fmt::format("{:.17g}", x.to_double());
    if (x.is_rational() && !x.is_integer() && x.is_negative()) s = "-" + s;
    return paren(s, x.is_negative() && prec > kSum);
  }
  if (is_a<symbol>(e)) {
    std::string s = namer_(ex_to<symbol>(e));
    if (s.empty()) throw std::invalid_argument("no name for symbol " + ex_to<symbol>(e).get_name());
    return s;
  }
  if (is_a<constant>(e)) {
    if (e.is_equal(Pi)) return "\\pi";
    throw std::invalid_argument("cannot print constant");
  }
  if (is_a<add>(e)) {
    return paren(detail::print_sum(e, [this](const ex& x, int p) { return print(x, p); }), prec > kSum);
  }
  if (is_a<mul>(e)) return product(e, prec);
  if (is_a<GiNaC::power>(e)) {
    const ex &b = e.op(0), &x = e.op(1);
    if (is_a<numeric>(x) && ex_to<numeric>(x).is_negative()) return "\\frac{1}{" + print(pow(b, -x), kSum) + "}";
    if (x.is_equal(numeric(1, 2))) return "\\sqrt{" + print(b, kSum) + "}";
    if (is_a<function>(b)) {
      // \sin^{2}\phi reads better than (\sin\phi)^2
      const ex& arg = b.op(0);
      std::string a = is_a<symbol>(arg) ? " " + print(arg, kAtom) : paren(print(arg, kSum), true);
      return function_name(b) + "^{" + print(x, kSum) + "}" + a;
    }
    return print(b, kAtom) + "^{" + print(x, kSum) + "}";
  }
  if (is_a<function>(e)) {
    const ex& arg = e.op(0);
    std::string f = function_name(e);
    if (is_a<symbol>(arg)) return f + " " + print(arg, kAtom);
    return f + paren(print(arg, kSum), true);
  }
  throw std::invalid_argument("cannot print expression node");
}

}  // namespace maggi
