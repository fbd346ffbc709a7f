// Differentiation and normal forms shared by the derivation steps.
#pragma once
#include <ginac/ginac.h>

#include <bitset>
#include <map>
#include <unordered_map>
#include <vector>

namespace maggi::detail {

using ExMemo = std::unordered_map<GiNaC::ex, GiNaC::ex, std::hash<GiNaC::ex>, GiNaC::ex_is_equal>;

// Which of a fixed list of variables each sub-expression contains, memoized over the DAG and
// shared by many derivatives of the same expressions (the 2n partials of T, the n + k directions
// of the Jacobian): a derivative along variables a node does not contain is 0 without visiting it.
// A named step stands for what its right-hand side contains (`define`). Past kMaxVars variables
// every node counts as containing all of them (no pruning, same results).
class Dependencies {
 public:
  static constexpr size_t kMaxVars = 128;
  using Bits = std::bitset<kMaxVars>;
  explicit Dependencies(const std::vector<GiNaC::ex>& vars);
  // Bit i stands for vars[i] (all bits when there are too many variables to track).
  Bits bit(size_t i) const;
  // A symbol (a named step) contains what `rhs` contains.
  void define(const GiNaC::ex& symbol, const GiNaC::ex& rhs);
  const Bits& of(const GiNaC::ex& e);
  // Whether e may contain vars[i] (always true when not tracking).
  bool may_contain(const GiNaC::ex& e, size_t i) { return !track_ || of(e)[i]; }

 private:
  bool track_;
  std::map<GiNaC::ex, size_t, GiNaC::ex_is_less> index_;  // variable -> bit
  std::unordered_map<GiNaC::ex, Bits, std::hash<GiNaC::ex>, GiNaC::ex_is_equal> memo_;
  Bits none_, all_;
};

// Directional derivative along `tangent`, memoized over the DAG so a shared sub-expression is
// differentiated once (the reason not to expand: the result keeps the input's sharing).
// With `deps` and `mask` (the bits of every symbol with a nonzero tangent), sub-expressions
// containing none of them are 0 without being visited.
class DirectionalDerivative {
 public:
  explicit DirectionalDerivative(GiNaC::exmap tangent, Dependencies* deps = nullptr,
                                 Dependencies::Bits mask = {})
      : tangent_(std::move(tangent)), deps_(deps), mask_(mask) {}
  GiNaC::ex operator()(const GiNaC::ex& e);
  // The tangent of a further symbol (a named step); memoized results stay valid since they
  // cannot contain a symbol defined later. With pruning, the symbol's dependencies must already
  // be known to `deps` (Dependencies::define) and intersect the mask.
  void set(const GiNaC::ex& symbol, const GiNaC::ex& t) { tangent_[symbol] = t; }

 private:
  GiNaC::exmap tangent_;
  ExMemo memo_;
  Dependencies* deps_;
  Dependencies::Bits mask_;
};

// e.subs(m) for a map whose keys are symbols, memoized over the DAG: GiNaC's subs rebuilds a
// shared sub-expression once per occurrence, and the E_i share most of theirs (the derivative
// memo builds them so). One instance serves many expressions with the same map.
class Substitution {
 public:
  explicit Substitution(GiNaC::exmap m) : map_(std::move(m)) {}
  GiNaC::ex operator()(const GiNaC::ex& e);

 private:
  GiNaC::exmap map_;
  ExMemo memo_;
};

// d e / d x, the same expression as e.diff(x) where the directional derivative supports e (sums,
// products, powers, one-argument functions), else e.diff(x). GiNaC's diff raises and catches an
// exception inside every sin and cos it meets (function::expl_derivative), about 170 000
// instructions each: on constraint rows that was most of the derivation.
GiNaC::ex partial(const GiNaC::ex& e, const GiNaC::symbol& x, Dependencies* deps = nullptr, size_t bit = 0);

// e with the symbols of `values` replaced, in double precision (add, mul, power, sin, cos, tan,
// exp, log); other nodes go through evalf. For the numerical rank probes, where CLN's
// arbitrary-precision sine was the cost.
double evaluate_double(const GiNaC::ex& e, const std::map<GiNaC::ex, double, GiNaC::ex_is_less>& values);

// e.subs(cos(u)^2 == 1 - sin(u)^2, subs_options::algebraic), the same result without GiNaC's
// pattern matcher (which cost more than the expansions around it).
GiNaC::ex cos_squared_to_sine(const GiNaC::ex& e);

// d f(u)/d u for a one-argument function node f(u): cos(u) for sin(u), -sin(u) for cos(u), else
// GiNaC's own derivative of f at u.
GiNaC::ex function_derivative(const GiNaC::ex& f);

// True when e does not depend on any symbol of `vars`.
bool free_of(const GiNaC::ex& e, const GiNaC::lst& vars);

// Numeric value of e with every symbol in `values` substituted (throws if anything is left).
double evaluate(const GiNaC::ex& e, const GiNaC::exmap& values);

}  // namespace maggi::detail
