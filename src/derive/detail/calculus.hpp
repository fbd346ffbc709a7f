// Differentiation and normal forms shared by the derivation steps.
#pragma once
#include <ginac/ginac.h>

#include <unordered_map>

namespace maggi::detail {

using ExMemo = std::unordered_map<GiNaC::ex, GiNaC::ex, std::hash<GiNaC::ex>, GiNaC::ex_is_equal>;

// Directional derivative along `tangent`, memoized over the DAG so a shared sub-expression is
// differentiated once (the reason not to expand: the result keeps the input's sharing).
class DirectionalDerivative {
 public:
  explicit DirectionalDerivative(GiNaC::exmap tangent) : tangent_(std::move(tangent)) {}
  GiNaC::ex operator()(const GiNaC::ex& e);
  // The tangent of a further symbol (a named step); memoized results stay valid since they
  // cannot contain a symbol defined later.
  void set(const GiNaC::ex& symbol, const GiNaC::ex& t) { tangent_[symbol] = t; }

 private:
  GiNaC::exmap tangent_;
  ExMemo memo_;
};

// True when e does not depend on any symbol of `vars`.
bool free_of(const GiNaC::ex& e, const GiNaC::lst& vars);

// Numeric value of e with every symbol in `values` substituted (throws if anything is left).
double evaluate(const GiNaC::ex& e, const GiNaC::exmap& values);

}  // namespace maggi::detail
