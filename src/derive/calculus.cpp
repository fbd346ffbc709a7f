#include <cmath>
#include <stdexcept>
#include <unordered_set>

#include "derive/derive.hpp"
#include "derive/detail/expr_utils.hpp"
#include "derive/detail/calculus.hpp"

namespace maggi {
namespace detail {

using namespace GiNaC;

Dependencies::Dependencies(const std::vector<ex>& vars) : track_(vars.size() <= kMaxVars) {
  all_.set();
  if (!track_) return;
  for (size_t i = 0; i < vars.size(); ++i) index_[vars[i]] = i;
}

Dependencies::Bits Dependencies::bit(size_t i) const {
  if (!track_) return all_;
  Bits b;
  b.set(i);
  return b;
}

void Dependencies::define(const ex& symbol, const ex& rhs) {
  if (track_) memo_[symbol] = of(rhs);
}

const Dependencies::Bits& Dependencies::of(const ex& e) {
  if (!track_) return all_;
  const Node kind = node_kind(e);
  if (kind == Node::numeric || kind == Node::constant) return none_;
  if (kind == Node::symbol) {
    if (auto it = memo_.find(e); it != memo_.end()) return it->second;
    auto it = index_.find(e);
    if (it == index_.end()) return none_;  // a parameter or input
    return memo_.emplace(e, bit(it->second)).first->second;
  }
  if (auto it = memo_.find(e); it != memo_.end()) return it->second;
  Bits b;
  for (size_t i = 0; i < e.nops(); ++i) b |= of(e.op(i));
  return memo_.emplace(e, b).first->second;
}

ex function_derivative(const ex& f) {
  const ex& u = f.op(0);
  if (is_ex_the_function(f, sin)) return cos(u);
  if (is_ex_the_function(f, cos)) return -sin(u);
  symbol s;
  return function(ex_to<function>(f).get_serial(), s).diff(s).subs(s == u);
}

// e.subs(cos(u)^2 == 1 - sin(u)^2, subs_options::algebraic) without the pattern matcher (which
// cost more than the rest of the local simplification): a power cos(u)^k, k >= 2 an integer,
// becomes cos(u)^(k mod 2) (1 - sin(u)^2)^(k div 2); like GiNaC's algebraic substitution, a power
// whose base or exponent changed is not matched again.
namespace {
// f applied to each operand of e into ops; true when any operand changed.
template <class F> bool map_operands(const ex& e, F& f, exvector& ops) {
  bool changed = false;
  ops.reserve(e.nops());
  for (size_t i = 0; i < e.nops(); ++i) {
    const ex term = e.op(i);  // op() of a sum or product may build a new node each call
    ops.push_back(f(term));
    changed = changed || !are_ex_trivially_equal(ops.back(), term);
  }
  return changed;
}

struct Cos2ToSin2 : map_function {
  ex operator()(const ex& e) override {
    switch (node_kind(e)) {
      case Node::symbol:
      case Node::numeric:
      case Node::constant: return e;
      case Node::power: {
        const ex b = e.op(0), x = e.op(1);
        const ex b2 = (*this)(b), x2 = (*this)(x);
        if (!are_ex_trivially_equal(b, b2) || !are_ex_trivially_equal(x, x2)) return pow(b2, x2);
        if (is_ex_the_function(b, cos) && x.info(info_flags::posint)) {
          const int k = ex_to<numeric>(x).to_int();
          if (k < 2) return e;
          const ex& u = b.op(0);
          return pow(b, k % 2) * pow(1 - pow(sin(u), 2), k / 2);
        }
        return e;
      }
      case Node::add:
      case Node::mul: {
        // Rebuilt only when a term changed (expairseq::map always rebuilds).
        exvector ops;
        if (!map_operands(e, *this, ops)) return e;
        return is_a<add>(e) ? ex(add(ops)) : ex(mul(ops));
      }
      default: return e.map(*this);
    }
  }
};
}  // namespace

ex cos_squared_to_sine(const ex& e) {
  Cos2ToSin2 f;
  return f(e);
}

ex DirectionalDerivative::operator()(const ex& e) {
  const Node kind = node_kind(e);
  if (kind == Node::numeric || kind == Node::constant) return 0;
  if (kind == Node::symbol) {
    auto it = tangent_.find(e);
    return it == tangent_.end() ? ex(0) : it->second;
  }
  if (auto it = memo_.find(e); it != memo_.end()) return it->second;
  if (deps_ && (deps_->of(e) & mask_).none()) return 0;
  ex r = 0;
  if (kind == Node::add) {
    exvector terms;
    for (size_t i = 0; i < e.nops(); ++i) {
      ex d = (*this)(e.op(i));
      if (!d.is_zero()) terms.push_back(d);
    }
    r = add(terms);
  } else if (kind == Node::mul) {
    exvector terms;
    for (size_t i = 0; i < e.nops(); ++i) {
      ex d = (*this)(e.op(i));
      if (d.is_zero()) continue;
      exvector factors{d};
      for (size_t j = 0; j < e.nops(); ++j)
        if (j != i) factors.push_back(e.op(j));
      terms.push_back(mul(factors));
    }
    r = add(terms);
  } else if (kind == Node::power) {
    const ex &b = e.op(0), &x = e.op(1);
    ex db = (*this)(b), dx = (*this)(x);
    if (!db.is_zero()) r += x * pow(b, x - 1) * db;
    if (!dx.is_zero()) r += e * log(b) * dx;
  } else if (kind == Node::function) {
    if (e.nops() != 1) throw std::runtime_error("directional derivative: only one-argument functions are supported");
    ex darg = (*this)(e.op(0));
    if (!darg.is_zero()) r = function_derivative(e) * darg;
  } else {
    throw std::runtime_error("directional derivative: unsupported expression node");
  }
  memo_.emplace(e, r);
  return r;
}

ex Substitution::operator()(const ex& e) {
  switch (node_kind(e)) {
    case Node::numeric:
    case Node::constant: return e;
    case Node::symbol: {
      auto it = map_.find(e);
      return it == map_.end() ? e : it->second;
    }
    default: break;
  }
  if (e.nops() == 0) return e.subs(map_);
  if (auto it = memo_.find(e); it != memo_.end()) return it->second;
  const Node kind = node_kind(e);
  ex r = e;
  if (kind == Node::add || kind == Node::mul || kind == Node::power || kind == Node::function) {
    exvector ops;
    if (map_operands(e, *this, ops)) {
      if (kind == Node::add) r = add(ops);
      else if (kind == Node::mul) r = mul(ops);
      else if (kind == Node::power) r = pow(ops[0], ops[1]);
      else r = function(ex_to<function>(e).get_serial(), ops);
    }
  } else {
    r = e.subs(map_);
  }
  memo_.emplace(e, r);
  return r;
}

ex partial(const ex& e, const symbol& x, Dependencies* deps, size_t bit) {
  try {
    return deps ? DirectionalDerivative(exmap{{x, 1}}, deps, deps->bit(bit))(e) : DirectionalDerivative(exmap{{x, 1}})(e);
  } catch (const std::runtime_error&) {
    return e.diff(x);  // a node the directional derivative does not handle (e.g. atan2(y, x))
  }
}

double evaluate_double(const ex& e, const std::map<ex, double, ex_is_less>& values) {
  switch (node_kind(e)) {
    case Node::numeric:
      if (ex_to<numeric>(e).is_real()) return ex_to<numeric>(e).to_double();
      break;
    case Node::symbol:
      if (auto it = values.find(e); it != values.end()) return it->second;
      break;
    case Node::add: {
      double v = 0;
      for (size_t i = 0; i < e.nops(); ++i) v += evaluate_double(e.op(i), values);
      return v;
    }
    case Node::mul: {
      double v = 1;
      for (size_t i = 0; i < e.nops(); ++i) v *= evaluate_double(e.op(i), values);
      return v;
    }
    case Node::power: {
      const double v = std::pow(evaluate_double(e.op(0), values), evaluate_double(e.op(1), values));
      if (!std::isnan(v)) return v;
      break;  // e.g. a negative base to a fractional power: complex, which evaluate() reports
    }
    case Node::function: {
      if (e.nops() != 1) break;
      const double u = evaluate_double(e.op(0), values);
      if (is_ex_the_function(e, sin)) return std::sin(u);
      if (is_ex_the_function(e, cos)) return std::cos(u);
      if (is_ex_the_function(e, tan)) return std::tan(u);
      if (is_ex_the_function(e, exp)) return std::exp(u);
      if (is_ex_the_function(e, log)) return std::log(u);
      break;
    }
    default: break;
  }
  exmap m;
  for (const auto& [k, v] : values) m[k] = v;
  return evaluate(e, m);
}

bool free_of(const ex& e, const lst& vars) {
  for (const auto& v : vars)
    if (e.has(v)) return false;
  return true;
}

double evaluate(const ex& e, const exmap& values) {
  ex v = evalf(e.subs(values));
  if (!is_a<numeric>(v) || !ex_to<numeric>(v).is_real())
    throw std::runtime_error("expression does not evaluate to a real number");
  return ex_to<numeric>(v).to_double();
}

namespace {
using ExSet = std::unordered_set<ex, std::hash<ex>, ex_is_equal>;
int ops_of(const ex& e, ExSet& seen) {
  if (is_leaf(e)) return 0;
  if (!seen.insert(e).second) return 0;  // shared node: evaluated once
  int n = 0;
  numeric c;
  ex rest;
  if (split_coeff(e, c, rest)) {
    return (c == -1 ? 0 : 1) + ops_of(rest, seen);
  }
  if (const Node k = node_kind(e); k == Node::add || k == Node::mul) {
    n = static_cast<int>(e.nops()) - 1;
    for (size_t i = 0; i < e.nops(); ++i) n += ops_of(e.op(i), seen);
    return n;
  }
  if (node_kind(e) == Node::power) return 1 + ops_of(e.op(0), seen) + ops_of(e.op(1), seen);
  n = 1;
  for (size_t i = 0; i < e.nops(); ++i) n += ops_of(e.op(i), seen);
  return n;
}

}  // namespace
}  // namespace detail

using namespace GiNaC;

int count_ops(const ex& e) {
  detail::ExSet seen;
  return detail::ops_of(e, seen);
}

ex directional_derivative(const ex& e, const exmap& tangent) { return detail::DirectionalDerivative(tangent)(e); }

ex inline_steps(const ex& e, const std::vector<Assignment>& steps) {
  ex r = e;
  for (auto it = steps.rbegin(); it != steps.rend(); ++it)
    if (r.has(it->lhs)) r = r.subs(it->lhs == it->rhs);
  return r;
}

namespace {
ex trig_poly(const ex& e) {
  // cos(u)^2 -> 1 - sin(u)^2, algebraically (cos^3 = cos * cos^2 as well).
  return detail::cos_squared_to_sine(e.expand()).expand();
}
}  // namespace

ex trig_normalize(const ex& e) {
  ex nd = e.numer_denom();  // normalizes e itself (a separate normal() first would do it twice)
  ex n = trig_poly(nd.op(0)), d = trig_poly(nd.op(1));
  if (d.is_equal(1)) return n;
  return normal(n / d);
}

}  // namespace maggi
