// Printers are visitors over GiNaC expressions, one per target language, side by side. They print
// exactly what they are given (no simplification) and refuse what they cannot print (a symbol
// without a name, a function they do not know) with std::invalid_argument.
#pragma once
#include <ginac/ginac.h>

#include <functional>
#include <map>
#include <string>

namespace maggi {

// Maps a symbol to the text that names it; return empty to refuse.
using SymbolNamer = std::function<std::string(const GiNaC::symbol&)>;

// C++ for a function template over `Scalar` (double, long double, float): numbers are exact
// (`Scalar(1)/Scalar(3)`), integer powers of names are multiplied out, functions are unqualified
// (`cos(x)`, `pow(x, 5)`) so that they are found by argument-dependent lookup for an automatic-
// differentiation Scalar; the emitter puts `using std::cos;` etc. in each function for the built-in types.
class CppPrinter {
 public:
  explicit CppPrinter(SymbolNamer namer) : namer_(std::move(namer)) {}
  std::string print(const GiNaC::ex& e) const { return print(e, 0); }

 private:
  std::string print(const GiNaC::ex& e, int prec) const;
  std::string number(const GiNaC::numeric& x, int prec) const;
  std::string power(const GiNaC::ex& base, const GiNaC::numeric& expo, int prec) const;
  std::string product(const GiNaC::ex& e, int prec) const;
  SymbolNamer namer_;
};

class LatexPrinter {
 public:
  explicit LatexPrinter(SymbolNamer namer) : namer_(std::move(namer)) {}
  std::string print(const GiNaC::ex& e) const { return print(e, 0); }

 private:
  std::string print(const GiNaC::ex& e, int prec) const;
  std::string product(const GiNaC::ex& e, int prec) const;
  SymbolNamer namer_;
};

// TeX for a model name: greek letter names become \phi etc., a trailing number or `_x` a subscript.
std::string tex_name(const std::string& name);

}  // namespace maggi
